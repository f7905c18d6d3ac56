// The colour path of one texture binding on batches of pixels: the perspective divide, the
// LOD, the address and the filter, each stage the lane code its unit runs (src/perspective/
// divide-inl.h, src/lod/lod-inl.h, src/address/footprint-inl.h, src/trilinear/blend-inl.h),
// composed over SIMD lanes for the target Highway chose at start (simd.hpp), with a 2D chain's
// offsets (src/chain/offset-inl.h) when given, without the units' per-stage output records, the
// four-number split or the goldens. Texels are read at the addresses the address stage's lane
// code forms (src/address/layout-inl.h) from the binding's image (texsim/fetch.hpp).
//
// Pipeline::shade() and the timing model's source run it; Pipeline::evaluate() runs the units.
// Both are the same source, so they agree by construction; tests/test_fast_sampler.cpp checks
// the composition (the batching, the fetch, which level is blended) on every target the CPU
// has and on the portable one.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "texsim/address.hpp"
#include "texsim/chain.hpp"
#include "texsim/config.hpp"
#include "texsim/lod.hpp"
#include "texsim/perspective.hpp"
#include "texsim/scene.hpp"
#include "texsim/texture.hpp"
#include "texsim/trilinear.hpp"

namespace texsim {

struct BoundTexture;

// One level's bilinear footprint as the filter reads it (the units' LevelAddress without the
// four-number split).
struct FastFootprint {
    std::uint8_t level = 0;
    std::array<std::int32_t, 2> i{}, j{}; // wrapped texel indices; −1 = border
    std::uint8_t alpha = 0, beta = 0;     // raw u0.8 weights (0 for nearest)
    std::array<std::uint32_t, 4> addr{};  // the texels' byte addresses in the image (0: border)
};

// What one lookup gives the rest of the pipeline: its colour, for a contour's shape its
// unrounded T and λ, and for the timing model's memory description its footprints.
struct FastSample {
    Rgba8 color{};
    std::uint16_t t_unrounded = 0; // raw u8.8 of T before the final rounding (Blend)
    std::int32_t lambda = 0;       // raw s5.8 λ after bias and clamps (Lambda)
    FastFootprint fine, coarse;
    bool two_levels = false; // the coarse footprint was blended (γ > 0, levels differ)
};

// Every stage's outputs of one lookup as the units give them (what evaluate() and a trace
// record), except the address's four-number split and texel addresses: AddressUnit::complete
// makes those from the footprints and their fractions.
struct StageSample {
    PerspectiveOut persp;
    LodOut lod;
    AddressOut addr; // the footprints (level, i, j, α, β) and two_levels
    std::array<std::uint32_t, 2> fine_frac{}, coarse_frac{}; // frac(s), frac(t) of each level
    TrilinearOut tri;
};

class FastSampler {
public:
    // `persp` and `lod` must outlive the sampler: it reads their seed and log2 tables.
    FastSampler(const BoundTexture& t, const PerspectiveUnit& persp, const LodUnit& lod,
                const AddressUnit& address, const HardwareConfig& cfg);

    // The lookup at pixel (x, y) whose perspective accumulators (this binding's rows) are `n`.
    // `moved`: the chain's offsets of this lookup's coordinates (texsim/chain.hpp), or none.
    FastSample sample(const PerspectiveNumerators& n, int x, int y,
                      const ChainOffset* moved = nullptr) const;
    // The same for `count` pixels (n[k], x[k]) of scanline y: out[k] = sample(n[k], x[k], y),
    // computed stage by stage over the batch (count ≤ kBatch). With Outputs::Footprints only
    // λ, the footprints and two_levels are written (what the timing model's memory description
    // reads): no fetch, no blend.
    static constexpr int kBatch = 64;
    enum class Outputs { All, Footprints };
    // du, dv: pixel k's chain offsets (raw TexCoord) in du[k], dv[k], or none.
    void sample_batch(const PerspectiveNumerators* n, const int* x, int y, int count,
                      FastSample* out, Outputs outputs = Outputs::All,
                      const std::int64_t* du = nullptr, const std::int64_t* dv = nullptr) const;
    // A batch's numerators: three arrays (N_u, N_v, N_w per pixel), or with `affine` pixel k's
    // N = start + k·step (k forward differences along the scanline). du, dv: pixel k's chain
    // offsets (raw TexCoord, texsim/chain.hpp) added to u, v before the address, or none.
    struct Numerators {
        const std::int64_t *u = nullptr, *v = nullptr, *w = nullptr;
        bool affine = false;
        std::array<std::int64_t, 3> start{}, step{};
        const std::int64_t *du = nullptr, *dv = nullptr;
        PerspectiveNumerators at(int k) const;
    };
    // Where a batch's results go: pixel k's colour in color[k], and when the arrays are given its
    // unrounded T and λ (a contour's shape).
    struct Results {
        Rgba8* color = nullptr;
        std::uint16_t* t_unrounded = nullptr;
        std::int32_t* lambda = nullptr;
    };
    // The colours alone of such a batch. x[k]: pixel k's column.
    void colour_batch(const Numerators& n, const int* x, int y, int count,
                      const Results& out) const;

    // Every stage's outputs of such a batch (out[k] for pixel k).
    void stage_batch(const Numerators& n, const int* x, int y, int count, StageSample* out) const;

    // Everything the lane code reads, resolved at construction: each stage's constants, the
    // texture's image, the filter and the border colour.
    struct Constants {
        DivideConstants divide;
        LodConstants lod;
        FootprintConstants footprint;
        Filter filter = Filter::Trilinear;
        int guard_bits = 0;
        const std::uint32_t* image = nullptr; // TextureImage::words
        std::uint32_t border = 0;             // the border colour, channel 0 lowest
    };
    // The kernel's arrays (count ≤ kBatch pixels; any output may be null).
    struct Batch {
        const std::int64_t *u = nullptr, *v = nullptr, *w = nullptr; // numerators
        const std::int64_t *du = nullptr, *dv = nullptr;             // chain offsets, or none
        const int* x = nullptr;
        int y = 0, count = 0;
        std::uint32_t* color = nullptr; // channel 0 lowest
        std::uint16_t* t_unrounded = nullptr;
        std::int32_t* lambda = nullptr;
        FastSample* footprints = nullptr; // λ, fine, coarse, two_levels; no fetch or blend
        StageSample* stages = nullptr;    // every stage's outputs
    };

private:
    // The layout's region tables the constants point into (the seed and log2 tables are the
    // units', the image the pipeline's), shared by copies: a BoundTexture is copied once it is
    // set up.
    struct Tables {
        std::vector<std::int64_t> region_base, row_pitch;
        Constants constants;
    };
    std::shared_ptr<const Tables> tables_;
};

} // namespace texsim
