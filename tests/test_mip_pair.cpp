// The Fig. 3 address (address.layout = mip_pair, the default): a fine lookup's texels and
// their coarse parents addressed from fu, fv, cu, cv in one pair region, every position of a
// block at every level pair, against the derivation in docs/stage_address.md.
#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "texsim/address.hpp"
#include "texsim/config.hpp"
#include "texsim/fetch.hpp"
#include "texsim/texture.hpp"

using namespace texsim;

namespace {

// A chain of mip_sizes levels whose every texel is distinct: (i, j, level) in its channels.
MipChain numbered_chain(int w, int h) {
    MipChain c;
    c.name = "numbered";
    for (const auto& sz : mip_sizes(w, h)) {
        MipLevel l;
        l.width = sz[0];
        l.height = sz[1];
        for (int j = 0; j < l.height; ++j)
            for (int i = 0; i < l.width; ++i)
                l.texels.push_back(Rgba8{std::uint8_t(i & 255), std::uint8_t(j & 255),
                                         std::uint8_t((i >> 8) | (j >> 8) << 4),
                                         std::uint8_t(c.levels.size())});
        c.levels.push_back(std::move(l));
    }
    return c;
}

std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}

// Bits 0 … n−1 of i at 2k + 2 and of j at 2k + 3: a texel's byte offset inside its block.
std::uint32_t in_block(int i, int j, int bits) {
    std::uint32_t r = 0;
    for (int k = 0; k < bits; ++k) r |= std::uint32_t(i >> k & 1) << (2 * k + 2);
    for (int k = 0; k < bits; ++k) r |= std::uint32_t(j >> k & 1) << (2 * k + 3);
    return r;
}

// The address of texel k of `a` formed from the trace's four numbers (block, local) of its
// i0, j0 and the pair region's geometry, as Fig. 3 forms it (docs/stage_address.md): the
// address the fetch must have used. Texels 1 … 3 add one to a local, carrying into the block.
std::uint32_t address_from_split(const AddressSetup& s, const LevelAddress& a, int region, int k) {
    const bool fine = a.level == region;
    const int side = fine ? kPairFineTexels : kPairCoarseTexels, bits = fine ? 3 : 2;
    const int w = s.level_size[std::size_t(region)][0];
    const int bpr = (w + kPairFineTexels - 1) / kPairFineTexels;
    // Texel index → (block, local) again for i1 = i0 + 1, j1 (the wrapped index itself).
    const int ti = a.i[std::size_t(k & 1)], tj = a.j[std::size_t(k >> 1)];
    int bu = a.su.block, lu = a.su.local, bv = a.sv.block, lv = a.sv.local;
    if (k & 1) bu = ti / side, lu = ti % side;
    if (k >> 1) bv = tj / side, lv = tj % side;
    return std::uint32_t(s.region_base[std::size_t(region)]) +
           std::uint32_t(bv * bpr + bu) * std::uint32_t(kPairBlockBytes) +
           (fine ? 0u : std::uint32_t(kPairCoarseByte)) + in_block(lu, lv, bits);
}

struct Counts {
    long samples = 0, checks_failed = 0; // samples: those counted below
    long coarse_shifted = 0;             // ci0 = (fi0 >> 1) − 1 (the −0.5 centre)
    long coarse_before = 0;              // ci0's block is the fine block − 1
    long coarse_after = 0;               // ci1's block is the fine block + 1
    long fine_after = 0;                 // fi1's block is the fine block + 1
};

// One trilinear pair (L, L + 1) at (u, v): the unit's fine and coarse addresses, their texels
// through the fetch, and the derivation along u.
void check_pair(const AddressUnit& unit, const AddressSetup& s, const TextureImage& image,
                const MipChain& chain, std::int64_t ur, std::int64_t vr, int L, Counts& n) {
    const TexCoord u = TexCoord::from_raw(ur), v = TexCoord::from_raw(vr);
    const LevelAddress f = unit.level(s, u, v, L, L);
    const LevelAddress c = unit.level(s, u, v, L + 1, L);
    long bad = 0;
    for (const LevelAddress* a : {&f, &c}) {
        // Every texel the addresses name is the one the indices name.
        const Quad fetched = fetch_quad(image, *a, Rgba8{});
        const Quad indexed = indexed_quad(chain, *a, Rgba8{});
        bad += fetched != indexed;
        for (int k = 0; k < 4; ++k)
            bad += a->addr[std::size_t(k)] != address_from_split(s, *a, L, k);
    }
    // The derivation along u (docs/stage_address.md): s_f = u·2^−L − 0.5, fi0 = ⌊s_f⌋,
    // α = frac(s_f); ci0 = (fi0 >> 1) − [fi0 even and α < ½], where no wrap intervenes.
    const std::int64_t one = std::int64_t(1) << (TexCoord::frac_bits + L);
    const std::int64_t sf = ur - one / 2;
    const std::int64_t fi0 = floor_div(sf, one);
    const bool low_half = sf - fi0 * one < one / 2;
    const std::int64_t ci0 = (fi0 >> 1) - ((fi0 % 2 == 0 && low_half) ? 1 : 0);
    const int fw = s.level_size[std::size_t(L)][0], cw = s.level_size[std::size_t(L + 1)][0];
    if (fi0 >= 0 && fi0 + 1 < fw && ci0 >= 0 && ci0 + 1 < cw) {
        bad += f.i[0] != fi0 || c.i[0] != ci0;
        bad += f.su.local != (fi0 & 7) || c.su.local != (ci0 & 3);
        const int fu = int(fi0 & 7);
        const int before = c.su.block - f.su.block;         // ci0's block against the fine one
        const int after = int((ci0 + 1) >> 2) - f.su.block; // ci1's
        bad += before != ((fu == 0 && low_half) ? -1 : 0);
        bad += after != ((fu == 7 || (fu == 6 && !low_half)) ? 1 : 0);
        // The counts over whole blocks away from the edges (each position equally often).
        if (fi0 >= kPairFineTexels && fi0 < (fw / kPairFineTexels - 1) * kPairFineTexels) {
            n.coarse_shifted += ci0 != (fi0 >> 1);
            n.coarse_before += before != 0;
            n.coarse_after += after != 0;
            n.fine_after += fu == 7;
            ++n.samples;
        }
    }
    n.checks_failed += bad;
}

} // namespace

