// Address unit (include/texsim/address.hpp, SPEC §4.3): wrap modes against brute-force
// references built by walking the periodic tiling, the unit against the double golden on random
// and hand-picked coordinates (texel centres, boundaries, far outside), and the memory layouts
// (tiled, row-major, mip pair) as bijections with the documented bit fields.

#include <texsim/address.hpp>
#include <texsim/golden_scale.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <vector>

namespace {

using namespace texsim;

constexpr Wrap kWraps[] = {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge,
                           Wrap::ClampToBorder};

// Brute-force wrap tables over [−R, R): walk outward from 0 texel by texel.
struct WrapTable {
    std::int64_t r;
    std::vector<std::int32_t> v; // index i + r
    std::int32_t at(std::int64_t i) const { return v[std::size_t(i + r)]; }
};
WrapTable brute_wrap(Wrap w, int n, std::int64_t r) {
    WrapTable t{r, std::vector<std::int32_t>(std::size_t(2 * r))};
    std::vector<std::int32_t> pos(static_cast<std::size_t>(r)); // i = 0, 1, …
    switch (w) {
    case Wrap::Repeat: {
        // Repeated copies: count up, jump back to 0 after n − 1.
        int val = 0;
        for (auto& p : pos) p = val, val = val + 1 == n ? 0 : val + 1;
        // Negative side: count down from n − 1.
        val = n - 1;
        for (std::int64_t i = -1; i >= -r; --i)
            t.v[std::size_t(i + r)] = val, val = val == 0 ? n - 1 : val - 1;
        break;
    }
    case Wrap::MirroredRepeat: {
        // Bounce between the edges, repeating the edge texel; the negative side is the mirror
        // image about −1/2: value(−1 − i) = value(i).
        int val = 0, dir = 1;
        for (auto& p : pos) {
            p = val;
            if (val + dir < 0 || val + dir > n - 1)
                dir = -dir;
            else
                val += dir;
        }
        for (std::int64_t i = -1; i >= -r; --i) t.v[std::size_t(i + r)] = pos[std::size_t(-1 - i)];
        break;
    }
    case Wrap::ClampToEdge:
        for (std::int64_t i = 0; i < r; ++i)
            pos[std::size_t(i)] = std::int32_t(std::min<std::int64_t>(i, n - 1));
        for (std::int64_t i = -1; i >= -r; --i) t.v[std::size_t(i + r)] = 0;
        break;
    case Wrap::ClampToBorder:
        for (std::int64_t i = 0; i < r; ++i) pos[std::size_t(i)] = i < n ? std::int32_t(i) : -1;
        for (std::int64_t i = -1; i >= -r; --i) t.v[std::size_t(i + r)] = -1;
        break;
    }
    for (std::int64_t i = 0; i < r; ++i) t.v[std::size_t(i + r)] = pos[std::size_t(i)];
    return t;
}

MipChain flat_chain(int w, int h) {
    MipLevel l0;
    l0.width = w;
    l0.height = h;
    l0.texels.assign(std::size_t(w) * h, Rgba8{1, 2, 3, 4});
    return build_mip_chain("t", l0);
}

AddressSetup setup_for(int w, int h, Wrap ws, Wrap wt, Filter f = Filter::Trilinear,
                       Layout layout = Layout::MipPair) {
    TextureBinding b;
    b.wrap_s = ws;
    b.wrap_t = wt;
    b.filter = f;
    return make_address_setup(flat_chain(w, h), b, layout);
}

AddressUnit unit_with(int subtexel_bits) {
    HardwareConfig cfg;
    cfg.address_subtexel_bits = subtexel_bits;
    return AddressUnit(cfg);
}

TexCoord coord_raw(std::int64_t raw) {
    return TexCoord::from_raw(raw);
}

// Bit k of x at bit 2k + at (the layouts' interleave, written bit by bit).
std::uint32_t interleave(int x, int bits, int at) {
    std::uint32_t r = 0;
    for (int k = 0; k < bits; ++k) r |= std::uint32_t(x >> k & 1) << (2 * k + at);
    return r;
}

// The byte offset of texel (i, j) of `level` in region `region` by the layouts' formulas as
// docs/stage_address.md writes them, from the level sizes alone (not the setup's tables).
std::uint32_t expected_offset(const AddressSetup& s, int level, int region, int i, int j) {
    if (s.layout != Layout::MipPair) region = level; // every level its own region
    std::uint32_t base = 0;
    const auto size = [&](int L) { return s.level_size[std::size_t(L)]; };
    const auto region_bytes = [&](int L) -> std::uint32_t {
        const int w = size(L)[0], h = size(L)[1];
        switch (s.layout) {
        case Layout::RowMajor:
            return std::uint32_t(w * h * 4);
        case Layout::Tiled:
            return std::uint32_t(((w + 31) / 32) * ((h + 31) / 32) * 4096);
        case Layout::MipPair:
            break;
        }
        return std::uint32_t(((w + 7) / 8) * ((h + 7) / 8) * 320);
    };
    for (int L = 0; L < region; ++L) base += region_bytes(L);
    const int w = size(region)[0];
    switch (s.layout) {
    case Layout::RowMajor:
        return base + std::uint32_t(4 * (j * w + i));
    case Layout::Tiled:
        return base + std::uint32_t(((j / 32) * ((w + 31) / 32) + i / 32) * 4096) +
               interleave(i % 32, 5, 2) + interleave(j % 32, 5, 3);
    case Layout::MipPair:
        break;
    }
    const std::uint32_t blocks_per_row = std::uint32_t((w + 7) / 8);
    if (level == region) // fine: 8×8 texels a block
        return base + ((std::uint32_t(j / 8) * blocks_per_row + std::uint32_t(i / 8)) * 320) +
               interleave(i % 8, 3, 2) + interleave(j % 8, 3, 3);
    // coarse parent: 4×4 texels, after the block's 64 fine ones
    return base + ((std::uint32_t(j / 4) * blocks_per_row + std::uint32_t(i / 4)) * 320) + 256 +
           interleave(i % 4, 2, 2) + interleave(j % 4, 2, 3);
}

// Checks one level address against the golden and the split's own invariants; returns the
// number of failures. `fine`: the level is the lookup's fine level, else a coarse parent of
// the level above (level 0 has none: fine).
int check_level(const AddressUnit& unit, const AddressSetup& s, std::int64_t ur, std::int64_t vr,
                int level, bool fine) {
    const int sb = unit.subtexel_bits();
    const int region = fine ? level : std::max(level - 1, 0);
    fine = region == level;
    const LevelAddress a = unit.level(s, coord_raw(ur), coord_raw(vr), level, region);
    const AddressGolden g =
        address_golden(s, std::ldexp(double(ur), -8), std::ldexp(double(vr), -8), level);
    int bad = 0;
    bad += a.level != level;
    bad += a.i[0] != g.i[0] || a.i[1] != g.i[1] || a.j[0] != g.j[0] || a.j[1] != g.j[1];
    // α is golden α truncated to sb bits; weight and drop together are the exact fraction.
    const int fbits = 8 + level;
    const CoordSplit* sp[2] = {&a.su, &a.sv};
    const double gw[2] = {g.alpha, g.beta};
    for (int c = 0; c < 2; ++c) {
        const auto frac = std::int64_t(std::ldexp(gw[c], fbits)); // exact
        if (s.filter == Filter::Nearest) {
            bad += sp[c]->weight.raw() != 0;
            continue;
        }
        bad += sp[c]->weight.raw() != (std::int64_t(std::floor(std::ldexp(gw[c], sb))) << (8 - sb));
        const std::int64_t rebuilt =
            (std::int64_t(sp[c]->weight.raw() >> (8 - sb)) << (fbits - sb)) | sp[c]->drop;
        bad += rebuilt != frac;
        bad += sp[c]->drop >> (fbits - sb) != 0;
    }
    bad += a.alpha != a.su.weight || a.beta != a.sv.weight;
    // Block and local of the wrapped i0, j0 rebuild it.
    const int scale = fine ? 8 : 4;
    bad += a.su.block * scale + a.su.local != a.i[0];
    bad += a.sv.block * scale + a.sv.local != a.j[0];
    bad += a.su.local >= scale || a.sv.local >= scale;
    // Addresses and border mask.
    for (int k = 0; k < 4; ++k) {
        const int ti = a.i[std::size_t(k & 1)], tj = a.j[std::size_t(k >> 1)];
        const bool border = ti < 0 || tj < 0;
        bad += bool(a.border_mask >> k & 1) != border;
        bad += a.addr[std::size_t(k)] != (border ? 0u : expected_offset(s, level, region, ti, tj));
    }
    return bad;
}

} // namespace

