// The contour stage over SIMD lanes (SPEC §4.5), one pixel per lane: the shift-add sharpening
// of the shape's blended T by λ (= log2 Ps) and the two-layer blend. Written once for every
// Highway target: the unit (contour.cpp) runs it on one pixel, and on the batches of the
// colour path. The comments name the formats of contour.hpp each raw value is in.
#if defined(TEXSIM_CONTOUR_CONTOUR_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_CONTOUR_CONTOUR_INL_H_
#undef TEXSIM_CONTOUR_CONTOUR_INL_H_
#else
#define TEXSIM_CONTOUR_CONTOUR_INL_H_
#endif

#include "lanes/wide-inl.h"
#include "texsim/contour.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

static_assert(ContourT::frac_bits == 16 && ContourDelta::frac_bits == 16 &&
                  ContourGamma::frac_bits == 16 && ContourSum::frac_bits == 32 &&
                  Blend::frac_bits == 8 && Lambda::frac_bits == 8,
              "the shifts below are these formats' fraction bits");

// ContourOut per lane (raw values).
struct ContourLanes {
    VI t;         // ContourT
    VI t8;        // min(255, round(T·256))
    VI delta;     // ContourDelta
    VI shift;     // n
    VI gamma;     // ContourGamma
    MI magnified; // λ < 0
};

// ⌊x / 2^k + 1/2⌋ (round half up) for a uniform k ≥ 1.
HWY_INLINE VI round_half_up(VI x, int k) {
    return hn::ShiftRightSame(hn::Add(x, hn::Set(DI(), std::int64_t(1) << (k - 1))), k);
}

// The same rounding to `frac_bits` of a value with `from` fraction bits, kept at `from`.
HWY_INLINE VI keep_frac(VI x, int from, int frac_bits) {
    const int k = from - frac_bits;
    if (k <= 0) return x;
    return hn::BitCast(DI(), hn::ShiftLeftSame(hn::BitCast(DU(), round_half_up(x, k)), k));
}

// round(T·256) as ContourWeight raw (u1.8): 0 … 256.
HWY_INLINE VI contour_weight(VI t) {
    return hn::Min(round_half_up(t, ContourT::frac_bits - 8), hn::Set(DI(), 511));
}