TEST_CASE("mip_pair: every position in a block at every level pair, both axes") {
    const AddressUnit unit{HardwareConfig{}};
    for (const auto& sz : std::vector<std::array<int, 2>>{{64, 64}, {100, 37}}) {
        const MipChain chain = numbered_chain(sz[0], sz[1]);
        const TextureImage image = make_texture_image(chain, Layout::MipPair);
        const AddressSetup s = make_address_setup(chain, TextureBinding{}, Layout::MipPair);
        for (int L = 0; L + 1 < chain.levels_count(); ++L) {
            // Every u of the texture at s16.8 (every sub-texel position of every texel of
            // level L), at v on four rows; then every v at four columns.
            Counts n;
            const std::int64_t wr = std::int64_t(sz[0]) << TexCoord::frac_bits;
            const std::int64_t hr = std::int64_t(sz[1]) << TexCoord::frac_bits;
            for (std::int64_t vr : {hr / 7, hr / 3, hr / 2 + 37, hr - 1})
                for (std::int64_t ur = 0; ur < wr; ++ur)
                    check_pair(unit, s, image, chain, ur, vr, L, n);
            Counts m; // along v: u and v swapped in the checks' derivation by transposing
            for (std::int64_t ur : {wr / 5, wr / 2 + 11})
                for (std::int64_t vr = 0; vr < hr; ++vr) {
                    const LevelAddress f =
                        unit.level(s, TexCoord::from_raw(ur), TexCoord::from_raw(vr), L, L);
                    const LevelAddress c =
                        unit.level(s, TexCoord::from_raw(ur), TexCoord::from_raw(vr), L + 1, L);
                    for (const LevelAddress* a : {&f, &c}) {
                        m.checks_failed +=
                            fetch_quad(image, *a, Rgba8{}) != indexed_quad(chain, *a, Rgba8{});
                        for (int k = 0; k < 4; ++k)
                            m.checks_failed +=
                                a->addr[std::size_t(k)] != address_from_split(s, *a, L, k);
                    }
                    ++m.samples;
                }
            CAPTURE(sz[0]);
            CAPTURE(L);
            CHECK(n.checks_failed == 0);
            CHECK(m.checks_failed == 0);
            // Levels of three blocks and more have whole interior blocks to count.
            if (s.level_size[std::size_t(L)][0] >= 3 * kPairFineTexels) REQUIRE(n.samples > 0);
            // Over whole texels the −0.5 centre moves the coarse texel off fi0 >> 1 in a
            // quarter of the positions (even fi0, low half); ci0 leaves the fine block in 1/16
            // (fu = 0, low half), ci1 in 3/16 (fu = 7, or 6 high half), fi1 in 1/8 (fu = 7).
            if (n.samples > 0) {
                CHECK(4 * n.coarse_shifted == n.samples);
                CHECK(16 * n.coarse_before == n.samples);
                CHECK(16 * n.coarse_after == 3 * n.samples);
                CHECK(8 * n.fine_after == n.samples);
            }
        }
    }
}

TEST_CASE("mip_pair: every texel of every level pair through the fetch, quarter-texel grid") {
    const AddressUnit unit{HardwareConfig{}};
    for (const auto& sz : std::vector<std::array<int, 2>>{{64, 64}, {100, 37}, {1, 16}}) {
        const MipChain chain = numbered_chain(sz[0], sz[1]);
        const TextureImage image = make_texture_image(chain, Layout::MipPair);
        const AddressSetup s = make_address_setup(chain, TextureBinding{}, Layout::MipPair);
        long bad = 0, n = 0;
        for (int L = 0; L + 1 < chain.levels_count(); ++L) {
            const int w = s.level_size[std::size_t(L)][0], h = s.level_size[std::size_t(L)][1];
            // s_f = i + ¼ and i + ¾ on each axis: every fine position, both halves of α, β.
            const int q = TexCoord::frac_bits + L - 2; // a quarter texel of level L, in raws
            for (int j = 0; j < 4 * h; j += 2)
                for (int i = 0; i < 4 * w; i += 2) {
                    const std::int64_t ur = (std::int64_t(i + 1) + 2) << q;
                    const std::int64_t vr = (std::int64_t(j + 1) + 2) << q;
                    for (int level : {L, L + 1}) {
                        const LevelAddress a =
                            unit.level(s, TexCoord::from_raw(ur), TexCoord::from_raw(vr), level, L);
                        bad += fetch_quad(image, a, Rgba8{}) != indexed_quad(chain, a, Rgba8{});
                        for (int k = 0; k < 4; ++k)
                            bad += a.addr[std::size_t(k)] != address_from_split(s, a, L, k);
                        ++n;
                    }
                }
        }
        CAPTURE(sz[0]);
        CHECK(n > 0);
        CHECK(bad == 0);
    }
}
