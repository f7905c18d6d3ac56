// Trilinear unit (include/texsim/trilinear.hpp, SPEC §4.4, §7): the lerp exhaustively against an
// exact double formulation, and the blend on 10^6 random cases (fixed seed) against the double
// golden, with the required properties: range, monotonicity, constants, weight 0.
//
// Expectations come from exact double arithmetic here (texels and 8-bit weights make every
// intermediate exactly representable), not from the unit's integer code.

#include <texsim/trilinear.hpp>

#include <doctest/doctest.h>

#include "test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

using namespace texsim;

TrilinearUnit unit_with(int guard_bits) {
    HardwareConfig cfg;
    cfg.trilinear_guard_bits = guard_bits;
    return TrilinearUnit(cfg);
}

BlendWeight wt(int raw) {
    return BlendWeight::from_raw(raw);
}
Blend texel(int t) {
    return Blend::from_raw(std::int64_t(t) << 8);
}

// floor(x · 2^G) as the raw of a u8.8 container.
std::int64_t floor_to_guard_raw(double x, int g) {
    return std::int64_t(std::floor(std::ldexp(x, g))) << (8 - g);
}

using Rng = texsim::testing::TestRng;

// How far a sequence is from monotonic (0 = monotonic in one direction): the smaller of its
// largest drop below a running maximum and its largest rise above a running minimum.
std::int64_t monotonic_violation(const std::vector<std::int64_t>& x) {
    std::int64_t hi = x[0], lo = x[0], drop = 0, rise = 0;
    for (std::int64_t v : x) {
        hi = std::max(hi, v);
        lo = std::min(lo, v);
        drop = std::max(drop, hi - v);
        rise = std::max(rise, v - lo);
    }
    return std::min(drop, rise);
}

} // namespace

TEST_CASE("lerp: exhaustive over texel pairs and weights, every guard-bit setting") {
    for (int g = 0; g <= 8; ++g) {
        const TrilinearUnit u = unit_with(g);
        long mismatches = 0, bad_props = 0;
        for (int a = 0; a < 256; ++a)
            for (int b = 0; b < 256; ++b) {
                std::int64_t prev = -1;
                for (int w = 0; w < 256; ++w) {
                    const std::int64_t r = u.lerp(texel(a), texel(b), wt(w)).raw();
                    const double exact = a + (w / 256.0) * (b - a); // exact in double
                    mismatches += r != floor_to_guard_raw(exact, g);
                    bad_props += r < std::min(a, b) * 256 || r > std::max(a, b) * 256;
                    bad_props += w == 0 && r != a * 256;
                    bad_props += a == b && r != a * 256;
                    // Monotonic in w, in the direction of b − a.
                    if (prev >= 0) bad_props += b >= a ? r < prev : r > prev;
                    prev = r;
                }
            }
        INFO("guard bits ", g);
        CHECK(mismatches == 0);
        CHECK(bad_props == 0);
    }
}

TEST_CASE("lerp: operands on the guard grid agree with the fixed-point type's own arithmetic") {
    Rng rng;
    for (int g = 0; g <= 8; ++g) {
        const TrilinearUnit u = unit_with(g);
        long mismatches = 0;
        for (int n = 0; n < 100000; ++n) {
            // Random u8.G values in the u8.8 container.
            const Blend a = Blend::from_raw(std::int64_t(rng.gen() & 0xffff) >> (8 - g) << (8 - g));
            const Blend b = Blend::from_raw(std::int64_t(rng.gen() & 0xffff) >> (8 - g) << (8 - g));
            const BlendWeight w = wt(rng.byte());
            // Full-precision Fixed expression, then Blend's truncation, then keep G bits.
            const auto exact = a + w * (b - a);
            const Blend expect = Blend(exact).keep_frac(g);
            mismatches += u.lerp(a, b, w).raw() != expect.raw();
        }
        INFO("guard bits ", g);
        CHECK(mismatches == 0);
    }
}

TEST_CASE("nearest gives texel (i0, j0) unchanged") {
    const TrilinearUnit u = unit_with(4);
    const Quad q{Rgba8{1, 2, 3, 4}, Rgba8{9, 9, 9, 9}, Rgba8{8, 8, 8, 8}, Rgba8{7, 7, 7, 7}};
    const TrilinearOut r = u.nearest(q);
    CHECK(r.color == q[0]);
    for (std::size_t c = 0; c < 4; ++c) CHECK(r.unrounded[c].raw() == q[0][c] * 256);
}

