// The colour path of one texture binding on plain integers: the perspective divide, the LOD,
// the address and the filter of the bit-exact units (same knobs, same bits), without their
// per-stage output records, the texel addresses of the memory layouts or the goldens.
//
// Pipeline::shade() and the timing model's source run it; Pipeline::evaluate() runs the units
// themselves, and tests/test_fast_sampler.cpp holds the two equal bit for bit: random
// numerators over every knob that changes the datapath, and every pixel of the regression
// scenes (tests/test_composed.cpp: shade() == evaluate().color).
//
// Everything the units decide per binding is decided here once, at construction: the filter,
// the wrap of each axis (a mask when every level's size is a power of two), the shifts of the
// perspective rows, the LOD's constants.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "texsim/config.hpp"
#include "texsim/lod.hpp"
#include "texsim/perspective.hpp"
#include "texsim/scene.hpp"
#include "texsim/texture.hpp"

namespace texsim {

struct BoundTexture;

// One level's bilinear footprint as the filter reads it (the units' LevelAddress without the
// four-number split and the texel addresses).
struct FastFootprint {
    std::uint8_t level = 0;
    std::array<std::int32_t, 2> i{}, j{}; // wrapped texel indices; −1 = border
    std::uint8_t alpha = 0, beta = 0;     // raw u0.8 weights (0 for nearest)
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

class FastSampler {
public:
    FastSampler(const BoundTexture& t, const PerspectiveUnit& persp, const LodUnit& lod,
                const HardwareConfig& cfg, bool allow_vector = true);

    // The lookup at pixel (x, y) whose perspective accumulators (this binding's rows) are `n`.
    FastSample sample(const PerspectiveNumerators& n, int x, int y) const;
    // The same for `count` pixels (n[k], x[k]) of scanline y: out[k] = sample(n[k], x[k], y),
    // computed stage by stage over the batch (count ≤ kBatch). With Outputs::Footprints only
    // λ, the footprints and two_levels are written (what the timing model's memory description
    // reads), not the colour or T, by the vector kernel where the binding has it.
    static constexpr int kBatch = 64;
    enum class Outputs { All, Footprints };
    void sample_batch(const PerspectiveNumerators* n, const int* x, int y, int count,
                      FastSample* out, Outputs outputs = Outputs::All) const;
    // A batch's numerators: three arrays (N_u, N_v, N_w per pixel), or with `affine` pixel k's
    // N = start + k·step (k forward differences along the scanline).
    struct Numerators {
        const std::int64_t *u = nullptr, *v = nullptr, *w = nullptr;
        bool affine = false;
        std::array<std::int64_t, 3> start{}, step{};
        PerspectiveNumerators at(int k) const;
    };
    // Where a batch's results go: pixel k's colour in color[k], and when the arrays are given its
    // unrounded T and λ (a contour's shape).
    struct Results {
        Rgba8* color = nullptr;
        std::uint16_t* t_unrounded = nullptr;
        std::int32_t* lambda = nullptr;
    };
    // The colours alone of such a batch. Eight pixels at a time in AVX-512 where the CPU has it
    // and the binding's modes are the vector kernel's (vectorized()); any pixel the kernel does
    // not cover (behind the eye, an unusual shift) takes the scalar path. x[k]: pixel k's column.
    void colour_batch(const Numerators& n, const int* x, int y, int count,
                      const Results& out) const;
    // The binding runs colour_batch's vector kernel: trilinear or bilinear, lod.distance = z,
    // at most 16 levels (any wrap mode and size) — and `allow_vector` at construction, and the
    // CPU's AVX-512 with IFMA and VBMI.
    bool vectorized() const { return vector_; }
    static bool cpu_has_avx512();

private:
    struct Level {
        const Rgba8* texels = nullptr; // row-major
        std::int32_t width = 0, height = 0;
        std::int64_t mask_s = -1, mask_t = -1; // size − 1 when the wrap is a power-of-two repeat
    };
    struct Divided {
        std::int64_t u = 0, v = 0; // raw s16.8
        std::uint64_t w_mant = 0;  // raw u0.40, 0 behind the eye
        std::int32_t w_exp = 0;
    };
    // The vector kernel (fast_sampler_avx512.cpp) on count ≤ kBatch pixels: the colours into
    // `out`, or with `footprints` what Outputs::Footprints asks into footprints[k] instead. Bit
    // k of the result is set for each pixel it did not finish, for the scalar path.
    std::uint64_t kernel_avx512(const Numerators& n, int count, const Results& out,
                                FastSample* footprints = nullptr) const;
    struct Lod {
        std::int32_t lambda = 0; // raw s5.8
        int fine = 0, coarse = 0;
        std::uint32_t gamma = 0; // raw u0.8
    };
    Divided divide(const PerspectiveNumerators& n) const;
    Lod lod(const Divided& d, int x, int y) const;
    void filter(const Divided& d, const Lod& lod, FastSample& s) const;
    void footprints(const Divided& d, const Lod& lod, FastSample& s) const; // filter()'s part
    std::int64_t log2_mantissa(std::uint64_t mant) const; // raw s8.16, mant raw u0.40 normalised
    std::int64_t texcoord(__int128 prod, int frac) const; // raw s16.8, rounded and saturated
    // Writes in place: a footprint built on the stack and copied is read back in wider words
    // than it was stored in, which stalls store-to-load forwarding.
    void footprint(std::int64_t u, std::int64_t v, int level, FastFootprint& f) const;
    std::int32_t wrap_s(std::int64_t i, const Level& l) const;
    std::int32_t wrap_t(std::int64_t i, const Level& l) const;
    // A level's bilinear blend before the final rounding: raw u8.8 (guard bits used) of
    // channels 0 and 2 in the 32-bit lanes of `even`, of 1 and 3 in `odd`.
    struct Blended {
        std::uint64_t even = 0, odd = 0;
    };
    Blended blend_level(const FastFootprint& f) const;

    // Perspective (the binding's rows, PerspectiveUnit's knobs).
    int recip_frac_ = 0, seed_below_ = 0, newton_steps_ = 0, uv_frac_ = 0;
    std::uint64_t seed_mask_ = 0;
    std::vector<std::uint64_t> seeds_; // raw with recip_frac_ fraction bits
    std::array<int, 3> exp_{};
    int scale_exp_ = 0;
    // LOD.
    const std::int64_t* log2_table_ = nullptr;
    std::vector<std::int64_t> log2_pairs_; // entry k: table[k] | table[k + 1] << 32 (vector kernel)
    int log2_table_bits_ = 0, log2_frac_ = 0, lambda_frac_ = 0;
    bool interpolate_ = false, exact_distance_ = false;
    std::int64_t k_plane_ = 0, bias_ = 0, lo_ = 0, hi_ = 0; // 16 fraction bits
    std::uint64_t inv_focal2_ = 0;
    int screen_w_ = 1, screen_h_ = 1, last_level_ = 0;
    // Address and filter.
    Filter filter_ = Filter::Trilinear;
    Wrap wrap_mode_s_ = Wrap::Repeat, wrap_mode_t_ = Wrap::Repeat;
    int subtexel_ = 8, guard_ = 4;
    Rgba8 border_{};
    std::vector<Level> levels_;
    // The vector kernel's per-level tables (16 entries, the last level repeated).
    bool vector_ = false;
    bool pow2_s_ = false, pow2_t_ = false; // repeat on every level by a mask (power-of-two sizes)
    std::array<std::int64_t, 16> v_texels_{}, v_width_{}, v_height_{}, v_mask_s_{}, v_mask_t_{};
};

} // namespace texsim