TEST_CASE("wrap modes match brute-force tilings for sizes 1 … 256, far outside") {
    const std::int64_t r = (std::int64_t(1) << 16) + 7;
    for (int n : {1, 2, 3, 5, 7, 8, 13, 64, 100, 256}) {
        for (Wrap w : kWraps) {
            const WrapTable t = brute_wrap(w, n, r);
            long bad = 0;
            for (std::int64_t i = -r; i < r; ++i) bad += wrap_index(w, i, n) != t.at(i);
            INFO("size ", n, " wrap ", to_string(w));
            CHECK(bad == 0);
            // The function bound at setup is the same function.
            CHECK((wrap_function(w) != nullptr));
            CHECK(wrap_function(w)(-12345, n) == t.at(-12345));
        }
    }
}

TEST_CASE("wrap modes on indices far beyond s16.8 (periodicity)") {
    for (int n : {1, 3, 64, 100}) {
        for (std::int64_t i :
             {std::int64_t(1) << 40, -(std::int64_t(1) << 40) + 3, std::int64_t(987654321)}) {
            const std::int64_t red = ((i % n) + n) % n;
            CHECK(wrap_index(Wrap::Repeat, i, n) == red);
            CHECK(wrap_index(Wrap::MirroredRepeat, i, n) ==
                  wrap_index(Wrap::MirroredRepeat, i % (2 * n), n));
            CHECK(wrap_index(Wrap::ClampToEdge, i, n) == (i < 0 ? 0 : n - 1));
            CHECK(wrap_index(Wrap::ClampToBorder, i, n) == -1);
        }
    }
}

