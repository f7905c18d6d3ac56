// The contour stage's colour on plain integers: ContourUnit::compute's sharpening and layer
// blend (same knobs, same bits) without its Fixed intermediates and trace fields, for the
// functional fast path (Pipeline::shade). tests/test_fast_contour.cpp holds the two equal.
#pragma once

#include <cstdint>

#include "texsim/config.hpp"
#include "texsim/scene.hpp"

namespace texsim {

class FastContour {
public:
    // footprint_levels: raw s5.8 log2 of lod.footprint's factor, taken off the shape's λ
    // (Pipeline's footprint_levels_). allow_vector: color_batch may use AVX-512 where the CPU
    // has it (FastSampler::cpu_has_avx512).
    explicit FastContour(const HardwareConfig& cfg, std::int32_t footprint_levels = 0,
                         bool allow_vector = true);
    // t: the shape's unrounded T (raw u8.8, Blend); lambda: raw s5.8 log2 of the footprint.
    Rgba8 color(std::uint16_t t, std::int32_t lambda, const Rgba8& inside,
                const Rgba8& outside) const;
    // The sharpened T alone: raw u1.16 (ContourT), 0 … 65536.
    std::int64_t sharpen(std::uint16_t t, std::int32_t lambda) const;
    // The log2 of the footprint from the shape lookup's λ (raw s5.8): λ less footprint_levels,
    // saturated into Lambda as Pipeline::evaluate's conversion does.
    std::int32_t log2_footprint(std::int32_t lookup_lambda) const;
    // n pixels at once: dst[k] = color(t[k], log2_footprint(lookup_lambda[k]), inside[k],
    // outside[k]); eight at a time in AVX-512 when allowed and available.
    void color_batch(const std::uint16_t* t, const std::int32_t* lookup_lambda, const Rgba8* inside,
                     const Rgba8* outside, int n, Rgba8* dst) const;

private:
    // The vector kernel on the first n − n % 8 pixels (n ≥ 0); returns how many it did.
    int color_avx512(const std::uint16_t* t, const std::int32_t* lookup_lambda, const Rgba8* inside,
                     const Rgba8* outside, int n, Rgba8* dst) const;

    int frac_bits_, guard_bits_;
    std::int32_t footprint_levels_;
    bool vector_;
};

} // namespace texsim
