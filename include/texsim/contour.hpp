// Contour texture stage (SPEC §4.5): edges that stay 1–2 pixels wide under magnification.
//   T = clamp((t − 0.5)/Ps + 0.5, 0, 1),  Ps = 2^λ (the pixel's footprint in texels)
// For λ < 0, shift and add: n = ⌊−λ⌋, γ' = frac(−λ),
//   T = ((t − 0.5) << n) + γ'·((t − 0.5) << n) + 0.5, saturated to [0, 1]
// (1 + γ' approximates 2^γ', up to about 6% off). For λ ≥ 0, T = t: an ordinary texture.
// Double layer: colour = outside + T·(inside − outside), per 8-bit channel.
// docs/stage_contour.md describes every field and the datapath.
#pragma once

#include <array>
#include <cstdint>

#include "texsim/config.hpp"
#include "texsim/fixed.hpp"
#include "texsim/lod.hpp"
#include "texsim/texel.hpp"
#include "texsim/trilinear.hpp"

namespace texsim {

// t = Blend/256, the shape texture's blended T as a fraction: u0.16 container, 0 … 0.99998;
// 8 + trilinear.guard_bits fraction bits used.
using ContourFrac = UFixed<16, 0>;
// t − 0.5, before and after the shift: s2.16 container (−2 … +1.99998), saturating; rounded
// half up to contour.frac_bits fraction bits. Before the shift −0.5 … +0.5; after it the
// barrel shifter saturates at −2 / +1.99998 (any |value| ≥ 0.5 saturates T anyway).
using ContourDelta = SFixed<18, 2, Quant::RoundHalfUp, Overflow::Saturate>;
// γ' = frac(−λ): u0.8 (λ's fraction bits), 0 … 0.996.
using ContourGamma = UFixed<8, 0>;
// D + γ'·D + 0.5 before rounding, exact: s4.24, −3.5 … +4.5 (wide enough for every input).
using ContourSum = SFixed<28, 4, Quant::RoundHalfUp, Overflow::Saturate>;
// T: u1.16 container, 0 … 1 after saturation (contour.frac_bits used), rounded half up.
using ContourT = UFixed<17, 1, Quant::RoundHalfUp, Overflow::Saturate>;
// The layer-blend weight round(T·256): u1.8, 0 … 1 (raw 0 … 256; 256 only when T ≥ 255.5/256).
using ContourWeight = UFixed<9, 1, Quant::RoundHalfUp, Overflow::Saturate>;

struct ContourOut {
    ContourT t;          // the sharpened T, 0 … 1
    std::uint8_t t8 = 0; // T as the 8-bit weight of the layer blend: min(255, round(T·256))
    Rgba8 color;         // outside + T·(inside − outside)
    // Intermediate fields, for traces:
    ContourDelta delta;     // (t − 0.5) << n, saturated (t − 0.5 itself when λ ≥ 0)
    std::uint8_t shift = 0; // n = ⌊−λ⌋, 0 … 16 (0 when λ ≥ 0)
    ContourGamma gamma;     // γ' = frac(−λ) (0 when λ ≥ 0)
    bool magnified = false; // λ < 0: the shift-add path was used
};

class ContourUnit {
public:
    explicit ContourUnit(const HardwareConfig& cfg);
    // t: the shape texture's blended T with guard bits (TrilinearOut::unrounded[3]) / 256.
    ContourOut compute(Blend t, Lambda lambda, const Rgba8& inside, const Rgba8& outside) const;

    // The T path alone (compute() without the colours); fills t, t8, delta, shift, gamma,
    // magnified of the result and leaves color zero.
    ContourOut sharpen(Blend t, Lambda lambda) const;

    // round(T·256) as u1.8 (0 … 256/256), and its 8-bit saturation min(255, ·) = T8.
    static ContourWeight weight(ContourT t);
    static std::uint8_t weight8(ContourT t);
    // Per channel: outside + round_half_up(w·(inside − outside)) with w = weight(t), so
    // T = 0 → outside, T = 1 → inside exactly, and every channel between the two.
    static Rgba8 blend_layers(ContourT t, const Rgba8& inside, const Rgba8& outside);
    // compute()'s colour for `count` ≤ kBatch pixels at once: dst[k] from the shape's blended T
    // t[k] (Blend raw), log2 Ps log2_ps[k] (Lambda raw) and the layers' colours.
    static constexpr int kBatch = 64;
    void colour_batch(const std::uint16_t* t, const std::int32_t* log2_ps, const Rgba8* inside,
                      const Rgba8* outside, int count, Rgba8* dst) const;

    int frac_bits() const { return frac_bits_; }
    int guard_bits() const { return guard_bits_; }

private:
    int frac_bits_, guard_bits_;
};

// Golden: the exact division, and the shift-add formula in double (stage-local), T in [0, 1].
// t is the fraction Blend/256 (0.5 on the edge), lambda the level of detail in levels.
double contour_golden_exact(double t, double lambda);
double contour_golden_shift_add(double t, double lambda);
// Golden layer blend: outside + T·(inside − outside) per channel, exact, 0 … 255.
std::array<double, 4> contour_golden_layers(double T, const Rgba8& inside, const Rgba8& outside);

} // namespace texsim