TEST_CASE("address unit against the golden: random coordinates over all of s16.8") {
    std::mt19937_64 gen(20240601);
    const std::array<std::array<int, 2>, 8> sizes{
        {{1, 1}, {1, 64}, {256, 2}, {64, 64}, {100, 37}, {3, 5}, {256, 256}, {1000, 1}}};
    long bad = 0, checked = 0;
    for (int sb : {8, 4, 1}) {
        const AddressUnit unit = unit_with(sb);
        for (const auto& sz : sizes)
            for (Wrap ws : kWraps)
                for (Filter f : {Filter::Bilinear, Filter::Nearest}) {
                    // Each layout in turn (the addresses against expected_offset).
                    const AddressSetup s = setup_for(sz[0], sz[1], ws, kWraps[(int(ws) + 1) % 4], f,
                                                     Layout((int(ws) + int(f)) % 3));
                    for (int n = 0; n < 600; ++n) {
                        // Half anywhere in s16.8, half within a few texels of the texture.
                        const std::int64_t span =
                            n % 2 ? (std::int64_t(1) << 24) : std::int64_t(sz[0] + 8) << 9;
                        const std::int64_t ur =
                            std::int64_t(gen() % std::uint64_t(span)) - span / 2;
                        const std::int64_t vr =
                            std::int64_t(gen() % std::uint64_t(span)) - span / 2;
                        const int level = int(gen() % std::uint64_t(s.level_size.size()));
                        bad += check_level(unit, s,
                                           std::clamp<std::int64_t>(ur, -(1 << 23), (1 << 23) - 1),
                                           std::clamp<std::int64_t>(vr, -(1 << 23), (1 << 23) - 1),
                                           level, n % 3 != 0);
                        ++checked;
                    }
                }
    }
    MESSAGE(checked, " level addresses checked against the golden");
    CHECK(bad == 0);
}