TEST_CASE("a constant texture gives exactly that constant, every weight and guard-bit setting") {
    for (int g = 0; g <= 8; ++g) {
        const TrilinearUnit u = unit_with(g);
        long bad = 0;
        // Bilinear: every (α, β), every constant (four constants per call, one per channel).
        for (int c0 = 0; c0 < 64; ++c0) {
            const Rgba8 c{std::uint8_t(c0), std::uint8_t(c0 + 64), std::uint8_t(c0 + 128),
                          std::uint8_t(c0 + 192)};
            const Quad q{c, c, c, c};
            for (int a = 0; a < 256; ++a)
                for (int b = 0; b < 256; ++b) bad += u.bilinear(q, wt(a), wt(b)).color != c;
        }
        // Trilinear: 10^5 random weight combinations and constants.
        Rng rng;
        for (int n = 0; n < 100000; ++n) {
            Rgba8 c{};
            for (auto& ch : c) ch = std::uint8_t(rng.byte());
            const TrilinearIn in{{c, c, c, c},     {c, c, c, c},     wt(rng.weight()),
                                 wt(rng.weight()), wt(rng.weight()), wt(rng.weight()),
                                 wt(rng.weight())};
            const TrilinearOut r = u.trilinear(in);
            bad += r.color != c;
            for (std::size_t k = 0; k < 4; ++k) bad += r.unrounded[k].raw() != c[k] * 256;
        }
        INFO("guard bits ", g);
        CHECK(bad == 0);
    }
}

TEST_CASE("weight 0 gives exactly the first operand") {
    Rng rng;
    for (int g = 0; g <= 8; ++g) {
        const TrilinearUnit u = unit_with(g);
        long bad = 0;
        for (int n = 0; n < 20000; ++n) {
            const Quad f = rng.texels<4>(), c = rng.texels<4>();
            const int fa = rng.weight(), fb = rng.weight();
            // γ = 0: the fine level's bilinear result, bit for bit (guard bits included).
            const TrilinearOut fine = u.bilinear(f, wt(fa), wt(fb));
            const TrilinearOut tri =
                u.trilinear({f, c, wt(fa), wt(fb), wt(rng.weight()), wt(rng.weight()), wt(0)});
            bad += tri.color != fine.color;
            for (std::size_t k = 0; k < 4; ++k) bad += tri.unrounded[k] != fine.unrounded[k];
            // α = β = 0: texel (i0, j0) exactly.
            bad += u.bilinear(f, wt(0), wt(0)).color != f[0];
            // β = 0: the bottom row only; α = 0: the left column only.
            const TrilinearOut bottom = u.bilinear({f[0], f[1], f[0], f[1]}, wt(fa), wt(fb));
            bad += u.bilinear(f, wt(fa), wt(0)).color != bottom.color;
            const TrilinearOut left = u.bilinear({f[0], f[0], f[2], f[2]}, wt(fa), wt(fb));
            bad += u.bilinear(f, wt(0), wt(fb)).color != left.color;
        }
        INFO("guard bits ", g);
        CHECK(bad == 0);
    }
}

TEST_CASE("10^6 random trilinear cases: range of the texels used and error against the golden") {
    // The α lerps are exact; the β and γ lerps each floor, losing < 2^−G, so the unrounded
    // result lies in (golden − 2·2^−G, golden] (each weighted ≤ 1); the final rounding adds
    // ±1/2. ≤ 1 LSB thus holds from G = 2 on.
    for (int g = 0; g <= 8; ++g) {
        const TrilinearUnit u = unit_with(g);
        const int cases = (g == 4 || g == 8) ? 1000000 : 200000;
        Rng rng;
        long out_of_range = 0, out_of_bound = 0, grid = 0;
        double max_err = 0, sum_err = 0, max_unrounded = 0;
        for (int n = 0; n < cases; ++n) {
            const TrilinearIn in{rng.texels<4>(),  rng.texels<4>(),  wt(rng.weight()),
                                 wt(rng.weight()), wt(rng.weight()), wt(rng.weight()),
                                 wt(rng.weight())};
            const TrilinearOut r = u.trilinear(in);
            const auto gold = trilinear_golden(in.fine, in.coarse, in.f_alpha.to_double(),
                                               in.f_beta.to_double(), in.c_alpha.to_double(),
                                               in.c_beta.to_double(), in.gamma.to_double());
            for (std::size_t c = 0; c < 4; ++c) {
                int lo = 255, hi = 0;
                for (const Quad* q : {&in.fine, &in.coarse})
                    for (const Rgba8& t : *q)
                        lo = std::min<int>(lo, t[c]), hi = std::max<int>(hi, t[c]);
                out_of_range += r.color[c] < lo || r.color[c] > hi;
                const double unrounded = r.unrounded[c].to_double();
                out_of_range += unrounded < lo || unrounded > hi;
                grid += (r.unrounded[c].raw() & ((1 << (8 - g)) - 1)) != 0;
                const double eu = unrounded - gold[c];
                out_of_bound += eu > 0 || eu <= -2 * std::ldexp(1.0, -g);
                max_unrounded = std::max(max_unrounded, -eu);
                const double e = std::fabs(r.color[c] - gold[c]);
                max_err = std::max(max_err, e);
                sum_err += e;
            }
        }
        const double mean = sum_err / (4.0 * cases);
        MESSAGE("guard bits ", g, ": ", cases, " cases, |result - golden| max ", max_err, " mean ",
                mean, " LSB; unrounded below golden by up to ", max_unrounded);
        INFO("guard bits ", g);
        CHECK(out_of_range == 0);
        CHECK(out_of_bound == 0);
        CHECK(grid == 0);
        if (g >= 2) CHECK(max_err <= 1.0);
    }
}

