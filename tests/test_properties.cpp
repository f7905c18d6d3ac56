// Property tests on random inputs (issue 6, item 4): fixed seeds, ≥ 10^6 cases per stage where
// the stage suites had fewer, checking stage-local error within the SPEC §7 target, outputs
// within their formats' bounds, and monotonicity.
//
// Already at ≥ 10^6 elsewhere, and not repeated here:
//   trilinear: test_trilinear.cpp "10^6 random trilinear cases: range of the texels used and
//     error against the golden" and "monotonic in each weight with the others fixed";
//   contour: test_contour.cpp "contour: exhaustive stage-local sweep at the default knobs"
//     (all 17.8 M (t, λ) pairs: error, range, monotonicity in t);
//   perspective error on random planes: test_perspective.cpp "stage-local: ≤ 1 LSB on 10^6
//     random pixel/plane cases"; LOD error: test_lod.cpp "stage-local: ≤ 1 LSB on 10^6 random
//     inputs, both distance modes and all filters".
// Added here: the perspective divider on 10^6 raw numerators with monotonicity in N_u and in
// W; the LOD stage's monotonicity in W and its output bounds on 10^6 inputs; the address unit
// on 10^6 random coordinates against an independent integer derivation (it had ~10^5).
#include <doctest/doctest.h>

#include "test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "texsim/address.hpp"
#include "texsim/lod.hpp"
#include "texsim/perspective.hpp"
#include "texsim/texture.hpp"

using namespace texsim;

namespace {

constexpr double kLsb = 1.0 / 256; // of s16.8 and of s5.8

using texsim::testing::expect_wrap;
using texsim::testing::floor_div;

} // namespace

// The divider on raw numerators over the whole range of W (1 … 2^46) and of N_u, N_v
// (±2^46), with random row exponents: u, v within 1 LSB of the exact quotient unless
// saturated, saturated only when the exact quotient is beyond s16.8 (and then clamped with
// its sign); W normalised to [0.5, 1) with W = w_mant·2^w_exp exact to the truncation, and
// recip·w_mant within 2^-30 of 1. Monotonic: u never decreases as N_u grows at fixed W
// (one product by the same reciprocal, one monotonic rounding); as W grows at fixed N_u ≥ 0,
// u never increases by more than 2 LSB (each side is within 1 LSB of a quotient that
// decreases).
TEST_CASE("properties: perspective divider, 10^6 raw numerators: error, bounds, monotonicity") {
    const HardwareConfig cfg;
    const PerspectiveUnit unit(cfg);
    std::mt19937_64 rng(0x6a09e667f3bcc908ULL);
    long checked = 0, sat = 0, bad_err = 0, bad_sat = 0, bad_w = 0, bad_mono_n = 0, bad_mono_w = 0,
         w_steps_up = 0;
    double max_err = 0, max_w_rise = 0;
    for (int i = 0; i < 1000000; ++i) {
        PerspectiveSetup s;
        s.exp = {int(rng() % 40), int(rng() % 40), 16 + int(rng() % 24)};
        PerspectiveNumerators n;
        n.n[2] = std::int64_t(rng() >> (18 + rng() % 46)) | 1; // 1 … 2^46
        for (int r = 0; r < 2; ++r)
            n.n[std::size_t(r)] = std::int64_t(rng() >> (18 + rng() % 46)) * ((rng() & 1) ? 1 : -1);
        const PerspectiveOut o = unit.divide(s, n);
        const PerspectiveGolden g = perspective_golden_local(s, n);
        ++checked;
        const TexCoord* c[2] = {&o.u, &o.v};
        const double gv[2] = {g.u, g.v};
        const std::uint8_t flag[2] = {kSaturatedU, kSaturatedV};
        for (int k = 0; k < 2; ++k) {
            if (o.flags & flag[k]) {
                ++sat;
                bad_sat += std::fabs(gv[k]) <= 32767.99 ||
                           *c[k] != (gv[k] > 0 ? TexCoord::highest() : TexCoord::lowest());
            } else {
                const double e = std::fabs(c[k]->to_double() - gv[k]) / kLsb;
                max_err = std::max(max_err, e);
                bad_err += e > 1.0;
                bad_sat += std::fabs(gv[k]) > 32768.0;
            }
        }
        const double wm = o.w_mant.to_double();
        bad_w += !o.valid() || wm < 0.5 || wm >= 1 ||
                 std::fabs(std::ldexp(wm, o.w_exp) / g.w - 1) > 1e-9 ||
                 std::fabs(o.recip.to_double() * wm - 1) > std::ldexp(1.0, -30);
        // Monotonic in N_u at fixed W.
        PerspectiveNumerators m = n;
        m.n[0] += std::int64_t(rng() >> (20 + rng() % 44));
        bad_mono_n += unit.divide(s, m).u < o.u;
        // Nearly monotonic in W at fixed N_u ≥ 0.
        if (n.n[0] >= 0 && !(o.flags & kSaturatedU)) {
            m = n;
            m.n[2] += std::int64_t(1 + (rng() >> (24 + rng() % 40)));
            const PerspectiveOut o2 = unit.divide(s, m);
            const double rise = (o2.u.to_double() - o.u.to_double()) / kLsb;
            w_steps_up += rise > 0;
            max_w_rise = std::max(max_w_rise, rise);
            bad_mono_w += rise > 2.0;
        }
    }
    MESSAGE(checked << " divisions, " << sat << " saturated coordinates, max " << max_err
                    << " LSB; W steps raising u: " << w_steps_up << " (max " << max_w_rise
                    << " LSB)");
    CHECK(bad_err == 0);
    CHECK(bad_sat == 0);
    CHECK(bad_w == 0);
    CHECK(bad_mono_n == 0);
    CHECK(bad_mono_w == 0);
    CHECK(sat > 1000); // the saturated range is exercised
}

