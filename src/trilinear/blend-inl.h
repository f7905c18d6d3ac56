// The trilinear stage over SIMD lanes (SPEC §4.4), one lookup per 64-bit lane: the exact α
// (row) lerps of four 8-bit channels side by side in the lane's 16-bit parts, the β and γ
// lerps truncated to trilinear.guard_bits in its two 32-bit parts (channels 0, 2 in one
// value, 1, 3 in another), and one final rounding, half up. Written once for every Highway
// target: the unit (trilinear.cpp) runs it on one quad, the fast path on batches.
//
// a + w·(b − a) is computed as a·(2^8 − w) + b·w: the same integer, never negative, and below
// the part's size (2^16 for the α lerps, 2^24 for the others), so no part carries into the next.
#if defined(TEXSIM_TRILINEAR_BLEND_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_TRILINEAR_BLEND_INL_H_
#undef TEXSIM_TRILINEAR_BLEND_INL_H_
#else
#define TEXSIM_TRILINEAR_BLEND_INL_H_
#endif

#include "lanes/wide-inl.h"
#include "texsim/trilinear.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

static_assert(Blend::frac_bits == 8 && BlendWeight::frac_bits == 8,
              "the parts' sizes below assume u8.8 channels and u0.8 weights");

// A level's (or the final) blend before the rounding: Blend raw of channels 0 and 2 in the
// 32-bit parts of `even`, of 1 and 3 in `odd`.
struct BlendLanes {
    VU even, odd;
};

// A texel (four 8-bit channels in the low 32 bits of a lane) spread to the lane's four 16-bit
// parts, channel 0 lowest: one byte shuffle (within each 128-bit block, as on every target).
HWY_INLINE VU spread_texel(VU t) {
    const hn::Repartition<std::uint8_t, DU> d8;
    alignas(16) static constexpr std::uint8_t kSpread[16] = {0, 0x80, 1, 0x80, 2,  0x80, 3,  0x80,
                                                             8, 0x80, 9, 0x80, 10, 0x80, 11, 0x80};
    return hn::BitCast(DU(),
                       hn::TableLookupBytesOr0(hn::BitCast(d8, t), hn::LoadDup128(d8, kSpread)));
}

// w (0 … 255) in every 16-bit part of a lane.
HWY_INLINE VU in_16bit_parts(VU w) {
    const VU w2 = hn::Or(w, hn::ShiftLeft<16>(w));
    return hn::Or(w2, hn::ShiftLeft<32>(w2));
}

// a + w·(b − a) on the 32-bit parts, truncated to guard bits: exact product 16 fraction bits,
// kept in the Blend container (the unit's lerp).
HWY_INLINE VU lerp_parts(VU a, VU b, VU w, int guard_bits) {
    const hn::Repartition<std::uint32_t, DU> d32;
    const VU w2 = hn::Or(w, hn::ShiftLeft<32>(w));
    const auto a32 = hn::BitCast(d32, a), b32 = hn::BitCast(d32, b), w32 = hn::BitCast(d32, w2);
    const auto exact = hn::Add(hn::Mul(a32, hn::Sub(hn::Set(d32, 256u), w32)), hn::Mul(b32, w32));
    const int drop = Blend::frac_bits + BlendWeight::frac_bits - guard_bits;
    return hn::BitCast(
        DU(), hn::ShiftLeftSame(hn::ShiftRightSame(exact, drop), Blend::frac_bits - guard_bits));
}