TEST_CASE("bilinear golden agrees with the unit at 8 guard bits up to the last lerp's floor") {
    // At G = 8 the row lerps of integer texels with 8-bit weights are exact; only the column
    // lerp truncates, so the unrounded result is golden floored to 1/256.
    const TrilinearUnit u = unit_with(8);
    Rng rng;
    long bad = 0;
    for (int n = 0; n < 200000; ++n) {
        const Quad q = rng.texels<4>();
        const int a = rng.weight(), b = rng.weight();
        const auto gold = bilinear_golden(q, a / 256.0, b / 256.0);
        const TrilinearOut r = u.bilinear(q, wt(a), wt(b));
        for (std::size_t c = 0; c < 4; ++c)
            bad += r.unrounded[c].raw() != std::int64_t(std::floor(gold[c] * 256));
    }
    CHECK(bad == 0);
}

TEST_CASE("monotonic in each weight with the others fixed") {
    // Each swept weight moves an exact linear function (the α lerps are exact, so the β lerp's
    // operand is linear in α) before one floor, and the floor of a monotonic function is
    // monotonic; the γ lerp's operands are monotonic in the fine and coarse weights alike.
    // Checked at every guard-bit setting, on the guard grid and after the final rounding.
    Rng rng;
    for (int g = 0; g <= 8; ++g) {
        const TrilinearUnit u = unit_with(g);
        long gamma_beta_bad = 0, alpha_cases = 0, alpha_viol = 0, alpha_viol8 = 0;
        std::int64_t alpha_worst = 0, alpha_worst8 = 0;
        for (int n = 0; n < 1500; ++n) {
            TrilinearIn base{rng.texels<4>(),  rng.texels<4>(),  wt(rng.weight()), wt(rng.weight()),
                             wt(rng.weight()), wt(rng.weight()), wt(rng.weight())};
            for (int which = 0; which < 5; ++which) {
                std::array<std::vector<std::int64_t>, 4> seq, seq8;
                for (int w = 0; w < 256; ++w) {
                    TrilinearIn in = base;
                    BlendWeight* ws[5] = {&in.gamma, &in.f_beta, &in.c_beta, &in.f_alpha,
                                          &in.c_alpha};
                    *ws[which] = wt(w);
                    const TrilinearOut r = u.trilinear(in);
                    for (std::size_t c = 0; c < 4; ++c) {
                        seq[c].push_back(r.unrounded[c].raw() >> (8 - g)); // guard LSBs
                        seq8[c].push_back(r.color[c]);
                    }
                }
                for (std::size_t c = 0; c < 4; ++c) {
                    const std::int64_t v = monotonic_violation(seq[c]);
                    const std::int64_t v8 = monotonic_violation(seq8[c]);
                    if (which < 3) {
                        gamma_beta_bad += v != 0 || v8 != 0;
                    } else {
                        ++alpha_cases;
                        alpha_viol += v != 0;
                        alpha_viol8 += v8 != 0;
                        alpha_worst = std::max(alpha_worst, v);
                        alpha_worst8 = std::max(alpha_worst8, v8);
                    }
                }
            }
        }
        MESSAGE("guard bits ", g, ": alpha sweeps not monotonic: ", alpha_viol, " of ", alpha_cases,
                " (worst ", alpha_worst, " guard LSB), after rounding ", alpha_viol8, " (worst ",
                alpha_worst8, " LSB)");
        INFO("guard bits ", g);
        CHECK(gamma_beta_bad == 0);
        CHECK(alpha_viol == 0);
        CHECK(alpha_viol8 == 0);
        CHECK(alpha_worst == 0);
        CHECK(alpha_worst8 == 0);
    }
}

TEST_CASE("monotonic in alpha exhaustively for bilinear rows sloping the same way") {
    // The provable case: both row lerps non-decreasing in α (or both non-increasing).
    const TrilinearUnit u = unit_with(4);
    Rng rng;
    long bad = 0;
    for (int n = 0; n < 3000; ++n) {
        Quad q = rng.texels<4>();
        for (std::size_t c = 0; c < 4; ++c) {
            if (q[1][c] < q[0][c]) std::swap(q[0][c], q[1][c]);
            if (q[3][c] < q[2][c]) std::swap(q[2][c], q[3][c]);
        }
        const int b = rng.weight();
        std::array<std::int64_t, 4> prev{-1, -1, -1, -1};
        for (int a = 0; a < 256; ++a) {
            const TrilinearOut r = u.bilinear(q, wt(a), wt(b));
            for (std::size_t c = 0; c < 4; ++c) {
                bad += r.unrounded[c].raw() < prev[c];
                prev[c] = r.unrounded[c].raw();
            }
        }
    }
    CHECK(bad == 0);
}