// λ = K − 2·log2 W on 10^6 random inputs, every filter: λ never increases as W grows (the log2
// of W by leading-zero count, table and interpolation is non-decreasing: each interpolated
// segment rises from one rounded table entry to the next, and the entries rise), λ stays
// inside [min_lod, max_lod] with kClampedLow / kClampedHigh exactly when it sits on a clamp
// it was pushed past, the levels inside the chain, coarse = fine + 1 or fine, and for
// trilinear γ is exactly λ's fraction bits whenever two levels are used and λ ≥ 0 (else 0).
TEST_CASE("properties: LOD, 10^6 inputs: monotonic in W, bounds, flags, gamma = frac(lambda)") {
    std::mt19937_64 rng(0xbb67ae8584caa73bULL);
    long bad_mono = 0, bad_bounds = 0, bad_levels = 0, bad_gamma = 0, bad_flags = 0, n = 0;
    for (int distance : {0, 1}) {
        HardwareConfig cfg;
        cfg.lod_distance = distance;
        cfg.lod_log2_table_bits = 1 + int(rng() % 10);
        const LodUnit unit(cfg);
        for (int i = 0; i < 500000; ++i, ++n) {
            LodSetup s;
            s.k_plane = Log2Value::from_raw(std::int64_t(rng() % (1 << 22)) - (1 << 21))
                            .keep_frac(int(cfg.lod_log2_frac_bits));
            s.bias = Lambda::from_raw(std::int64_t(rng() % 2048) - 1024);
            s.min_lod = Lambda::from_raw(-4096 + std::int64_t(rng() % 3000));
            s.max_lod = Lambda::from_raw(std::int64_t(rng() % 4096));
            s.levels = 1 + int(rng() % 15);
            s.filter = Filter(rng() % 3);
            s.width = 1 + int(rng() % 4096);
            s.height = 1 + int(rng() % 4096);
            s.inv_focal2 = InvFocal2::from_raw(1 + std::int64_t(rng() >> 30));
            s.inv_focal2_x = s.inv_focal2; // square pixels
            LodIn in;
            const std::uint64_t m = (std::uint64_t(1) << 39) | (rng() >> 25);
            in.w_mant = WMantissa::from_raw(m);
            in.w_exp = int(rng() % 61) - 30;
            in.x = int(rng() % unsigned(s.width));
            in.y = int(rng() % unsigned(s.height));
            const LodOut o = unit.compute(s, in);
            // A larger W: mantissa + δ, renormalised (the truncating shift keeps W' ≥ W).
            LodIn in2 = in;
            std::uint64_t m2 = m + 1 + (rng() >> (26 + rng() % 38));
            if (m2 >> 40) m2 >>= 1, ++in2.w_exp;
            if (rng() % 4 == 0) in2.w_exp += 1 + int(rng() % 3);
            in2.w_mant = WMantissa::from_raw(m2);
            bad_mono += unit.compute(s, in2).lambda > o.lambda;

            bad_bounds += o.lambda < s.min_lod || o.lambda > s.max_lod;
            bad_flags += bool(o.flags & kMagnified) != (o.lambda.raw() < 0);
            bad_flags += (o.flags & kClampedLow) && o.lambda != s.min_lod;
            bad_flags += (o.flags & kNoW) != 0;
            const std::int64_t last = s.levels - 1;
            bad_levels +=
                o.fine > last || o.coarse > last || (o.coarse != o.fine && o.coarse != o.fine + 1);
            if (o.lambda.raw() < 0) bad_levels += o.fine != 0;
            if (s.filter == Filter::Trilinear && o.coarse != o.fine && o.lambda.raw() >= 0)
                bad_gamma += o.gamma.raw() != (o.lambda.raw() & 255);
            else
                bad_gamma += o.gamma.raw() != 0;
        }
    }
    CHECK(n == 1000000);
    CHECK(bad_mono == 0);
    CHECK(bad_bounds == 0);
    CHECK(bad_flags == 0);
    CHECK(bad_levels == 0);
    CHECK(bad_gamma == 0);
}