TEST_CASE("texel centres, texel boundaries and the extremes of s16.8") {
    const AddressUnit unit = unit_with(8);
    const AddressSetup s = setup_for(64, 16, Wrap::Repeat, Wrap::ClampToEdge);
    const AddressSetup sn = setup_for(64, 16, Wrap::Repeat, Wrap::ClampToEdge, Filter::Nearest);
    for (int level = 0; level < 4; ++level)
        for (int i = -70; i < 70; ++i) {
            // Centre of texel i at this level: u = (i + 1/2)·2^L → i0 = i, α = 0.
            const std::int64_t centre = (std::int64_t(2 * i + 1) << (7 + level));
            LevelAddress a = unit.level(s, coord_raw(centre), coord_raw(0), level, level);
            CHECK(a.i[0] == wrap_index(Wrap::Repeat, i, 64 >> level));
            CHECK(a.alpha.raw() == 0);
            CHECK(a.su.drop == 0);
            // Left boundary of texel i: u = i·2^L → halfway between i − 1 and i.
            const std::int64_t edge = std::int64_t(i) << (8 + level);
            a = unit.level(s, coord_raw(edge), coord_raw(0), level, level);
            CHECK(a.i[0] == wrap_index(Wrap::Repeat, i - 1, 64 >> level));
            CHECK(a.i[1] == wrap_index(Wrap::Repeat, i, 64 >> level));
            CHECK(a.alpha.raw() == 128);
            // NEAREST on the boundary takes texel i, on the LSB below it texel i − 1.
            CHECK(unit.level(sn, coord_raw(edge), coord_raw(0), level, level).i[0] ==
                  wrap_index(Wrap::Repeat, i, 64 >> level));
            CHECK(unit.level(sn, coord_raw(edge - 1), coord_raw(0), level, level).i[0] ==
                  wrap_index(Wrap::Repeat, i - 1, 64 >> level));
            CHECK(check_level(unit, s, centre, edge, level, level % 2 == 0) == 0);
        }
    // The extremes of s16.8, every mode and level.
    for (Wrap w : kWraps) {
        const AddressSetup e = setup_for(100, 37, w, w);
        for (std::int64_t r : {-(std::int64_t(1) << 23), (std::int64_t(1) << 23) - 1,
                               std::int64_t(-1), std::int64_t(0)})
            for (int level = 0; level < int(e.level_size.size()); ++level)
                CHECK(check_level(unit, e, r, -r - 1, level, true) == 0);
    }
}

TEST_CASE("1×1, 1×64 and 256×2 textures: every wrap mode stays inside the level") {
    const AddressUnit unit = unit_with(8);
    for (const auto& sz : std::array<std::array<int, 2>, 3>{{{1, 1}, {1, 64}, {256, 2}}})
        for (Wrap w : kWraps) {
            const AddressSetup s = setup_for(sz[0], sz[1], w, w);
            for (int level = 0; level < int(s.level_size.size()); ++level)
                for (std::int64_t r = -3000; r < 3000; r += 37) {
                    const LevelAddress a =
                        unit.level(s, coord_raw(r * 64), coord_raw(-r * 11), level, level);
                    const int lw = s.level_size[std::size_t(level)][0],
                              lh = s.level_size[std::size_t(level)][1];
                    for (int k = 0; k < 2; ++k) {
                        const bool border_ok = w == Wrap::ClampToBorder;
                        CHECK(((a.i[std::size_t(k)] >= 0 && a.i[std::size_t(k)] < lw) ||
                               (border_ok && a.i[std::size_t(k)] == -1)));
                        CHECK(((a.j[std::size_t(k)] >= 0 && a.j[std::size_t(k)] < lh) ||
                               (border_ok && a.j[std::size_t(k)] == -1)));
                    }
                    // A 1-texel side: repeat, mirror and clamp always give texel 0.
                    if (lw == 1 && w != Wrap::ClampToBorder) CHECK((a.i[0] == 0 && a.i[1] == 0));
                }
        }
}

