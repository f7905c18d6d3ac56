// Texture address unit (SPEC §4.3), per pixel: the footprint (indices, weights, wraps) and the
// texel addresses in the layout are the lane code of footprint-inl.h and layout-inl.h run on
// one lookup; the paper's four-number split (the trace's fields) and the border mask are made
// here from its indices.
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "address/address_unit.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

#include "address/footprint-inl.h"
#include "address/layout-inl.h"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// The footprint of one lookup: every lane holds it, lane 0 is read.
void footprint_one(const FootprintConstants& c, TexCoord u, TexCoord v, int level, int region,
                   LevelAddress& out, std::array<std::uint32_t, 2>& frac) {
    const DI di;
    const FootprintLanes f =
        footprint_lanes(c, hn::Set(di, std::int64_t(u.raw())), hn::Set(di, std::int64_t(v.raw())),
                        hn::Set(di, level));
    const auto one = [&](std::size_t) -> LevelAddress& { return out; };
    store_footprint(f, 1, one, [&](std::size_t) -> std::array<std::uint32_t, 2>& { return frac; });
    store_addresses(address_lanes(c, f, hn::Set(di, region)), 1, one);
}

// Byte offsets of texels (i, j) for i = 0 … count−1 of a row j (the image builder's).
void row_offsets_lanes(const FootprintConstants& c, int level, int region, int j, int count,
                       std::uint32_t* out) {
    const DI di;
    const std::size_t lanes = hn::Lanes(di);
    HWY_ALIGN std::int64_t iota[kMaxLanes];
    for (std::size_t k = 0; k < lanes; ++k) iota[k] = std::int64_t(k);
    FootprintLanes f;
    f.level = hn::Set(di, level);
    f.j0 = f.j1 = hn::Set(di, j);
    const VI reg = hn::Set(di, region);
    for (int i = 0; i < count; i += int(lanes)) {
        f.i0 = f.i1 = hn::Add(hn::Load(di, iota), hn::Set(di, i));
        const AddressLanes a = address_lanes(c, f, reg);
        HWY_ALIGN std::int64_t addr[kMaxLanes];
        hn::Store(a.addr[0], di, addr);
        for (std::size_t k = 0; k < lanes && i + int(k) < count; ++k)
            out[i + int(k)] = std::uint32_t(addr[k]);
    }
}

