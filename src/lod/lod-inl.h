// The LOD stage over SIMD lanes (SPEC §4.2), one pixel per lane: log2 W from the perspective
// stage's normalised W by table and interpolation, λ = K_plane − 2·log2 W (+ the exact-D term),
// the bias and clamps, one rounding to lod.lambda_frac_bits, the levels and γ. Written once for
// every Highway target; constants from LodUnit::constants().
#if defined(TEXSIM_LOD_LOD_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_LOD_LOD_INL_H_
#undef TEXSIM_LOD_LOD_INL_H_
#else
#define TEXSIM_LOD_LOD_INL_H_
#endif

#include "lanes/wide-inl.h"
#include "texsim/lod.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// LodOut per lane (raw values).
struct LodLanes {
    VI lambda;       // Lambda raw (s5.8), after bias and clamps
    VI fine, coarse; // levels
    VI gamma;        // LodWeight raw (u0.8)
    VI flags;        // LodFlags
};

// log2 of a normalised mantissa m ∈ [0.5, 1) (WMantissa raw, bit 39 set): −1 … 0, raw with
// Log2Value::frac_bits fraction bits.
HWY_INLINE VI log2_mantissa_lanes(const LodConstants& c, VU mant) {
    const DI di;
    const DU du;
    constexpr int kFBits = WMantissa::frac_bits - 1; // m = 0.5·(1 + f), f: the bits below
    const VU f = hn::Sub(mant, hn::Set(du, std::uint64_t(1) << kFBits));
    const int rem_bits = kFBits - c.log2_table_bits;
    const VI index = hn::BitCast(di, hn::ShiftRightSame(f, rem_bits));
    // log2(1 + f) at the interval's two ends, log2_frac_bits fraction bits.
    const VI pair = hn::GatherIndex(di, c.log2_pairs, index);
    VI l = hn::And(pair, hn::Set(di, 0xFFFFFFFF));
    if (c.interpolate) {
        const VU slope = hn::BitCast(du, hn::Sub(hn::ShiftRight<32>(pair), l)); // ≥ 0, < 2^17
        const VU rem = hn::And(f, hn::Set(du, (std::uint64_t(1) << rem_bits) - 1));
        const VU prod = mul_narrow(slope, rem); // < 2^55
        const VU rounded = hn::ShiftRightSame(
            hn::Add(prod, hn::Set(du, std::uint64_t(1) << (rem_bits - 1))), rem_bits);
        l = hn::Add(l, hn::BitCast(di, rounded));
    }
    const VI centred = hn::Sub(l, hn::Set(di, std::int64_t(1) << c.log2_frac_bits));
    return hn::BitCast(
        di, hn::ShiftLeftSame(hn::BitCast(du, centred), Log2Value::frac_bits - c.log2_frac_bits));
}

// The binding's bias and clamps, one rounding to lod.lambda_frac_bits and the level selection,
// from λ before the bias (raw with Log2Value::frac_bits fraction bits): the planar LOD above
// and the curved surfaces' (SurfaceLodUnit) both end here. Lanes in `no_w` give the kNoW
// outputs.
HWY_INLINE LodLanes select_lanes(const LodConstants& c, VI lam, MI no_w) {
    const DI di;
    const DU du;
    constexpr int kLogFrac = Log2Value::frac_bits;
    constexpr int kLambdaFrac = Lambda::frac_bits;
    constexpr std::int64_t kLevel = std::int64_t(1) << kLambdaFrac;
    const VI zero = hn::Zero(di), one = hn::Set(di, 1);
    lam = hn::Add(lam, hn::Set(di, c.bias));
    const VI lo = hn::Set(di, c.min_lod), hi = hn::Set(di, c.max_lod);
    const auto low = hn::Lt(lam, lo), high = hn::AndNot(low, hn::Gt(lam, hi));
    lam = hn::IfThenElse(low, lo, hn::IfThenElse(high, hi, lam));
    // One rounding to lambda_frac_bits (half up), then into s5.8, saturating.
    const int k = kLogFrac - c.lambda_frac_bits;
    VI lr = hn::ShiftRightSame(hn::Add(lam, hn::Set(di, std::int64_t(1) << (k - 1))), k);
    lr = hn::BitCast(di, hn::ShiftLeftSame(hn::BitCast(du, lr), kLambdaFrac - c.lambda_frac_bits));
    lr = hn::Min(hn::Max(lr, hn::Set(di, std::int64_t(Lambda::raw_min))),
                 hn::Set(di, std::int64_t(Lambda::raw_max)));
    const VI last = hn::Set(di, c.last_level);
    LodLanes o;
    MI past_last; // the level asked for is beyond the last one
    if (c.trilinear) {
        const VI floor_lambda = hn::ShiftRight<kLambdaFrac>(lr); // ⌊λ⌋
        o.fine = hn::Min(hn::Max(floor_lambda, zero), last);
        o.coarse = hn::Min(hn::Add(o.fine, one), last);
        const auto blend = hn::And(ge(lr, zero), hn::Ne(o.coarse, o.fine));
        o.gamma = hn::IfThenElseZero(blend, hn::And(lr, hn::Set(di, kLevel - 1)));
        past_last = hn::Gt(lr, hn::Set(di, std::int64_t(c.last_level) * kLevel));
    } else {
        // Vulkan's nearest level ⌈λ + 0.5⌉ − 1 = ⌊(λ·256 + 128 − 1) / 256⌋.
        const VI level = hn::ShiftRight<kLambdaFrac>(hn::Add(lr, hn::Set(di, kLevel / 2 - 1)));
        o.fine = o.coarse = hn::Min(hn::Max(level, zero), last);
        o.gamma = zero;
        past_last = hn::Gt(level, last);
    }
    VI flags = hn::IfThenElseZero(hn::Lt(lr, zero), hn::Set(di, kMagnified));
    flags = hn::Or(flags, hn::IfThenElseZero(low, hn::Set(di, kClampedLow)));
    flags = hn::Or(flags, hn::IfThenElseZero(hn::Or(high, past_last), hn::Set(di, kClampedHigh)));
    o.lambda = hn::IfThenZeroElse(no_w, lr);
    o.fine = hn::IfThenZeroElse(no_w, o.fine);
    o.coarse = hn::IfThenZeroElse(no_w, o.coarse);
    o.gamma = hn::IfThenZeroElse(no_w, o.gamma);
    o.flags = hn::IfThenElse(no_w, hn::Set(di, kNoW), flags);
    return o;
}

