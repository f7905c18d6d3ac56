// Contour texture stage, bit-exact model (SPEC §4.5; docs/stage_contour.md). Integer
// arithmetic only: every value is a texsim::Fixed, and there is no float or double here.

#include "texsim/contour.hpp"

#include <stdexcept>
#include <string>

namespace texsim {

namespace {

using Half = UFixed<1, 0>;       // the constant 0.5
using ShiftCount = UFixed<5, 5>; // n = ⌊−λ⌋: 0 … 16 (λ ≥ −16 in s5.8)
using LayerStep = SFixed<10, 10, Quant::RoundHalfUp, Overflow::Saturate>; // −255 … +255
using LayerOut = UFixed<8, 8, Quant::Trunc, Overflow::Saturate>;          // 0 … 255
using Weight8 = UFixed<8, 0, Quant::Trunc, Overflow::Saturate>;           // 0 … 255/256

constexpr Half kHalf = Half::from_raw(1);

int checked(std::int64_t v, std::int64_t lo, std::int64_t hi, const char* name) {
    if (v < lo || v > hi)
        throw std::invalid_argument(std::string("ContourUnit: ") + name + " = " +
                                    std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "]");
    return static_cast<int>(v);
}

} // namespace

ContourUnit::ContourUnit(const HardwareConfig& cfg)
    : frac_bits_(checked(cfg.contour_frac_bits, 1, ContourDelta::frac_bits, "contour.frac_bits")),
      guard_bits_(checked(cfg.trilinear_guard_bits, 0, Blend::frac_bits, "trilinear.guard_bits")) {}

ContourOut ContourUnit::sharpen(Blend t, Lambda lambda) const {
    ContourOut out;
    // t = Blend/256 (only the binary point moves), its 8 + G meaningful fraction bits.
    const ContourFrac tf = ContourFrac(t.shr<8>()).keep_frac(8 + guard_bits_);
    // d = t − 0.5, exact in s1.16, then rounded half up to contour.frac_bits (a no-op when
    // frac_bits ≥ 8 + G, as at the defaults 12 = 8 + 4).
    const ContourDelta d = ContourDelta(tf - kHalf).keep_frac(frac_bits_);
    const ContourT one = ContourT::from_int(1);

    if (lambda.raw() >= 0) {
        // Minified or at level 0: an ordinary RGBT texture, T = t.
        out.delta = d;
        out.t = ContourT(tf).keep_frac(frac_bits_);
        if (out.t > one) out.t = one; // only if rounding t up to frac_bits reaches 1
    } else {
        // −λ in s6.8, 1/256 … 16. Its integer part n (truncation = floor, −λ > 0) and its
        // fraction γ' (wrapping conversion to u0.8 keeps exactly the fraction bits).
        const auto neg = -lambda;
        const int n = static_cast<int>(ShiftCount(neg).raw());
        const ContourGamma g = ContourGamma(neg);
        // Barrel shift by n, saturating at ±2 (never wraps: n may be 16).
        const ContourDelta shifted = d.shift_left(n);
        // D + γ'·D + 0.5, exact in s4.24, rounded half up once to frac_bits, then saturated
        // to [0, 1]: below 0 by the unsigned conversion, above 1 by the compare.
        const ContourSum sum = shifted + g * shifted + kHalf;
        ContourT tt = ContourT(sum.keep_frac(frac_bits_));
        if (tt > one) tt = one;
        out.t = tt;
        out.delta = shifted;
        out.shift = static_cast<std::uint8_t>(n);
        out.gamma = g;
        out.magnified = true;
    }
    out.t8 = weight8(out.t);
    return out;
}

ContourWeight ContourUnit::weight(ContourT t) {
    return ContourWeight(t);
}

std::uint8_t ContourUnit::weight8(ContourT t) {
    return static_cast<std::uint8_t>(Weight8(weight(t)).raw());
}

Rgba8 ContourUnit::blend_layers(ContourT t, const Rgba8& inside, const Rgba8& outside) {
    // The weight keeps its ninth bit: round(T·256) = 256 (T ≥ 255.5/256, in particular the
    // saturated T = 1) gives exactly `inside`, 0 gives exactly `outside`.
    const ContourWeight w = weight(t);
    Rgba8 c{};
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Channel a = Channel::from_raw(outside[i]), b = Channel::from_raw(inside[i]);
        // w·(b − a) is exact in s10.8; one rounding half up to an integer step. |step| ≤
        // |b − a| because w ≤ 1 and |b − a| is an integer, so a + step lies between a and b.
        const LayerStep step = LayerStep(w * (b - a));
        c[i] = static_cast<std::uint8_t>(LayerOut(a + step).raw());
    }
    return c;
}

ContourOut ContourUnit::compute(Blend t, Lambda lambda, const Rgba8& inside,
                                const Rgba8& outside) const {
    ContourOut out = sharpen(t, lambda);
    out.color = blend_layers(out.t, inside, outside);
    return out;
}

} // namespace texsim
