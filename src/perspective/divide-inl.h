// The perspective divide over SIMD lanes (SPEC §4.1), one pixel per lane: W normalised by its
// leading one, the seed from the table, the Newton–Raphson steps, u = N_u·r and v = N_v·r
// rounded once to persp.uv_frac_bits and saturated to s16.8. The arithmetic the units' trace
// describes (PerspectiveOut), written once for every Highway target; constants from
// PerspectiveUnit::constants().
#if defined(TEXSIM_PERSPECTIVE_DIVIDE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_PERSPECTIVE_DIVIDE_INL_H_
#undef TEXSIM_PERSPECTIVE_DIVIDE_INL_H_
#else
#define TEXSIM_PERSPECTIVE_DIVIDE_INL_H_
#endif

#include "lanes/wide-inl.h"
#include "texsim/perspective.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// PerspectiveOut per lane (raw values).
struct DividedLanes {
    VI u, v;   // TexCoord raw (s16.8)
    VI w_mant; // WMantissa raw (u0.40), 0 behind the eye
    VI w_exp;  // W = w_mant·2^w_exp
    VI recip;  // Reciprocal raw (u2.40)
    MI behind; // kBehindEye
    MI sat_u, sat_v;
};

// texcoord_lanes for any k: the rounded quotient's low 64 bits, and in `over` the lanes where
// it does not fit them (or is at least 2^24, for k ≤ 0).
HWY_INLINE VU texcoord_general(const Wide& p, VI k, hn::Mask<DU> neg_u, hn::Mask<DU>& over) {
    const DI di;
    const DU du;
    const auto right = hn::Gt(k, hn::Zero(di));
    // k ≥ 1: (P + 2^(k−1)) / 2^k, floor; a negative product rounds half up with 2^(k−1) − 1 on
    // its magnitude (−⌊(P + 2^(k−1) − 1) / 2^k⌋ = ⌊(−P + 2^(k−1)) / 2^k⌋). Past k = 106 the
    // result is 0 whatever k is (P + 2^(k−1) < 2^k), so k is clamped there.
    const VU kc = hn::BitCast(du, hn::Min(hn::Max(k, hn::Set(di, 1)), hn::Set(di, 106)));
    Wide half = power_of_two_wide(hn::Sub(kc, hn::Set(du, 1)));
    const Wide minus_one{hn::Set(du, ~std::uint64_t(0)), hn::Set(du, ~std::uint64_t(0))};
    const Wide half_neg = add_wide(half, minus_one);
    half.lo = hn::IfThenElse(neg_u, half_neg.lo, half.lo);
    half.hi = hn::IfThenElse(neg_u, half_neg.hi, half.hi);
    hn::Mask<DU> over_r;
    const VU q_r = shift_right_wide(add_wide(p, half), kc, over_r);
    // k ≤ 0: P·2^−k, exact; anything at or above 2^24 saturates (|TexCoord| < 2^23).
    const auto big =
        hn::Or(hn::Ne(p.hi, hn::Zero(du)), hn::Ne(hn::ShiftRight<24>(p.lo), hn::Zero(du)));
    const VU kl = hn::BitCast(du, hn::Min(hn::Neg(hn::Min(k, hn::Zero(di))), hn::Set(di, 24)));
    const VU q_l = p.lo << kl;
    const auto right_u = hn::RebindMask(du, right);
    over = hn::Or(hn::And(right_u, over_r), hn::AndNot(right_u, big));
    return hn::IfThenElse(right_u, q_r, q_l);
}

// The signed, saturated TexCoord from the rounded magnitude q (`over`: beyond 64 bits).
HWY_INLINE VI texcoord_saturate(VU q, hn::Mask<DU> over, MI neg, int up, MI& saturated) {
    const DI di;
    const DU du;
    // q itself beyond 32 bits is far past s16.8.
    const auto too_long = hn::Or(over, hn::Ne(hn::ShiftRight<32>(q), hn::Zero(du)));
    const VI qi = hn::BitCast(di, hn::IfThenZeroElse(too_long, q));
    const std::int64_t pos_limit = std::int64_t(TexCoord::raw_max >> up);
    const std::int64_t neg_limit = -std::int64_t(TexCoord::raw_min >> up);
    const auto too_long_i = hn::RebindMask(di, too_long);
    const auto sat_pos = hn::AndNot(neg, hn::Or(too_long_i, hn::Gt(qi, hn::Set(di, pos_limit))));
    const auto sat_neg = hn::And(neg, hn::Or(too_long_i, hn::Gt(qi, hn::Set(di, neg_limit))));
    saturated = hn::Or(sat_pos, sat_neg);
    VI c = hn::IfThenElse(neg, hn::Neg(qi), qi);
    c = hn::BitCast(di, hn::ShiftLeftSame(hn::BitCast(du, c), up));
    c = hn::IfThenElse(sat_pos, hn::Set(di, std::int64_t(TexCoord::raw_max)), c);
    return hn::IfThenElse(sat_neg, hn::Set(di, std::int64_t(TexCoord::raw_min)), c);
}

