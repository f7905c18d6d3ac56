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
    explicit FastContour(const HardwareConfig& cfg);
    // t: the shape's unrounded T (raw u8.8, Blend); lambda: raw s5.8 log2 of the footprint.
    Rgba8 color(std::uint16_t t, std::int32_t lambda, const Rgba8& inside,
                const Rgba8& outside) const;
    // The sharpened T alone: raw u1.16 (ContourT), 0 … 65536.
    std::int64_t sharpen(std::uint16_t t, std::int32_t lambda) const;

private:
    int frac_bits_, guard_bits_;
};

} // namespace texsim