// One index through a wrap mode.
std::int32_t wrap_one(Wrap w, std::int64_t i, int size) {
    const DI di;
    const VI n = hn::Set(di, size);
    return std::int32_t(hn::GetLane(wrap_lanes(w, false, hn::Set(di, i), n, n)));
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <algorithm>
#include <vector>

namespace texsim {

HWY_EXPORT(footprint_one);
HWY_EXPORT(row_offsets_lanes);
HWY_EXPORT(wrap_one);

std::int32_t wrap_index(Wrap w, std::int64_t i, int size) {
    return HWY_DYNAMIC_DISPATCH(wrap_one)(w, i, size);
}

namespace {

template <Wrap W>
std::int32_t wrap_with(std::int64_t i, int size) {
    return wrap_index(W, i, size);
}

} // namespace

WrapFn wrap_function(Wrap w) {
    switch (w) {
    case Wrap::Repeat:
        return wrap_with<Wrap::Repeat>;
    case Wrap::MirroredRepeat:
        return wrap_with<Wrap::MirroredRepeat>;
    case Wrap::ClampToEdge:
        return wrap_with<Wrap::ClampToEdge>;
    case Wrap::ClampToBorder:
        return wrap_with<Wrap::ClampToBorder>;
    }
    return wrap_with<Wrap::Repeat>;
}

AddressUnit::AddressUnit(const HardwareConfig& cfg)
    : subtexel_bits_(int(cfg.address_subtexel_bits)) {}

FootprintConstants AddressUnit::constants(const AddressSetup& s) const {
    return constants_of(s, subtexel_bits_);
}

FootprintConstants AddressUnit::constants_of(const AddressSetup& s, int subtexel_bits) {
    const auto power_of_two = [](int n) { return n > 0 && (n & (n - 1)) == 0; };
    FootprintConstants c;
    c.width = s.level_size[0][0];
    c.height = s.level_size[0][1];
    c.masked_s = s.wrap_s == Wrap::Repeat && power_of_two(c.width);
    c.masked_t = s.wrap_t == Wrap::Repeat && power_of_two(c.height);
    c.wrap_s = s.wrap_s;
    c.wrap_t = s.wrap_t;
    c.nearest = s.filter == Filter::Nearest;
    c.subtexel_bits = subtexel_bits;
    c.last_level = int(s.level_size.size()) - 1;
    c.layout = s.layout;
    c.region_base = s.region_base.data();
    c.row_pitch = s.row_pitch.data();
    return c;
}

LevelAddress AddressUnit::level(const AddressSetup& s, TexCoord u, TexCoord v, int level,
                                int region) const {
    LevelAddress out;
    std::array<std::uint32_t, 2> frac{};
    const FootprintConstants c = constants(s);
    // The lane code clamps the level to the chain; the region with it.
    level = std::clamp(level, 0, c.last_level);
    region = std::clamp(region, 0, c.last_level);
    HWY_DYNAMIC_DISPATCH(footprint_one)(c, u, v, level, region, out, frac);
    complete(s, out, frac, region);
    return out;
}

void texel_row_offsets(const AddressSetup& s, int level, int region, int j, int count,
                       std::uint32_t* out) {
    HWY_DYNAMIC_DISPATCH(row_offsets_lanes)
    (AddressUnit::constants_of(s, 0), level, region, j, count, out);
}

std::uint32_t texel_offset(const AddressSetup& s, int level, int region, int i, int j) {
    std::vector<std::uint32_t> row(std::size_t(i) + 1);
    texel_row_offsets(s, level, region, j, i + 1, row.data());
    return row[std::size_t(i)];
}

void AddressUnit::complete(const AddressSetup& s, LevelAddress& out,
                           const std::array<std::uint32_t, 2>& frac, int region) const {
    const int level = out.level;
    // A level is split (and addressed, layout-inl.h) as the lookup's fine level or as the
    // coarse parent below it.
    const bool fine = level == region;
    // The four numbers: block and local of the wrapped i0 (j0) in the level's block grid,
    // offset by du_L, dv_L (0 unless compressed); the weight is α (β), `drop` the fraction
    // bits below it.
    const int du = s.grid ? grid_offset(s.grid->du, level) : 0;
    const int dv = s.grid ? grid_offset(s.grid->dv, level) : 0;
    const bool nearest = s.filter == Filter::Nearest;
    const int drop_bits = TexCoord::frac_bits + level - (nearest ? 0 : subtexel_bits_);
    const std::uint32_t drop_mask = nearest ? ~0u : (std::uint32_t(1) << drop_bits) - 1;
    out.su.weight = out.alpha;
    out.sv.weight = out.beta;
    out.su.drop = frac[0] & drop_mask;
    out.sv.drop = frac[1] & drop_mask;
    const GridSplit su = grid_split(out.i[0], du, fine), sv = grid_split(out.j[0], dv, fine);
    out.su.block = su.block;
    out.sv.block = sv.block;
    out.su.local = su.local;
    out.sv.local = sv.local;
    out.border_mask = 0;
    for (std::size_t k = 0; k < 4; ++k) {
        if (out.i[k & 1] < 0 || out.j[k >> 1] < 0)
            out.border_mask = std::uint8_t(out.border_mask | (1 << k));
        else if (s.grid)
            out.addr[k] = compressed_block_offset(s, level, out.i[k & 1], out.j[k >> 1]);
    }
}

AddressOut AddressUnit::compute(const AddressSetup& s, TexCoord u, TexCoord v,
                                const LodOut& lod) const {
    AddressOut out;
    out.fine = level(s, u, v, lod.fine, lod.fine);
    if (s.filter == Filter::Trilinear) {
        out.coarse = level(s, u, v, lod.coarse, out.fine.level);
        out.two_levels = lod.gamma.raw() > 0 && out.coarse.level != out.fine.level;
    }
    return out;
}

} // namespace texsim
#endif // HWY_ONCE