// The bilinear blend of one level: texels t00 = (i0, j0), t10 = (i1, j0), t01, t11 as spread
// by spread_texel, α and β as BlendWeight raw.
HWY_INLINE BlendLanes bilinear_lanes(VU t00, VU t10, VU t01, VU t11, VU alpha, VU beta,
                                     int guard_bits) {
    const hn::Repartition<std::uint16_t, DU> d16;
    const VU a16 = in_16bit_parts(alpha);
    const VU na16 = hn::Sub(hn::Set(DU(), 0x0100010001000100ull), a16); // 2^8 − α per part
    const auto row = [&](VU t0, VU t1) {
        return hn::BitCast(DU(), hn::Add(hn::Mul(hn::BitCast(d16, t0), hn::BitCast(d16, na16)),
                                         hn::Mul(hn::BitCast(d16, t1), hn::BitCast(d16, a16))));
    };
    const VU bottom = row(t00, t10), top = row(t01, t11); // u8.8, exact
    const VU low16 = hn::Set(DU(), 0x0000FFFF0000FFFFull);
    return {lerp_parts(hn::And(bottom, low16), hn::And(top, low16), beta, guard_bits),
            lerp_parts(hn::And(hn::ShiftRight<16>(bottom), low16),
                       hn::And(hn::ShiftRight<16>(top), low16), beta, guard_bits)};
}

// The γ lerp between two levels' blends.
HWY_INLINE BlendLanes lerp_levels(const BlendLanes& fine, const BlendLanes& coarse, VU gamma,
                                  int guard_bits) {
    return {lerp_parts(fine.even, coarse.even, gamma, guard_bits),
            lerp_parts(fine.odd, coarse.odd, gamma, guard_bits)};
}

// The final rounding, half up, to the colour's four bytes (channel 0 lowest, in the low 32
// bits of the lane).
HWY_INLINE VU round_colour(const BlendLanes& b) {
    const DU du;
    const VU half = hn::Set(du, (std::uint64_t(1) << 39) | (std::uint64_t(1) << 7));
    const VU e = hn::ShiftRight<Blend::frac_bits>(hn::Add(b.even, half));
    const VU o = hn::ShiftRight<Blend::frac_bits>(hn::Add(b.odd, half));
    const VU byte = hn::Set(du, 0xFFull);
    return hn::Or(hn::Or(hn::And(e, byte), hn::ShiftLeft<8>(hn::And(o, byte))),
                  hn::Or(hn::ShiftLeft<16>(hn::And(hn::ShiftRight<32>(e), byte)),
                         hn::ShiftLeft<24>(hn::And(hn::ShiftRight<32>(o), byte))));
}

// Channel 3 (T) before the rounding, Blend raw.
HWY_INLINE VU unrounded_t(const BlendLanes& b) {
    return hn::ShiftRight<32>(b.odd);
}

// A texel (low 32 bits, channel 0 lowest) as a blend: its channels on the Blend grid, as
// NEAREST hands them on (the rounding gives the texel back).
HWY_INLINE BlendLanes texel_blend(VU t) {
    const DU du;
    const VU spread = spread_texel(t); // channel c in bits 16c … 16c + 15
    const VU parts = hn::Set(du, 0x0000FFFF0000FFFFull);
    return {hn::ShiftLeft<Blend::frac_bits>(hn::And(spread, parts)),
            hn::ShiftLeft<Blend::frac_bits>(hn::And(hn::ShiftRight<16>(spread), parts))};
}

// Lanes [0, used) of a blend into per-pixel records: `out(k)` is lane k's TrilinearOut.
template <class Out>
HWY_INLINE void store_blend(const BlendLanes& b, std::size_t used, Out out) {
    const auto part = [](std::uint64_t x, int half) {
        return Blend::from_raw(std::int64_t(x >> (32 * half) & 0xFFFFFFFFu));
    };
    store_lanes(b.even, used, [&](std::size_t k, std::uint64_t e) {
        out(k).unrounded[0] = part(e, 0);
        out(k).unrounded[2] = part(e, 1);
    });
    store_lanes(b.odd, used, [&](std::size_t k, std::uint64_t o) {
        out(k).unrounded[1] = part(o, 0);
        out(k).unrounded[3] = part(o, 1);
    });
    store_lanes(round_colour(b), used, [&](std::size_t k, std::uint64_t c) {
        out(k).color = unpack_rgba8(std::uint32_t(c));
    });
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_TRILINEAR_BLEND_INL_H_