TEST_CASE("compute: filters and levels from LodOut") {
    const AddressUnit unit = unit_with(8);
    const AddressSetup tri = setup_for(64, 64, Wrap::Repeat, Wrap::Repeat, Filter::Trilinear);
    LodOut lod;
    lod.fine = 2;
    lod.coarse = 3;
    lod.gamma = LodWeight::from_raw(77);
    const TexCoord u = coord_raw(1234), v = coord_raw(-5678);
    AddressOut o = unit.compute(tri, u, v, lod);
    CHECK(o.two_levels);
    CHECK(o.fine.level == 2);
    CHECK(o.coarse.level == 3);
    CHECK(o.coarse.su.local < 4);
    CHECK(o.coarse.su.block * 4 + o.coarse.su.local == o.coarse.i[0]);
    CHECK(o.fine.su.block * 8 + o.fine.su.local == o.fine.i[0]);
    lod.gamma = LodWeight::from_raw(0);
    CHECK_FALSE(unit.compute(tri, u, v, lod).two_levels);
    lod.coarse = 2; // last level: coarse clamped to fine
    lod.gamma = LodWeight::from_raw(77);
    CHECK_FALSE(unit.compute(tri, u, v, lod).two_levels);
    const AddressSetup nn = setup_for(64, 64, Wrap::Repeat, Wrap::Repeat, Filter::Nearest);
    o = unit.compute(nn, u, v, lod);
    CHECK_FALSE(o.two_levels);
    CHECK(o.fine.alpha.raw() == 0);
    CHECK(o.fine.i[0] == o.fine.i[1]);
    CHECK(o.fine.i[0] == ((1234 >> 10) & 15)); // ⌊u / 4⌋ at level 2 (16 texels)
}

TEST_CASE("the paper's local coordinates with du = 0 are the low index bits") {
    for (std::int64_t i = -100; i < 100; ++i) {
        CHECK(paper_fine_local(i) == int(((i % 8) + 8) % 8));
        CHECK(paper_coarse_local(i) == int(((i % 4) + 4) % 4));
    }
    // With an offset grid (compressed maps) the formula keeps its printed form.
    CHECK(paper_fine_local(5, 2) == ((5 - 2) & 7) + 2);
    CHECK(paper_coarse_local(5, 2) == ((5 - 1) & 3) + 1);
}

TEST_CASE("tiled and row-major layouts: a bijection onto each level with nibble, Morton and "
          "superblock fields") {
    // Z order written as recursive quadrant numbering (independent of bit interleaving).
    auto z_order = [](int bx, int by) {
        int m = 0;
        for (int bit = 2; bit >= 0; --bit) m = m * 4 + (by >> bit & 1) * 2 + (bx >> bit & 1);
        return m;
    };
    for (const auto& sz : std::array<std::array<int, 2>, 6>{
             {{64, 64}, {100, 37}, {1, 64}, {256, 2}, {33, 33}, {1, 1}}}) {
        TextureBinding b;
        const MipChain chain = flat_chain(sz[0], sz[1]);
        const AddressSetup s = make_address_setup(chain, b, Layout::Tiled);
        const AddressSetup r = make_address_setup(chain, b, Layout::RowMajor);
        std::set<std::uint32_t> all;
        long bad = 0;
        std::uint32_t expect_base = 0, row_base = 0;
        for (int L = 0; L < chain.levels_count(); ++L) {
            const int w = s.level_size[std::size_t(L)][0], h = s.level_size[std::size_t(L)][1];
            const std::uint32_t supers_x = std::uint32_t((w + 31) / 32),
                                supers_y = std::uint32_t((h + 31) / 32);
            const std::uint32_t level_bytes = supers_x * supers_y * 4096;
            bad += s.region_base[std::size_t(L)] != expect_base;
            bad += r.region_base[std::size_t(L)] != row_base;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i) {
                    const std::uint32_t off = texel_offset(s, L, L, i, j) - expect_base;
                    bad += off % 4 != 0 || off >= level_bytes;
                    const std::uint32_t t = off / 4;
                    bad += int(t & 15) != ((j & 2) << 2 | (i & 2) << 1 | (j & 1) << 1 | (i & 1));
                    bad += int(t >> 4 & 63) != z_order((i / 4) % 8, (j / 4) % 8);
                    bad += t >> 10 != std::uint32_t(j / 32) * supers_x + std::uint32_t(i / 32);
                    bad += !all.insert(expect_base + off).second; // distinct across all levels
                    bad += texel_offset(r, L, L, i, j) != row_base + std::uint32_t(4 * (j * w + i));
                }
            expect_base += level_bytes;
            row_base += std::uint32_t(4 * w * h);
        }
        bad += s.image_bytes != expect_base;
        bad += r.image_bytes != row_base;
        INFO("size ", sz[0], "x", sz[1]);
        CHECK(bad == 0);
    }
}