// The log2 of the mantissa itself, over every table size, with and without interpolation:
// non-decreasing in m (the property behind the LOD's monotonicity), and within [−1, 0].
TEST_CASE("properties: log2 of the mantissa is non-decreasing, every table size") {
    std::mt19937_64 rng(0x3c6ef372fe94f82bULL);
    long bad = 0;
    for (int bits = 1; bits <= 10; ++bits)
        for (int interp : {0, 1}) {
            HardwareConfig cfg;
            cfg.lod_log2_table_bits = bits;
            cfg.lod_log2_interpolate = interp;
            const LodUnit unit(cfg);
            for (int i = 0; i < 50000; ++i) {
                const std::uint64_t a = (std::uint64_t(1) << 39) | (rng() >> 25);
                const std::uint64_t b = std::min<std::uint64_t>((std::uint64_t(1) << 40) - 1,
                                                                a + (rng() >> (24 + rng() % 40)));
                const Log2Value la = unit.log2_mantissa(WMantissa::from_raw(a));
                const Log2Value lb = unit.log2_mantissa(WMantissa::from_raw(b));
                bad += lb < la || la.to_double() < -1 || la.to_double() > 0;
            }
        }
    CHECK(bad == 0);
}

// The address unit on 10^6 random coordinates (all of s16.8), random levels, every wrap mode
// and filter, power-of-two, non-power-of-two and 1-wide textures, subtexel_bits 8 and 4:
// indices equal ⌊(u·2^−L − ½)⌋ (nearest: ⌊u·2^−L⌋) by integer floor division through the
// mode's modular formula, α the top subtexel_bits of the fraction, the four numbers consistent
// (block·8 + local = i0 at the fine level, ·4 at the coarse), the border mask and the texel
// addresses inside the tiled layout. Monotonic: with clamp_to_edge, i0 never decreases as u
// grows.
TEST_CASE("properties: address unit, 10^6 random coordinates against integer derivations") {
    const std::array<std::array<int, 2>, 7> sizes{
        {{1, 1}, {1, 256}, {256, 1}, {64, 64}, {100, 37}, {3, 5}, {1024, 2}}};
    constexpr Wrap kWraps[] = {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge,
                               Wrap::ClampToBorder};
    std::vector<AddressSetup> setups;
    for (const auto& sz : sizes) {
        MipLevel l0;
        l0.width = sz[0];
        l0.height = sz[1];
        l0.texels.assign(std::size_t(sz[0]) * std::size_t(sz[1]), Rgba8{});
        const MipChain chain = build_mip_chain("t", l0);
        for (Wrap ws : kWraps)
            for (Filter f : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear}) {
                TextureBinding b;
                b.wrap_s = ws;
                b.wrap_t = kWraps[(int(ws) + 3) % 4];
                b.filter = f;
                setups.push_back(make_address_setup(chain, b, Layout(setups.size() % 3)));
            }
    }
    std::mt19937_64 rng(0xa54ff53a5f1d36f1ULL);
    long bad_index = 0, bad_weight = 0, bad_split = 0, bad_addr = 0, bad_mono = 0, n = 0;
    for (int sb : {8, 4}) {
        HardwareConfig cfg;
        cfg.address_subtexel_bits = sb;
        const AddressUnit unit(cfg);
        for (int i = 0; i < 500000; ++i, ++n) {
            const AddressSetup& s = setups[rng() % setups.size()];
            const int level = int(rng() % s.level_size.size());
            // A fine level, or (level ≥ 1) a coarse parent in the region of the level above.
            const bool fine = level == 0 || (rng() & 1);
            const bool nearest = s.filter == Filter::Nearest;
            // Half over all of s16.8, half within a few texels of the level.
            const std::int64_t span =
                (rng() & 1) ? (std::int64_t(1) << 24) : std::int64_t(s.level_size[0][0] + 8) << 10;
            std::int64_t raw[2];
            for (auto& r : raw)
                r = std::clamp<std::int64_t>(std::int64_t(rng() % std::uint64_t(span)) - span / 2,
                                             TexCoord::raw_min, TexCoord::raw_max);
            const LevelAddress a =
                unit.level(s, TexCoord::from_raw(raw[0]), TexCoord::from_raw(raw[1]), level,
                           fine ? level : level - 1);
            const int size[2] = {s.level_size[std::size_t(level)][0],
                                 s.level_size[std::size_t(level)][1]};
            const Wrap wrap[2] = {s.wrap_s, s.wrap_t};
            const std::int64_t one = std::int64_t(1) << (8 + level);
            const std::int64_t half = nearest ? 0 : one / 2;
            const std::array<std::int32_t, 2>* idx[2] = {&a.i, &a.j};
            const TexelWeight w[2] = {a.alpha, a.beta};
            const CoordSplit* split[2] = {&a.su, &a.sv};
            for (int c = 0; c < 2; ++c) {
                const std::int64_t i0 = floor_div(raw[c] - half, one);
                const std::int64_t frac = raw[c] - half - i0 * one; // 0 … one − 1
                bad_index += (*idx[c])[0] != expect_wrap(wrap[c], i0, size[c]);
                bad_index += (*idx[c])[1] != expect_wrap(wrap[c], i0 + (nearest ? 0 : 1), size[c]);
                const std::int64_t alpha = nearest ? 0 : (frac >> (8 + level - sb)) << (8 - sb);
                bad_weight += w[c].raw() != alpha;
                const int i = (*idx[c])[0];
                bad_split += split[c]->block * (fine ? 8 : 4) + split[c]->local != i;
                bad_split += split[c]->local >= (fine ? 8 : 4);
            }
            for (int k = 0; k < 4; ++k) {
                const bool border = a.i[std::size_t(k & 1)] < 0 || a.j[std::size_t(k >> 1)] < 0;
                bad_addr += bool(a.border_mask >> k & 1) != border;
                bad_addr += !border && a.addr[std::size_t(k)] >= s.image_bytes;
            }
            if (s.wrap_s == Wrap::ClampToEdge) {
                const std::int64_t up = std::min<std::int64_t>(
                    TexCoord::raw_max, raw[0] + std::int64_t(rng() % (one * 4)));
                bad_mono += unit.level(s, TexCoord::from_raw(up), TexCoord::from_raw(raw[1]), level,
                                       fine ? level : level - 1)
                                .i[0] < a.i[0];
            }
        }
    }
    CHECK(n == 1000000);
    CHECK(bad_index == 0);
    CHECK(bad_weight == 0);
    CHECK(bad_split == 0);
    CHECK(bad_addr == 0);
    CHECK(bad_mono == 0);
}
