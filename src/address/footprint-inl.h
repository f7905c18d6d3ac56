// The address stage's footprint over SIMD lanes (SPEC §4.3), one lookup per lane: per level
// s = u·2^−L − 0.5, i0 = ⌊s⌋, α = the top address.subtexel_bits of frac(s), the same for v,
// and the wrapped texel indices (−1 for the border texel). Written once for every Highway
// target; constants from AddressUnit::constants(). The paper's four-number split and the
// layouts' addresses are the unit's (address.cpp), made from these indices.
#if defined(TEXSIM_ADDRESS_FOOTPRINT_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_ADDRESS_FOOTPRINT_INL_H_
#undef TEXSIM_ADDRESS_FOOTPRINT_INL_H_
#else
#define TEXSIM_ADDRESS_FOOTPRINT_INL_H_
#endif

#include "lanes/wide-inl.h"
#include "texsim/address.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// One level's bilinear footprint per lane.
struct FootprintLanes {
    VI level;          // 0 … last
    VI i0, i1, j0, j1; // wrapped; −1 = border (NEAREST: i1 = i0, j1 = j0)
    VI alpha, beta;    // TexelWeight raw (u0.8); 0 for NEAREST
    VI frac_u, frac_v; // frac(s) with 8 + L bits (CoordSplit::drop comes from it)
    VI width;          // the level's width (the fetch's row pitch)
};

// A texel index through an axis's wrap mode (Vulkan's formulas, as in address.cpp's golden
// tiling): `masked` for a repeat of a power-of-two size, `mask` = size − 1.
HWY_INLINE VI wrap_lanes(Wrap mode, bool masked, VI i, VI size, VI mask) {
    const DI di;
    const VI zero = hn::Zero(di), minus_one = hn::Set(di, -1);
    switch (mode) {
    case Wrap::Repeat:
        return masked ? hn::And(i, mask) : mod_positive(i, size);
    case Wrap::MirroredRepeat: {
        const VI n = hn::Sub(mod_positive(i, hn::Add(size, size)), size);
        const VI mirror = hn::IfThenElse(hn::Lt(n, zero), hn::Sub(minus_one, n), n); // −(1 + n)
        return hn::Sub(hn::Add(size, minus_one), mirror);
    }
    case Wrap::ClampToEdge:
        return hn::Min(hn::Max(i, zero), hn::Add(size, minus_one));
    case Wrap::ClampToBorder:
        break;
    }
    return hn::IfThenElse(hn::Or(hn::Lt(i, zero), ge(i, size)), minus_one, i);
}

// u, v: TexCoord raw (s16.8) in level-0 texels; level: the LOD's choice (clamped here to the
// texture's levels).
HWY_INLINE FootprintLanes footprint_lanes(const FootprintConstants& c, VI u, VI v, VI level) {
    const DI di;
    const DU du;
    const VI one = hn::Set(di, 1);
    FootprintLanes f;
    f.level = hn::Min(hn::Max(level, hn::Zero(di)), hn::Set(di, c.last_level));
    // u·2^−L keeps all of u's bits: the same raw integer read with 8 + L fraction bits.
    const VI frac_bits = hn::Add(f.level, hn::Set(di, TexCoord::frac_bits));
    const VU frac_bits_u = hn::BitCast(du, frac_bits);
    // The −0.5 of the linear filters: 2^(frac_bits − 1).
    const VI half = c.nearest
                        ? hn::Zero(di)
                        : hn::BitCast(di, hn::Set(du, 1) << hn::Sub(frac_bits_u, hn::Set(du, 1)));
    const VI su = hn::Sub(u, half), sv = hn::Sub(v, half);
    const VI first_u = su >> frac_bits, first_v = sv >> frac_bits; // floor
    const VI frac_mask = hn::Sub(hn::BitCast(di, hn::Set(du, 1) << frac_bits_u), one);
    f.frac_u = hn::And(su, frac_mask);
    f.frac_v = hn::And(sv, frac_mask);
    if (c.nearest) {
        f.alpha = f.beta = hn::Zero(di);
    } else {
        // The top subtexel_bits of the fraction (truncated), as TexelWeight raw.
        const VI drop = hn::Sub(frac_bits, hn::Set(di, c.subtexel_bits));
        const int up = TexelWeight::frac_bits - c.subtexel_bits;
        f.alpha = hn::ShiftLeftSame(shift_right_nonnegative(f.frac_u, drop), up);
        f.beta = hn::ShiftLeftSame(shift_right_nonnegative(f.frac_v, drop), up);
    }
    // The level's size: max(1, size >> L).
    f.width = hn::Max(shift_right_nonnegative(hn::Set(di, c.width), f.level), one);
    const VI height = hn::Max(shift_right_nonnegative(hn::Set(di, c.height), f.level), one);
    const VI mask_s = hn::Sub(f.width, one), mask_t = hn::Sub(height, one);
    const VI step = c.nearest ? hn::Zero(di) : one;
    f.i0 = wrap_lanes(c.wrap_s, c.masked_s, first_u, f.width, mask_s);
    f.i1 = wrap_lanes(c.wrap_s, c.masked_s, hn::Add(first_u, step), f.width, mask_s);
    f.j0 = wrap_lanes(c.wrap_t, c.masked_t, first_v, height, mask_t);
    f.j1 = wrap_lanes(c.wrap_t, c.masked_t, hn::Add(first_v, step), height, mask_t);
    return f;
}

// Lanes [0, used) of a footprint into per-pixel records: `out(k)` is lane k's LevelAddress
// (level, indices, weights; the split and the addresses are AddressUnit::complete's) and
// `frac(k)` its fractions (frac_u, frac_v), from which the split's `drop` comes.
template <class Out, class Frac>
HWY_INLINE void store_footprint(const FootprintLanes& f, std::size_t used, Out out, Frac frac) {
    using I32 = std::int32_t;
    store_lanes(f.level, used,
                [&](std::size_t k, std::int64_t r) { out(k).level = std::uint8_t(r); });
    store_lanes(f.i0, used, [&](std::size_t k, std::int64_t r) { out(k).i[0] = I32(r); });
    store_lanes(f.i1, used, [&](std::size_t k, std::int64_t r) { out(k).i[1] = I32(r); });
    store_lanes(f.j0, used, [&](std::size_t k, std::int64_t r) { out(k).j[0] = I32(r); });
    store_lanes(f.j1, used, [&](std::size_t k, std::int64_t r) { out(k).j[1] = I32(r); });
    store_lanes(f.alpha, used,
                [&](std::size_t k, std::int64_t r) { out(k).alpha = TexelWeight::from_raw(r); });
    store_lanes(f.beta, used,
                [&](std::size_t k, std::int64_t r) { out(k).beta = TexelWeight::from_raw(r); });
    store_lanes(f.frac_u, used,
                [&](std::size_t k, std::int64_t r) { frac(k)[0] = std::uint32_t(r); });
    store_lanes(f.frac_v, used,
                [&](std::size_t k, std::int64_t r) { frac(k)[1] = std::uint32_t(r); });
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_ADDRESS_FOOTPRINT_INL_H_