// t: the shape's blended T (Blend raw), lambda: log2 Ps (Lambda raw).
HWY_INLINE ContourLanes sharpen_lanes(const ContourConstants& c, VI t, VI lambda) {
    const DI di;
    const int frac_bits = c.frac_bits, guard_bits = c.guard_bits;
    const VI zero = hn::Zero(di);
    constexpr std::int64_t kOne = std::int64_t(1) << ContourT::frac_bits;
    const std::int64_t delta_max = std::int64_t(ContourDelta::raw_max);
    const std::int64_t delta_min = std::int64_t(ContourDelta::raw_min);
    // t/256 as u0.16 (only the binary point moves), its 8 + G meaningful fraction bits.
    const int drop_t = Blend::frac_bits - guard_bits;
    const VI tf = hn::ShiftLeftSame(hn::ShiftRightSame(t, drop_t), drop_t);
    // d = t − 0.5, exact, rounded half up to frac_bits.
    const VI d = keep_frac(hn::Sub(tf, hn::Set(di, kOne / 2)), ContourDelta::frac_bits, frac_bits);
    ContourLanes o;
    o.magnified = hn::Lt(lambda, zero);
    // λ ≥ 0: an ordinary RGBT texture, T = t (rounded to frac_bits, at most 1).
    const VI plain = hn::Min(keep_frac(tf, ContourT::frac_bits, frac_bits), hn::Set(di, kOne));
    // λ < 0: n = ⌊−λ⌋, f = frac(−λ), γ' = f (log2_fraction) or 2^f − 1 (linear, the table);
    // D = d << n saturated at ±2; D + γ'·D + 0.5 exact in s4.32, rounded half up once to
    // frac_bits, saturated to [0, 1].
    const VI neg = hn::Max(hn::Neg(lambda), zero);
    const VI n = hn::And(hn::ShiftRight<Lambda::frac_bits>(neg), hn::Set(di, 31));
    const VI f = hn::And(neg, hn::Set(di, (std::int64_t(1) << Lambda::frac_bits) - 1));
    const VI g = c.gamma_table ? hn::GatherIndex(di, c.gamma_table, f)
                               : hn::ShiftLeft<ContourGamma::frac_bits - Lambda::frac_bits>(f);
    const VI shifted =
        hn::Min(hn::Max(hn::BitCast(di, hn::BitCast(DU(), d) << hn::BitCast(DU(), n)),
                        hn::Set(di, delta_min)),
                hn::Set(di, delta_max));
    const hn::Repartition<std::int32_t, DI> d32;
    const VI g_shifted = hn::MulEven(hn::BitCast(d32, shifted), hn::BitCast(d32, g)); // |·| < 2^34
    const VI sum = hn::Add(hn::Add(shift_left_signed<ContourGamma::frac_bits>(shifted), g_shifted),
                           hn::Set(di, std::int64_t(1) << (ContourSum::frac_bits - 1)));
    const VI rounded = keep_frac(sum, ContourSum::frac_bits, frac_bits);
    const VI sharp = hn::Min(
        hn::Min(hn::Max(hn::ShiftRight<ContourSum::frac_bits - ContourT::frac_bits>(rounded), zero),
                hn::Set(di, std::int64_t(ContourT::raw_max))),
        hn::Set(di, kOne));
    o.t = hn::IfThenElse(o.magnified, sharp, plain);
    o.delta = hn::IfThenElse(o.magnified, shifted, d);
    o.shift = hn::IfThenElseZero(o.magnified, n);
    o.gamma = hn::IfThenElseZero(o.magnified, g);
    o.t8 = hn::Min(contour_weight(o.t), hn::Set(di, 255));
    return o;
}

// The layer blend: per channel outside + round_half_up(w·(inside − outside)), w the contour
// weight; colours as four 8-bit channels in the low 32 bits of a lane, channel 0 lowest.
HWY_INLINE VU blend_layers_lanes(VI t, VU inside, VU outside) {
    const DU du;
    const hn::Repartition<std::int32_t, DU> d32;
    const VI w = contour_weight(t);
    const VU w2 = hn::Or(hn::BitCast(du, w), hn::ShiftLeft<32>(hn::BitCast(du, w)));
    // Channels 0, 2 in the 32-bit parts of `even`, 1, 3 in those of `odd`.
    const auto parts = [&](VU c, unsigned first) {
        const VU low = hn::And(hn::ShiftRightSame(c, int(8 * first)), hn::Set(du, 0xFFull));
        const VU high = hn::And(hn::ShiftRightSame(c, int(8 * first + 16)), hn::Set(du, 0xFFull));
        return hn::BitCast(d32, hn::Or(low, hn::ShiftLeft<32>(high)));
    };
    const auto layer = [&](unsigned first) {
        const auto a = parts(outside, first), b = parts(inside, first);
        const auto step = hn::ShiftRight<8>(
            hn::Add(hn::Mul(hn::BitCast(d32, w2), hn::Sub(b, a)), hn::Set(d32, 128)));
        const auto bounded = hn::Min(hn::Max(step, hn::Set(d32, -512)), hn::Set(d32, 511));
        return hn::BitCast(du,
                           hn::Min(hn::Max(hn::Add(a, bounded), hn::Zero(d32)), hn::Set(d32, 255)));
    };
    const VU even = layer(0), odd = layer(1);
    const VU byte = hn::Set(du, 0xFFull);
    return hn::Or(hn::Or(hn::And(even, byte), hn::ShiftLeft<8>(hn::And(odd, byte))),
                  hn::Or(hn::ShiftLeft<16>(hn::And(hn::ShiftRight<32>(even), byte)),
                         hn::ShiftLeft<24>(hn::And(hn::ShiftRight<32>(odd), byte))));
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_CONTOUR_CONTOUR_INL_H_
