// Integer helpers over SIMD lanes (Google Highway), one pixel per 64-bit lane: the products
// and shifts wider than 64 bits that the stages' arithmetic needs, written once for every
// target (SSE4, AVX2, AVX-512, and the portable EMU128). Highway 1.0 has no 64-bit multiply,
// so every product is built from 32 × 32 → 64-bit ones (MulEven), which every target has.
//
// Each shift count stays in 0 … 63: Highway leaves larger counts undefined (the portable target
// shifts in C++), so the helpers clamp and select instead.
//
// Included by the stages' lane code (src/*/…-inl.h) inside HWY_NAMESPACE, once per target.
#if defined(TEXSIM_LANES_WIDE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_LANES_WIDE_INL_H_
#undef TEXSIM_LANES_WIDE_INL_H_
#else
#define TEXSIM_LANES_WIDE_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The lane types: one pixel per 64-bit lane.
using DI = hn::ScalableTag<std::int64_t>;
using DU = hn::RebindToUnsigned<DI>;
using DF = hn::Rebind<double, DI>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;
using MI = hn::Mask<DI>;
// The most lanes of any target (for arrays a vector is stored to).
constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(std::int64_t);

// Lanes [0, used) of `v` handed to `set(k, value)` (a record's field): how the lane code hands
// a group of pixels on to per-pixel records.
template <class V, class Set>
HWY_INLINE void store_lanes(V v, std::size_t used, Set set) {
    HWY_ALIGN hn::TFromV<V> a[kMaxLanes];
    hn::Store(v, hn::DFromV<V>(), a);
    for (std::size_t k = 0; k < used; ++k) set(k, a[k]);
}
// Lanes [0, used) of mask `m` as `flag` or 0 (a record's flag bit).
template <class Flags>
HWY_INLINE void store_flag(MI m, std::uint8_t flag, std::size_t used, Flags flags) {
    HWY_ALIGN std::int64_t a[kMaxLanes];
    hn::Store(hn::VecFromMask(DI(), m), DI(), a);
    for (std::size_t k = 0; k < used; ++k)
        if (a[k] != 0) flags(k) = std::uint8_t(flags(k) | flag);
}

// a ≥ b and a ≤ b on signed lanes (Highway 1.0 has only < and > for 64-bit integers on x86).
HWY_INLINE MI ge(VI a, VI b) {
    return hn::Not(hn::Lt(a, b));
}
HWY_INLINE MI le(VI a, VI b) {
    return hn::Not(hn::Gt(a, b));
}

// An unsigned 128-bit value per lane.
struct Wide {
    VU lo, hi;
};

// a·b exactly, for any unsigned 64-bit a and b.
HWY_INLINE Wide mul_wide(VU a, VU b) {
    const DU du;
    const hn::Repartition<std::uint32_t, DU> d32;
    const VU low32 = hn::Set(du, 0xFFFFFFFFull);
    const VU a_hi = hn::ShiftRight<32>(a), b_hi = hn::ShiftRight<32>(b);
    const VU p00 = hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, b));
    const VU p01 = hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, b_hi));
    const VU p10 = hn::MulEven(hn::BitCast(d32, a_hi), hn::BitCast(d32, b));
    const VU p11 = hn::MulEven(hn::BitCast(d32, a_hi), hn::BitCast(d32, b_hi));
    // The middle column: below 3·2^32, so it cannot overflow.
    const VU mid =
        hn::Add(hn::Add(hn::ShiftRight<32>(p00), hn::And(p01, low32)), hn::And(p10, low32));
    Wide r;
    r.lo = hn::Or(hn::And(p00, low32), hn::ShiftLeft<32>(mid));
    r.hi = hn::Add(hn::Add(p11, hn::ShiftRight<32>(mid)),
                   hn::Add(hn::ShiftRight<32>(p01), hn::ShiftRight<32>(p10)));
    return r;
}

// a·b mod 2^64 for a, b < 2^32 (one MulEven).
HWY_INLINE VU mul32(VU a, VU b) {
    const hn::Repartition<std::uint32_t, DU> d32;
    return hn::MulEven(hn::BitCast(d32, a), hn::BitCast(d32, b));
}

// a·b for a < 2^32 and b < 2^64 with a product below 2^64.
HWY_INLINE VU mul_narrow(VU a, VU b) {
    return hn::Add(mul32(a, b), hn::ShiftLeft<32>(mul32(a, hn::ShiftRight<32>(b))));
}

// The index of the highest set bit of x ≥ 1 (0 … 63): the exponent of x converted to double.
// Rounding to 53 bits can only carry x up to the next power of two, never below its own: one
// correction step makes it exact for every x.
HWY_INLINE VU floor_log2(VU x) {
    const DU du;
    const DI di;
    // x < 2^63 as a signed value; x ≥ 2^63 has bit 63 as its highest.
    const auto top = hn::Lt(hn::BitCast(di, x), hn::Zero(di));
    const auto xd = hn::ConvertTo(DF(), hn::BitCast(di, hn::AndNot(hn::Set(du, 1ull << 63), x)));
    VU e = hn::Sub(hn::ShiftRight<52>(hn::BitCast(du, xd)), hn::Set(du, 1023));
    e = hn::Min(e, hn::Set(du, 62));
    const auto carried = hn::Eq(x >> e, hn::Zero(du)); // rounded up to 2^e
    e = hn::IfThenElse(carried, hn::Sub(e, hn::Set(du, 1)), e);
    return hn::IfThenElse(hn::RebindMask(du, top), hn::Set(du, 63), e);
}

