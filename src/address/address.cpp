// Texture address unit (SPEC §4.3): per-level texel indices and weights from u, v in s16.8
// level-0 texels, the wrap modes, the paper's four-number split and the memory layouts.
// Integer arithmetic only per pixel; the golden at the end is double.
#include "texsim/address.hpp"

#include <algorithm>
#include <cmath>

namespace texsim {
namespace {

constexpr int kUvFracBits = TexCoord::frac_bits; // 8
static_assert(kUvFracBits == 8, "the address arithmetic assumes u, v in s16.8");

// Vulkan's wrap formulas (textures.adoc, "Wrapping Operation"), on int64 so that any s16.8
// coordinate at any level is in range.
std::int64_t pos_mod(std::int64_t a, std::int64_t m) {
    const std::int64_t r = a % m;
    return r < 0 ? r + m : r;
}
std::int32_t wrap_repeat(std::int64_t i, int size) {
    return std::int32_t(pos_mod(i, size));
}
std::int32_t wrap_mirrored(std::int64_t i, int size) {
    const std::int64_t n = pos_mod(i, 2 * std::int64_t(size)) - size;
    const std::int64_t mirror = n >= 0 ? n : -(1 + n);
    return std::int32_t((size - 1) - mirror);
}
std::int32_t wrap_clamp_edge(std::int64_t i, int size) {
    return std::int32_t(std::clamp<std::int64_t>(i, 0, size - 1));
}
std::int32_t wrap_clamp_border(std::int64_t i, int size) {
    // clamp(i, −1, size): both ends are the border texel, reported as −1.
    return i < 0 || i >= size ? -1 : std::int32_t(i);
}

using layout::kPairBlockTexels;
using layout::kSuperblockTexels;
constexpr std::uint32_t kSuperblockBytes = 32 * 32 * 4;

std::uint32_t tiled_level_bytes(int w, int h) {
    const std::uint32_t sx = std::uint32_t(w + kSuperblockTexels - 1) / kSuperblockTexels;
    const std::uint32_t sy = std::uint32_t(h + kSuperblockTexels - 1) / kSuperblockTexels;
    return sx * sy * kSuperblockBytes;
}
std::uint32_t pair_region_bytes(int w, int h) {
    return std::uint32_t((w + 7) / 8) * std::uint32_t((h + 7) / 8) * kPairBlockTexels * 4;
}

// Golden wraps: the same modes written as periodic tiling in floating point (independent of
// the integer formulas above). i is an integer-valued double; std::fmod is exact, so the result
// is exact and inside the level for any such i (i − n·⌊i/n⌋ is not, beyond 2^53).
double golden_wrap(Wrap w, double i, int size) {
    const double n = size;
    switch (w) {
    case Wrap::Repeat: {
        const double r = std::fmod(i, n);
        return r < 0 ? r + n : r;
    }
    case Wrap::MirroredRepeat: {
        double m = std::fmod(i, 2 * n); // position in a 2n period
        if (m < 0) m += 2 * n;
        return m < n ? m : 2 * n - 1 - m;
    }
    case Wrap::ClampToEdge:
        return std::min(std::max(i, 0.0), n - 1);
    case Wrap::ClampToBorder:
        return i < 0 || i > n - 1 ? -1.0 : i;
    }
    return i;
}

} // namespace

WrapFn wrap_function(Wrap w) {
    switch (w) {
    case Wrap::Repeat:
        return wrap_repeat;
    case Wrap::MirroredRepeat:
        return wrap_mirrored;
    case Wrap::ClampToEdge:
        return wrap_clamp_edge;
    case Wrap::ClampToBorder:
        return wrap_clamp_border;
    }
    return wrap_repeat;
}

std::int32_t wrap_index(Wrap w, std::int64_t i, int size) {
    return wrap_function(w)(i, size);
}

AddressSetup make_address_setup(const MipChain& chain, const TextureBinding& b) {
    AddressSetup s;
    s.wrap_s = b.wrap_s;
    s.wrap_t = b.wrap_t;
    s.wrap_fn_s = wrap_function(b.wrap_s);
    s.wrap_fn_t = wrap_function(b.wrap_t);
    s.filter = b.filter;
    std::uint32_t tiled = 0, pair = 0;
    for (const MipLevel& l : chain.levels) {
        s.level_size.push_back({l.width, l.height});
        s.level_base.push_back(tiled);
        s.pair_base.push_back(pair);
        tiled += tiled_level_bytes(l.width, l.height);
        pair += pair_region_bytes(l.width, l.height);
    }
    s.tiled_bytes = tiled;
    s.pair_bytes = pair;
    return s;
}

AddressUnit::AddressUnit(const HardwareConfig& cfg)
    : subtexel_bits_(int(cfg.address_subtexel_bits)) {}

LevelAddress AddressUnit::level(const AddressSetup& s, TexCoord u, TexCoord v, int level,
                                bool fine) const {
    level = std::clamp(level, 0, int(s.level_size.size()) - 1);
    const int w = s.level_size[std::size_t(level)][0], h = s.level_size[std::size_t(level)][1];
    const bool nearest = s.filter == Filter::Nearest;
    // u·2^−L keeps all of u's bits: the same raw integer read with 8 + L fraction bits.
    const int frac_bits = kUvFracBits + level;
    const std::int64_t frac_mask = (std::int64_t(1) << frac_bits) - 1;
    const int drop_bits = frac_bits - subtexel_bits_;
    const std::int64_t half = nearest ? 0 : std::int64_t(1) << (frac_bits - 1); // the −0.5

    LevelAddress out;
    out.level = std::uint8_t(level);
    std::int64_t first[2];
    CoordSplit* split[2] = {&out.su, &out.sv};
    const std::int64_t raw[2] = {std::int64_t(u.raw()), std::int64_t(v.raw())};
    for (int c = 0; c < 2; ++c) {
        const std::int64_t sr = raw[c] - half;
        first[c] = sr >> frac_bits; // floor (arithmetic shift)
        const std::int64_t frac = sr & frac_mask;
        if (nearest) {
            split[c]->weight = TexelWeight::from_raw(0);
            split[c]->drop = std::uint32_t(frac);
        } else {
            const std::int64_t a = frac >> drop_bits; // top subtexel_bits, truncated
            split[c]->weight =
                TexelWeight::from_raw(a << (TexelWeight::frac_bits - subtexel_bits_));
            split[c]->drop = std::uint32_t(frac & ((std::int64_t(1) << drop_bits) - 1));
        }
    }
    const int step = nearest ? 0 : 1;
    out.i = {s.wrap_fn_s(first[0], w), s.wrap_fn_s(first[0] + step, w)};
    out.j = {s.wrap_fn_t(first[1], h), s.wrap_fn_t(first[1] + step, h)};
    out.alpha = out.su.weight;
    out.beta = out.sv.weight;
    // The four numbers: block and local of the wrapped i0 (j0), du = dv = 0.
    const int shift = fine ? 3 : 2;
    out.su.block = out.i[0] >> shift;
    out.sv.block = out.j[0] >> shift;
    out.su.local = std::uint8_t(fine ? paper_fine_local(out.i[0]) : paper_coarse_local(out.i[0]));
    out.sv.local = std::uint8_t(fine ? paper_fine_local(out.j[0]) : paper_coarse_local(out.j[0]));
    const std::uint32_t base = s.level_base[std::size_t(level)];
    for (int k = 0; k < 4; ++k) {
        const int ti = out.i[std::size_t(k & 1)], tj = out.j[std::size_t(k >> 1)];
        if (ti < 0 || tj < 0) {
            out.border_mask = std::uint8_t(out.border_mask | (1 << k));
            out.addr[std::size_t(k)] = 0;
        } else {
            out.addr[std::size_t(k)] = base + tiled_offset(ti, tj, w);
        }
    }
    return out;
}

AddressOut AddressUnit::compute(const AddressSetup& s, TexCoord u, TexCoord v,
                                const LodOut& lod) const {
    AddressOut out;
    out.fine = level(s, u, v, lod.fine, true);
    if (s.filter == Filter::Trilinear) {
        out.coarse = level(s, u, v, lod.coarse, false);
        out.two_levels = lod.gamma.raw() > 0 && out.coarse.level != out.fine.level;
    }
    return out;
}

AddressGolden address_golden(const AddressSetup& s, double u, double v, int level) {
    level = std::clamp(level, 0, int(s.level_size.size()) - 1);
    const int w = s.level_size[std::size_t(level)][0], h = s.level_size[std::size_t(level)][1];
    const bool nearest = s.filter == Filter::Nearest;
    // Coordinates (from the exact plane, toward a horizon) may be huge or infinite: limited to
    // ±2^62 texels, so that every index below converts to int64 (NaN counts as −2^62).
    const auto limit = [](double x) { return x >= -0x1p62 ? std::min(x, 0x1p62) : -0x1p62; };
    const double su = limit(std::ldexp(u, -level) - (nearest ? 0.0 : 0.5));
    const double sv = limit(std::ldexp(v, -level) - (nearest ? 0.0 : 0.5));
    const double i0 = std::floor(su), j0 = std::floor(sv);
    AddressGolden g;
    const double step = nearest ? 0 : 1;
    g.i = {std::int64_t(golden_wrap(s.wrap_s, i0, w)),
           std::int64_t(golden_wrap(s.wrap_s, i0 + step, w))};
    g.j = {std::int64_t(golden_wrap(s.wrap_t, j0, h)),
           std::int64_t(golden_wrap(s.wrap_t, j0 + step, h))};
    g.alpha = nearest ? 0 : su - i0;
    g.beta = nearest ? 0 : sv - j0;
    return g;
}

} // namespace texsim
