// The address stage's texel addresses over SIMD lanes (SPEC §4.3, address.layout; the layouts'
// formulas in texsim/address.hpp and docs/stage_address.md), one lookup per lane: the byte
// offsets in the texture's image of a footprint's four texels, each a column part of i plus a
// row part of j. Written once for every Highway target: the unit (address_unit.cpp) runs it on
// one lookup, the fast path on batches, the image builder on rows of texels.
#if defined(TEXSIM_ADDRESS_LAYOUT_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_ADDRESS_LAYOUT_INL_H_
#undef TEXSIM_ADDRESS_LAYOUT_INL_H_
#else
#define TEXSIM_ADDRESS_LAYOUT_INL_H_
#endif

#include "address/footprint-inl.h"
#include "lanes/wide-inl.h"
#include "texsim/address.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// Bits 0 … 4 of x (x ≥ 0) at bits 0, 2, 4, 6, 8: the interleave of a block's texel bits.
HWY_INLINE VI spread_bits(VI x) {
    const DI di;
    x = hn::And(x, hn::Set(di, 31));
    x = hn::And(hn::Or(x, hn::ShiftLeft<4>(x)), hn::Set(di, 0x0F0F));
    x = hn::And(hn::Or(x, hn::ShiftLeft<2>(x)), hn::Set(di, 0x3333));
    return hn::And(hn::Or(x, hn::ShiftLeft<1>(x)), hn::Set(di, 0x5555));
}

// The same for 0 ≤ x < 8 (a mip-pair block's local): bits 0, 1, 2 at 0, 2, 4.
HWY_INLINE VI spread_local(VI x) {
    const DI di;
    x = hn::And(hn::Or(x, hn::ShiftLeft<2>(x)), hn::Set(di, 0x33));
    return hn::And(hn::Or(x, hn::ShiftLeft<1>(x)), hn::Set(di, 0x55));
}

// a·b for 0 ≤ a, b < 2^32 with a product below 2^63 (one MulEven).
HWY_INLINE VI mul_index(VI a, VI b) {
    const DI di;
    const DU du;
    return hn::BitCast(di, mul32(hn::BitCast(du, a), hn::BitCast(du, b)));
}

// A region's value per lane: one read when the lanes share the region, as neighbouring pixels
// mostly do.
HWY_INLINE VI region_value(const std::int64_t* table, VI region) {
    const DI di;
    const VI first = hn::Set(di, hn::GetLane(region));
    if (hn::AllTrue(di, hn::Eq(region, first))) return hn::Set(di, table[hn::GetLane(region)]);
    return hn::GatherIndex(di, table, region);
}

// The column and row parts of texel addresses in region `region`; `coarse` lanes address a
// coarse parent (mip_pair: level region + 1 in the region's coarse part).
struct LayoutParts {
    VI base, pitch; // the region's first byte and block-row pitch
    MI coarse;
};

HWY_INLINE LayoutParts layout_parts(const FootprintConstants& c, VI level, VI region) {
    return {region_value(c.region_base, region), region_value(c.row_pitch, region),
            hn::Ne(level, region)};
}

// Column part of texel index i (≥ 0).
HWY_INLINE VI column_part(const FootprintConstants& c, const LayoutParts& p, VI i) {
    const DI di;
    switch (c.layout) {
    case Layout::RowMajor:
        return hn::ShiftLeft<2>(i);
    case Layout::Tiled:
        return hn::Add(hn::ShiftLeft<12>(hn::ShiftRight<5>(i)),
                       hn::ShiftLeft<2>(spread_bits(hn::And(i, hn::Set(di, 31)))));
    case Layout::MipPair:
        break;
    }
    const VI block = hn::IfThenElse(p.coarse, hn::ShiftRight<2>(i), hn::ShiftRight<3>(i));
    const VI local = hn::And(i, hn::IfThenElse(p.coarse, hn::Set(di, 3), hn::Set(di, 7)));
    const VI coarse_part = hn::IfThenElseZero(p.coarse, hn::Set(di, std::int64_t(kPairCoarseByte)));
    return hn::Add(
        hn::Add(mul_index(block, hn::Set(di, std::int64_t(kPairBlockBytes))), coarse_part),
        hn::ShiftLeft<2>(spread_local(local)));
}

// Row part of texel index j (≥ 0).
HWY_INLINE VI row_part(const FootprintConstants& c, const LayoutParts& p, VI j) {
    const DI di;
    switch (c.layout) {
    case Layout::RowMajor:
        return mul_index(j, p.pitch);
    case Layout::Tiled:
        return hn::Add(mul_index(hn::ShiftRight<5>(j), p.pitch),
                       hn::ShiftLeft<3>(spread_bits(hn::And(j, hn::Set(di, 31)))));
    case Layout::MipPair:
        break;
    }
    const VI block = hn::IfThenElse(p.coarse, hn::ShiftRight<2>(j), hn::ShiftRight<3>(j));
    const VI local = hn::And(j, hn::IfThenElse(p.coarse, hn::Set(di, 3), hn::Set(di, 7)));
    return hn::Add(mul_index(block, p.pitch), hn::ShiftLeft<3>(spread_local(local)));
}

// The four texel addresses of a footprint, in the order (i0,j0) (i1,j0) (i0,j1) (i1,j1); 0 for
// a border texel. `region`: the lookup's fine level (mip_pair: a level below it is addressed as
// its coarse parent).
struct AddressLanes {
    VI addr[4];
};

HWY_INLINE AddressLanes address_lanes(const FootprintConstants& c, const FootprintLanes& f,
                                      VI region) {
    const DI di;
    const VI zero = hn::Zero(di);
    // Only the mip-pair layout keeps a coarse level beside the fine one; the others address
    // every level in its own region.
    const LayoutParts p = layout_parts(c, f.level, c.layout == Layout::MipPair ? region : f.level);
    const VI col[2] = {column_part(c, p, hn::Max(f.i0, zero)),
                       column_part(c, p, hn::Max(f.i1, zero))};
    const VI row[2] = {hn::Add(p.base, row_part(c, p, hn::Max(f.j0, zero))),
                       hn::Add(p.base, row_part(c, p, hn::Max(f.j1, zero)))};
    const VI ii[2] = {f.i0, f.i1}, jj[2] = {f.j0, f.j1};
    AddressLanes a;
    for (int k = 0; k < 4; ++k) {
        const auto border = hn::Or(hn::Lt(ii[k & 1], zero), hn::Lt(jj[k >> 1], zero));
        a.addr[k] = hn::IfThenZeroElse(border, hn::Add(col[k & 1], row[k >> 1]));
    }
    return a;
}

// Lanes [0, used) of a footprint's addresses into `out(k).addr` (a LevelAddress).
template <class Out>
HWY_INLINE void store_addresses(const AddressLanes& a, std::size_t used, Out out) {
    for (std::size_t t = 0; t < 4; ++t)
        store_lanes(a.addr[t], used,
                    [&](std::size_t k, std::int64_t r) { out(k).addr[t] = std::uint32_t(r); });
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_ADDRESS_LAYOUT_INL_H_
