// Contour texture stage (SPEC §4.5): edges that stay 1–2 pixels wide under magnification.
//   T = clamp((t − 0.5)/Ps + 0.5, 0, 1),  Ps = 2^λ
// λ is the stage's input: by default (contour.rule = paper) the paper's λ, log2 of its diameter
// Ø = 2δD²/d in texels, so the stage sharpens only where the paper's LOD is negative; with
// contour.rule = footprint it is λ − 1 (Ps one texel per pixel). contour_input_offset() gives
// what the pipeline subtracts from the LOD stage's λ.
// For λ < 0, shift and add: n = ⌊−λ⌋, f = frac(−λ), 1/Ps = 2^n·2^f,
//   T = ((t − 0.5) << n) + γ'·((t − 0.5) << n) + 0.5, saturated to [0, 1]
// with γ' (contour.gamma) either f itself (log2_fraction: 1 + f approximates 2^f, up to 6.15%
// off) or the linear mantissa 2^f − 1 (linear: from a 2^8-entry table rounded to 16 bits, so
// the shift-add is the division up to that rounding). For λ ≥ 0, T = t: an ordinary texture.
// Double layer: colour = outside + T·(inside − outside), per 8-bit channel.
// docs/stage_contour.md describes every field and the datapath.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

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
// γ': u0.16, 0 … 0.99998. log2_fraction: frac(−λ), λ's 8 fraction bits (the low 8 are 0);
// linear: 2^frac(−λ) − 1 rounded half up to 16 bits.
using ContourGamma = UFixed<16, 0>;
// D + γ'·D + 0.5 before rounding, exact: s4.32, −3.5 … +4.5 (wide enough for every input).
using ContourSum = SFixed<36, 4, Quant::RoundHalfUp, Overflow::Saturate>;

// The two readings of the paper's γ' ("a fractional part of the size of projections a pixel").
enum class ContourGammaReading { Log2Fraction = 0, Linear = 1 };
// T: u1.16 container, 0 … 1 after saturation (contour.frac_bits used), rounded half up.
using ContourT = UFixed<17, 1, Quant::RoundHalfUp, Overflow::Saturate>;
// The layer-blend weight round(T·256): u1.8, 0 … 1 (raw 0 … 256; 256 only when T ≥ 255.5/256).
using ContourWeight = UFixed<9, 1, Quant::RoundHalfUp, Overflow::Saturate>;

struct ContourOut {
    ContourT t;          // the sharpened T, 0 … 1
    std::uint8_t t8 = 0; // T as the 8-bit weight of the layer blend: min(255, round(T·256))
    Rgba8 color;         // outside + T·(inside − outside)
    // Intermediate fields, for traces:
    Lambda lambda;          // the stage's λ input, log2 Ps (contour.rule)
    ContourDelta delta;     // (t − 0.5) << n, saturated (t − 0.5 itself when λ ≥ 0)
    std::uint8_t shift = 0; // n = ⌊−λ⌋, 0 … 16 (0 when λ ≥ 0)
    ContourGamma gamma;     // γ' (contour.gamma) of frac(−λ) (0 when λ ≥ 0)
    bool magnified = false; // λ < 0: the shift-add path was used
};

// What the contour's lane code (src/contour/contour-inl.h) reads of the unit's knobs.
struct ContourConstants {
    int frac_bits = 12, guard_bits = 4;
    // linear γ': entry k is 2^(k/256) − 1 as ContourGamma raw; nullptr for log2_fraction.
    const std::int64_t* gamma_table = nullptr;
};

// Levels the pipeline subtracts from the LOD stage's λ (after bias and clamps) to give the
// contour stage its λ: log2 of lod.footprint's factor F (the LOD's diameter is F/2 of the
// paper's) less 1, plus 1 for contour.rule = footprint. 0 with the defaults.
Lambda contour_input_offset(const HardwareConfig& cfg);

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

    int frac_bits() const { return constants_.frac_bits; }
    int guard_bits() const { return constants_.guard_bits; }
    ContourGammaReading gamma_reading() const { return reading_; }
    // The linear γ' table (2^8 entries), empty for log2_fraction.
    const std::vector<std::int64_t>& gamma_table() const { return gamma_table_; }
    // The lane code's constants (pointing into this unit's table).
    ContourConstants constants() const;

private:
    ContourGammaReading reading_;
    std::vector<std::int64_t> gamma_table_;
    ContourConstants constants_;
};

// Golden: the exact division, and the shift-add formula in double (stage-local), T in [0, 1].
// t is the fraction Blend/256 (0.5 on the edge), lambda the stage's λ in levels. With the
// linear reading γ' = 2^f − 1 exactly, so the shift-add is the division.
double contour_golden_exact(double t, double lambda);
double contour_golden_shift_add(double t, double lambda,
                                ContourGammaReading reading = ContourGammaReading::Log2Fraction);
// Golden layer blend: outside + T·(inside − outside) per channel, exact, 0 … 255.
std::array<double, 4> contour_golden_layers(double T, const Rgba8& inside, const Rgba8& outside);

} // namespace texsim