TEST_CASE("mip-pair layout: fine 8×8 region and its coarse 4×4 parent share one 320-byte block") {
    for (const auto& sz :
         std::array<std::array<int, 2>, 4>{{{64, 64}, {100, 37}, {1, 64}, {17, 3}}}) {
        TextureBinding b;
        const MipChain chain = flat_chain(sz[0], sz[1]);
        const AddressSetup s = make_address_setup(chain, b, Layout::MipPair);
        long bad = 0;
        for (int L = 0; L + 1 < chain.levels_count(); ++L) {
            const int w = s.level_size[std::size_t(L)][0], h = s.level_size[std::size_t(L)][1];
            const int cw = s.level_size[std::size_t(L + 1)][0],
                      ch = s.level_size[std::size_t(L + 1)][1];
            const std::uint32_t region =
                std::uint32_t((w + 7) / 8) * std::uint32_t((h + 7) / 8) * 320;
            const std::uint32_t base = std::uint32_t(s.region_base[std::size_t(L)]);
            bad += s.region_base[std::size_t(L + 1)] != base + region;
            std::set<std::uint32_t> seen;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i) {
                    const std::uint32_t off = texel_offset(s, L, L, i, j) - base;
                    bad += off >= region || !seen.insert(off).second;
                    bad += (off / 4) % 80 >= 64; // fine part of the block
                    bad += (off / 4) % 16 !=
                           std::uint32_t((j & 2) << 2 | (i & 2) << 1 | (j & 1) << 1 | (i & 1));
                    // The coarse parent, when the coarse level has it, is in the same block.
                    if ((i >> 1) < cw && (j >> 1) < ch)
                        bad +=
                            (texel_offset(s, L + 1, L, i >> 1, j >> 1) - base) / 320 != off / 320;
                }
            for (int j = 0; j < ch; ++j)
                for (int i = 0; i < cw; ++i) {
                    const std::uint32_t off = texel_offset(s, L + 1, L, i, j) - base;
                    bad += off >= region || !seen.insert(off).second;
                    bad += (off / 4) % 80 < 64;
                }
        }
        INFO("size ", sz[0], "x", sz[1]);
        CHECK(bad == 0);
    }
}

TEST_CASE("the goldens' x·2^e is std::ldexp's value bit for bit (subnormal, huge, NaN, any e)") {
    // address_golden and perspective_golden_local scale by a power of two with a product;
    // std::ldexp is the reference.
    std::vector<double> xs{0.0,
                           -0.0,
                           1.0,
                           -1.5,
                           0x1p-1074,
                           -0x1p-1074,
                           0x1.8p-1073,
                           0x1p-1022,
                           0x1.fffffffffffffp-1023,
                           0x1.fffffffffffffp1023,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(),
                           22922.94683,
                           -0.5};
    std::mt19937_64 gen(20261218);
    for (int k = 0; k < 4000; ++k) xs.push_back(std::bit_cast<double>(gen())); // every class
    std::vector<int> es;
    for (int e = -1100; e <= 1100; e += 7) es.push_back(e);
    for (int e : {-1075, -1074, -1023, -1022, -1, 0, 1, 1023, 1024, 2000, -2000}) es.push_back(e);
    long bad = 0, n = 0;
    for (double x : xs) {
        for (int e : es) {
            bad += std::bit_cast<std::uint64_t>(detail::ldexp_by_multiply(x, e)) !=
                   std::bit_cast<std::uint64_t>(std::ldexp(x, e));
            ++n;
        }
    }
    INFO(n, " pairs");
    CHECK(bad == 0);
}