// One texture coordinate: |num|·r (r < 2^42) rounded half up by 2^−k (k per lane, any sign),
// signed, saturated to TexCoord. `up` = TexCoord::frac_bits − persp.uv_frac_bits; lanes in
// `ignore` (behind the eye) give any value.
HWY_INLINE VI texcoord_lanes(VI num, VU r, VI k, int up, MI ignore, MI& saturated) {
    const DI di;
    const DU du;
    const auto neg = hn::Lt(num, hn::Zero(di));
    const auto neg_u = hn::RebindMask(du, neg);
    const VU num_u = hn::BitCast(du, num);
    const VU mag = hn::IfThenElse(neg_u, hn::Sub(hn::Zero(du), num_u), num_u); // ≤ 2^63
    const Wide p = mul_wide(mag, r);                                           // < 2^105
    const auto right = hn::Gt(k, hn::Zero(di));
    hn::Mask<DU> over;
    VU q;
    if (hn::AllTrue(di, hn::Or(ignore, hn::And(right, hn::Lt(k, hn::Set(di, 64)))))) {
        // The usual case, 1 ≤ k ≤ 63 in every lane that counts: the rounding constant and the
        // shift stay within 64-bit words (the other lanes' k clamped there, results unused).
        const VU ku = hn::BitCast(du, hn::Min(hn::Max(k, hn::Set(di, 1)), hn::Set(di, 63)));
        const VU half = hn::Sub(hn::Set(du, 1) << hn::Sub(ku, hn::Set(du, 1)),
                                hn::IfThenElseZero(neg_u, hn::Set(du, 1)));
        const Wide sum = add_wide(p, {half, hn::Zero(du)});
        q = hn::Or(sum.lo >> ku, sum.hi << hn::Sub(hn::Set(du, 64), ku));
        over = hn::Ne(sum.hi >> ku, hn::Zero(du));
    } else {
        q = texcoord_general(p, k, neg_u, over);
    }
    return texcoord_saturate(q, over, neg, up, saturated);
}

// (a·b) / 2^s, floor, for a, b < 2^43 and a uniform 8 ≤ s ≤ 40 with a result below 2^64;
// `a_narrow`: every a is below 2^32 (its high word's products are 0 and skipped).
HWY_INLINE VU mul_shift(VU a, VU b, int s, bool a_narrow) {
    // a·b = p00 + (p01 + p10)·2^32 + p11·2^64 with a = a1·2^32 + a0, b = b1·2^32 + b0.
    const VU b_hi = hn::ShiftRight<32>(b);
    const VU p00 = mul32(a, b);
    VU mid = mul32(a, b_hi), p11 = hn::Zero(DU());
    if (!a_narrow) {
        const VU a_hi = hn::ShiftRight<32>(a);
        mid = hn::Add(mid, mul32(a_hi, b));
        p11 = mul32(a_hi, b_hi);
    }
    if (s <= 32) {
        // ⌊p00 / 2^s⌋ + mid·2^(32−s) + p11·2^(64−s): every term after the first is an
        // integer, so their sum mod 2^64 is the result.
        const VU low = hn::Add(hn::ShiftRightSame(p00, s), hn::ShiftLeftSame(mid, 32 - s));
        return a_narrow ? low : hn::Add(low, hn::ShiftLeftSame(p11, 64 - s));
    }
    // ⌊a·b / 2^32⌋ = ⌊p00 / 2^32⌋ + mid + p11·2^32 exactly (below 2^54), then the rest of s.
    const VU q = hn::Add(hn::Add(hn::ShiftRight<32>(p00), mid), hn::ShiftLeft<32>(p11));
    return hn::ShiftRightSame(q, s - 32);
}

