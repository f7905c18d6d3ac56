// Trilinear blend (SPEC §4.4), exactly the paper's formulas on 8-bit components R, G, B, T:
//   F_bottom = f(fu,fv) + fα·(f(fu+1,fv) − f(fu,fv))      F_top likewise at fv+1
//   F_level  = F_bottom + fβ·(F_top − F_bottom)           C_level likewise (cα, cβ)
//   result   = F_level + γ·(C_level − F_level)
// The two α (row) lerps are exact: an 8-bit texel pair and an 8-bit weight need only 8
// fraction bits (u8.8, the Blend container), and flooring the two rows apart would let the result
// step back as α grows when the rows slope in opposite directions. The β and γ lerps keep
// trilinear.guard_bits fraction bits (truncating); one final rounding (half up) to 8 bits. So the
// result lies between the texels' min and max, is monotonic in every weight (the floor of a
// function monotonic in the weight), a constant texture gives exactly that constant, and weight 0
// gives exactly the first operand (docs/stage_trilinear.md).
#pragma once

#include <array>
#include <cstdint>

#include "texsim/config.hpp"
#include "texsim/fixed.hpp"
#include "texsim/texel.hpp"

namespace texsim {

// A channel between lerps: u8.G with G = trilinear.guard_bits ≤ 8 (u8.8 container), 0 … 255.
using Blend = UFixed<16, 8>;
using Channel = UFixed<8, 8>;     // an 8-bit component, 0 … 255
using BlendWeight = UFixed<8, 0>; // α, β, γ: 0 … 0.996

// Texels of one level: (i0,j0) (i1,j0) (i0,j1) (i1,j1).
using Quad = std::array<Rgba8, 4>;

struct TrilinearIn {
    Quad fine, coarse;
    BlendWeight f_alpha, f_beta, c_alpha, c_beta, gamma;
};

struct TrilinearOut {
    Rgba8 color;                    // rounded to 8 bits
    std::array<Blend, 4> unrounded; // before the final rounding (guard bits), for contours
};

class TrilinearUnit {
public:
    explicit TrilinearUnit(const HardwareConfig& cfg);
    TrilinearOut nearest(const Quad& fine) const; // texel (i0, j0)
    TrilinearOut bilinear(const Quad& q, BlendWeight a, BlendWeight b) const;
    TrilinearOut trilinear(const TrilinearIn& in) const;
    // a + w·(b − a), truncated to guard bits (the β and γ lerps).
    Blend lerp(Blend a, Blend b, BlendWeight w) const;

private:
    int guard_bits_;
};

// Golden (double), the same quantised weights: exact lerps, no rounding. Values 0 … 255.
// QuadD: a footprint's texels in double (a compressed texture's by its golden decoder).
using QuadD = std::array<std::array<double, 4>, 4>;
std::array<double, 4> bilinear_golden(const QuadD& q, double a, double b);
std::array<double, 4> bilinear_golden(const Quad& q, double a, double b);
std::array<double, 4> trilinear_golden(const Quad& fine, const Quad& coarse, double fa, double fb,
                                       double ca, double cb, double gamma);

} // namespace texsim