// The same for a 128-bit x ≥ 1 (0 … 127).
HWY_INLINE VU floor_log2(const Wide& x) {
    const DU du;
    const auto high = hn::Ne(x.hi, hn::Zero(du));
    const VU in_hi =
        hn::Add(floor_log2(hn::IfThenElse(high, x.hi, hn::Set(du, 1))), hn::Set(du, 64));
    return hn::IfThenElse(high, in_hi, floor_log2(hn::IfThenElse(high, hn::Set(du, 1), x.lo)));
}

// a < b on unsigned lanes: AVX-512 compares them natively; the other targets compare signed
// lanes with the sign bits flipped (the same order).
HWY_INLINE hn::Mask<DU> lt_unsigned(VU a, VU b) {
#if HWY_TARGET <= HWY_AVX3
    return hn::Lt(a, b);
#else
    const DI di;
    const VU sign = hn::Set(DU(), std::uint64_t(1) << 63);
    return hn::RebindMask(
        DU(), hn::Lt(hn::BitCast(di, hn::Xor(a, sign)), hn::BitCast(di, hn::Xor(b, sign))));
#endif
}

// x + y (128 bits, wrapping).
HWY_INLINE Wide add_wide(const Wide& x, const Wide& y) {
    const VU lo = hn::Add(x.lo, y.lo);
    // The carry out of the low words: the sum wrapped below x.lo. Its mask is all ones (−1).
    const VU carry = hn::VecFromMask(DU(), lt_unsigned(lo, x.lo));
    return {lo, hn::Sub(hn::Add(x.hi, y.hi), carry)};
}

// ⌊x / 2^k⌋ for a per-lane 0 ≤ k ≤ 127: the low 64 bits, and in `over` the lanes where the
// result does not fit them.
HWY_INLINE VU shift_right_wide(const Wide& x, VU k, hn::Mask<DU>& over) {
    const DU du;
    const VU c63 = hn::Set(du, 63), c64 = hn::Set(du, 64);
    const auto low = hn::Lt(hn::BitCast(DI(), k), hn::Set(DI(), 64)); // k < 64
    const auto low_u = hn::RebindMask(du, low);
    const VU k_lo = hn::Min(k, c63);                             // k < 64 lanes: k
    const VU k_up = hn::Sub(c64, hn::Max(k_lo, hn::Set(du, 1))); // 64 − k, in 1 … 63
    const VU k_hi = hn::Sub(hn::Max(k, c64), c64);               // k ≥ 64 lanes: k − 64
    const VU from_lo = (x.lo >> k_lo);
    // x.hi's bits that reach the low word: none when k = 0.
    const VU carried = hn::IfThenElseZero(hn::Ne(k, hn::Zero(du)), (x.hi << k_up));
    const VU small = hn::Or(from_lo, carried);
    const VU large = (x.hi >> hn::Min(k_hi, c63));
    over = hn::And(low_u, hn::Ne((x.hi >> k_lo), hn::Zero(du)));
    return hn::IfThenElse(low_u, small, large);
}

// 2^k as a 128-bit value, per lane 0 ≤ k ≤ 127.
HWY_INLINE Wide power_of_two_wide(VU k) {
    const DU du;
    const auto low = hn::RebindMask(du, hn::Lt(hn::BitCast(DI(), k), hn::Set(DI(), 64)));
    const VU one = hn::Set(du, 1), c64 = hn::Set(du, 64), c63 = hn::Set(du, 63);
    const VU bit_lo = (one << hn::Min(k, c63));
    const VU bit_hi = (one << hn::Min(hn::Sub(hn::Max(k, c64), c64), c63));
    return {hn::IfThenElseZero(low, bit_lo), hn::IfThenZeroElse(low, bit_hi)};
}

// x · 2^−k for k per lane that may be negative (then a left shift), |k| ≤ 63, x ≥ 0 and the
// result below 2^64 either way.
HWY_INLINE VU shift_signed(VU x, VI k) {
    const DI di;
    const auto right = hn::RebindMask(DU(), ge(k, hn::Zero(di)));
    const VU kr = hn::BitCast(DU(), hn::Max(k, hn::Zero(di)));
    const VU kl = hn::BitCast(DU(), hn::Max(hn::Neg(k), hn::Zero(di)));
    return hn::IfThenElse(right, (x >> kr), (x << kl));
}

// v >> k for v ≥ 0 and 0 ≤ k ≤ 63, as an unsigned shift: the same value, and one instruction
// on AVX2 and SSE4, which have no 64-bit arithmetic shift.
HWY_INLINE VI shift_right_nonnegative(VI v, VI k) {
    const DU du;
    return hn::BitCast(DI(), hn::BitCast(du, v) >> hn::BitCast(du, k));
}

// v·2^k for a signed v, computed on the unsigned bits (no signed overflow in any target).
template <int k>
HWY_INLINE VI shift_left_signed(VI v) {
    return hn::BitCast(DI(), hn::ShiftLeft<k>(hn::BitCast(DU(), v)));
}

// v mod m in [0, m) for m > 0 and |v| < 2^50: the quotient from a double division may be one
// off either way; one correction step makes the remainder exact, the same integer on every
// target whatever the division rounded to.
HWY_INLINE VI mod_positive(VI v, VI m) {
    const DI di;
    const DF df;
    const auto vd = hn::ConvertTo(df, v), md = hn::ConvertTo(df, m);
    const auto q = hn::Floor(hn::Div(vd, md));
    // v − q·m is exact in double: every term is an integer below 2^53.
    VI r = hn::ConvertTo(di, hn::Sub(vd, hn::Mul(q, md)));
    r = hn::IfThenElse(hn::Lt(r, hn::Zero(di)), hn::Add(r, m), r);
    return hn::IfThenElse(ge(r, m), hn::Sub(r, m), r);
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_LANES_WIDE_INL_H_