// PerspectiveUnit::divide on a lane of accumulators N_u, N_v, N_w.
HWY_INLINE DividedLanes divide_lanes(const DivideConstants& c, VI n_u, VI n_v, VI n_w) {
    const DI di;
    const DU du;
    const VI zero = hn::Zero(di), one = hn::Set(di, 1);
    const int R = c.recip_frac_bits;
    DividedLanes o;
    o.behind = le(n_w, zero);
    const VU w = hn::BitCast(du, hn::IfThenElse(o.behind, one, n_w));
    // Normalise: W = Wn · 2^(msb+1), Wn ∈ [0.5, 1) kept with R fraction bits (truncated).
    const VI msb = hn::BitCast(di, floor_log2(w));
    const VU wn = shift_signed(w, hn::Sub(hn::Add(msb, one), hn::Set(di, R)));
    // The seed, indexed by the bits after the leading one.
    const VU index_bits = c.seed_below >= 0 ? hn::ShiftRightSame(wn, c.seed_below)
                                            : hn::ShiftLeftSame(wn, -c.seed_below);
    const VI index = hn::BitCast(di, hn::And(index_bits, hn::Set(du, c.seed_mask)));
    VU r = hn::BitCast(du, hn::GatherIndex(di, c.seeds, index));
    // Newton–Raphson: r ← r·(2 − Wn·r), each product truncated to R fraction bits; Wn·r stays
    // below 2, so 2 − Wn·r > 0.
    const VU two = hn::Set(du, std::uint64_t(2) << R);
    for (int i = 0; i < c.newton_steps; ++i) {
        const VU t = mul_shift(wn, r, R, R <= 32); // Wn < 2^R
        r = mul_shift(r, hn::Sub(two, t), R, false);
    }
    o.w_mant = hn::IfThenZeroElse(o.behind,
                                  hn::BitCast(di, hn::ShiftLeftSame(wn, WMantissa::frac_bits - R)));
    o.recip = hn::IfThenZeroElse(o.behind,
                                 hn::BitCast(di, hn::ShiftLeftSame(r, Reciprocal::frac_bits - R)));
    o.w_exp = hn::IfThenZeroElse(o.behind,
                                 hn::Sub(hn::Add(msb, one), hn::Set(di, c.exp[2] + c.scale_exp)));
    // u = N_u·2^−exp_u / (Wn·2^(msb+1−exp_w)) = (N_u·r) · 2^−(R + exp_u + msb + 1 − exp_w).
    const VI shift_common = hn::Add(msb, hn::Set(di, R + 1 - c.exp[2] - c.uv_frac_bits));
    const int up = TexCoord::frac_bits - c.uv_frac_bits;
    o.u =
        texcoord_lanes(n_u, r, hn::Add(shift_common, hn::Set(di, c.exp[0])), up, o.behind, o.sat_u);
    o.v =
        texcoord_lanes(n_v, r, hn::Add(shift_common, hn::Set(di, c.exp[1])), up, o.behind, o.sat_v);
    o.u = hn::IfThenZeroElse(o.behind, o.u);
    o.v = hn::IfThenZeroElse(o.behind, o.v);
    o.sat_u = hn::AndNot(o.behind, o.sat_u);
    o.sat_v = hn::AndNot(o.behind, o.sat_v);
    return o;
}

// Lanes [0, used) of a divide into per-pixel records: `out(k)` is lane k's PerspectiveOut.
template <class Out>
HWY_INLINE void store_divided(const DividedLanes& d, std::size_t used, Out out) {
    store_lanes(d.u, used,
                [&](std::size_t k, std::int64_t r) { out(k).u = TexCoord::from_raw(r); });
    store_lanes(d.v, used,
                [&](std::size_t k, std::int64_t r) { out(k).v = TexCoord::from_raw(r); });
    store_lanes(d.w_mant, used,
                [&](std::size_t k, std::int64_t r) { out(k).w_mant = WMantissa::from_raw(r); });
    store_lanes(d.w_exp, used,
                [&](std::size_t k, std::int64_t r) { out(k).w_exp = std::int32_t(r); });
    store_lanes(d.recip, used,
                [&](std::size_t k, std::int64_t r) { out(k).recip = Reciprocal::from_raw(r); });
    const auto flags = [&](std::size_t k) -> std::uint8_t& { return out(k).flags; };
    for (std::size_t k = 0; k < used; ++k) flags(k) = 0;
    store_flag(d.behind, kBehindEye, used, flags);
    store_flag(d.sat_u, kSaturatedU, used, flags);
    store_flag(d.sat_v, kSaturatedV, used, flags);
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_PERSPECTIVE_DIVIDE_INL_H_