// LodUnit::compute per lane: W = w_mant·2^w_exp from the perspective stage (w_mant 0 behind
// the eye), x the pixel's column and y its row (for lod.distance = exact).
HWY_INLINE LodLanes lod_lanes(const LodConstants& c, VI w_mant, VI w_exp, VI x, int y) {
    const DI di;
    const DU du;
    constexpr int kLogFrac = Log2Value::frac_bits;
    const VI zero = hn::Zero(di);
    const auto no_w = hn::Eq(w_mant, zero);
    const VU mant = hn::BitCast(
        du,
        hn::IfThenElse(no_w, hn::Set(di, std::int64_t(1) << (WMantissa::frac_bits - 1)), w_mant));
    const VI log2_w = hn::Add(log2_mantissa_lanes(c, mant), shift_left_signed<kLogFrac>(w_exp));
    VI lam = hn::Sub(hn::Set(di, c.k_plane), hn::Add(log2_w, log2_w));
    if (c.exact_distance) {
        // 1 + (a²·Xs² + Ys²)/f² with Xs = (2x + 1 − width)/2: (2Xs)² and (2Ys)² are integers
        // (< 2^30), times a²/f² and 1/f² (u8.40, < 2^48); t = 1 + (their sum)/4 has 42
        // fraction bits (< 2^79). With square pixels (a = 1) this is (S·(1/f²))/4 for
        // S = (2Xs)² + (2Ys)², bit for bit.
        constexpr int kInvF2Frac = 40;
        const VI dx = hn::Abs(hn::Sub(hn::Add(x, x), hn::Set(di, c.width - 1)));
        const std::int64_t dy = std::abs(2 * std::int64_t(y) + 1 - c.height);
        const VU dxu = hn::BitCast(du, dx);
        Wide t = add_wide(mul_wide(mul32(dxu, dxu), hn::Set(du, c.inv_focal2_x)),
                          mul_wide(hn::Set(du, std::uint64_t(dy * dy)), hn::Set(du, c.inv_focal2)));
        t = add_wide(t, {hn::Set(du, std::uint64_t(1) << (kInvF2Frac + 2)), hn::Zero(du)});
        const VU msb = floor_log2(t);
        const VI exponent = hn::Sub(hn::BitCast(di, msb), hn::Set(di, kInvF2Frac + 1));
        hn::Mask<DU> over;
        const VU m = shift_right_wide(t, hn::Sub(msb, hn::Set(du, WMantissa::frac_bits - 1)),
                                      over); // truncated
        lam =
            hn::Add(lam, hn::Add(log2_mantissa_lanes(c, m), shift_left_signed<kLogFrac>(exponent)));
    }
    return select_lanes(c, lam, no_w);
}

// Lanes [0, used) of a LOD into per-pixel records: `out(k)` is lane k's LodOut.
template <class Out>
HWY_INLINE void store_lod(const LodLanes& l, std::size_t used, Out out) {
    store_lanes(l.lambda, used,
                [&](std::size_t k, std::int64_t r) { out(k).lambda = Lambda::from_raw(r); });
    store_lanes(l.fine, used,
                [&](std::size_t k, std::int64_t r) { out(k).fine = std::uint8_t(r); });
    store_lanes(l.coarse, used,
                [&](std::size_t k, std::int64_t r) { out(k).coarse = std::uint8_t(r); });
    store_lanes(l.gamma, used,
                [&](std::size_t k, std::int64_t r) { out(k).gamma = LodWeight::from_raw(r); });
    store_lanes(l.flags, used,
                [&](std::size_t k, std::int64_t r) { out(k).flags = std::uint8_t(r); });
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_LOD_LOD_INL_H_
