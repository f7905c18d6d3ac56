// LOD stage: the log2 table, ≤ 1 LSB of s5.8 stage-local (SPEC §7) on dense grids and random
// inputs, level selection (trilinear and Vulkan's nearest level), bias and clamps, the footprint
// factor, the exact-D term, the perspective→LOD chain and the three diameters of the LOD study.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "scene_builders.hpp"
#include "texsim/lod.hpp"

using namespace texsim;
using texsim::testing::camera;
using texsim::testing::plane;

namespace {

constexpr double kLsb = 1.0 / 256; // of s5.8

struct Scene1 {
    Camera cam;
    Object plane;
    int tw, th;
};

std::vector<Scene1> scenes(int w, int h) {
    return {
        {camera({0, 1.5, 0}, {0, 1.2, 10}, 60, w, h), plane({-64, 0, 0}, {128, 0, 0}, {0, 0, 128}),
         4096, 4096},
        {camera({0, 0, 0}, {0, 0, 1}, 70, w, h),
         plane({-3, -2, 6}, {4 * std::cos(0.61), 0, 4 * std::sin(0.61)},
               {0, 4 * std::cos(0.35), 4 * std::sin(0.35)}),
         512, 1024},
        {camera({0, 0, 0}, {0, 0, 1}, 60, w, h),
         plane({0.5, -5, 0}, {0, 10, 0}, {-40 * std::sin(0.035), 0, 40 * std::cos(0.035)}), 64,
         4096},
        {camera({0, 0, 0}, {0, 0, 1}, 45, w, h), plane({-2, 2, 5}, {4, 0, 0}, {0, -4, 0}), 1024,
         1024},
    };
}

// A setup whose λ is exactly `k` for W = 1 (w_mant = 0.5, w_exp = 1): for the selection rules.
LodSetup setup_with_k(double k, int levels, Filter f) {
    LodSetup s;
    s.k_plane = Log2Value::from_double(k);
    s.k_plane_exact = k;
    s.bias = Lambda::from_double(0);
    s.min_lod = Lambda::from_double(-16);
    s.max_lod = Lambda::from_double(15.99609375);
    s.levels = levels;
    s.filter = f;
    return s;
}
LodIn w_one() {
    LodIn in;
    in.w_mant = WMantissa::from_double(0.5);
    in.w_exp = 1;
    return in;
}

bool report() {
    return std::getenv("TEXSIM_REPORT") != nullptr;
}

} // namespace

TEST_CASE("log2 table: entries rounded, interpolated log2 within its analytic bound") {
    for (int interp : {1, 0}) {
        for (int bits : {3, 6, 10}) {
            HardwareConfig cfg;
            cfg.lod_log2_table_bits = bits;
            cfg.lod_log2_interpolate = interp;
            const LodUnit unit(cfg);
            const double lsb = std::ldexp(1.0, -int(cfg.lod_log2_frac_bits));
            const double h = std::ldexp(1.0, -bits);
            // Table rounding (½ LSB), interpolation rounding (½ LSB) and the chord's error
            // h²/(8·ln 2) (|f''| ≤ 1/ln 2 on [1, 2]); without interpolation the step, slope ≤
            // 1/ln 2.
            const double bound =
                interp ? lsb + h * h / (8 * std::log(2.0)) : 0.5 * lsb + h / std::log(2.0);
            double max_err = 0;
            std::mt19937_64 rng(bits);
            for (int i = 0; i < 200000; ++i) {
                const std::uint64_t raw = (std::uint64_t(1) << 39) | (rng() >> 25);
                const WMantissa m = WMantissa::from_raw(raw);
                const double e =
                    std::fabs(unit.log2_mantissa(m).to_double() - std::log2(m.to_double()));
                max_err = std::max(max_err, e);
            }
            CHECK(max_err <= bound);
            if (interp && bits == 6) CHECK(max_err < 0.5 * kLsb); // default: well inside λ's LSB
            if (report())
                std::printf("log2 table bits %2d interp %d: max err %.3g (%.3f LSB of s5.8)\n",
                            bits, interp, max_err, max_err / kLsb);
        }
    }
    // Exact powers of two and unnormalised inputs.
    const LodUnit unit{HardwareConfig{}};
    CHECK(unit.log2_mantissa(WMantissa::from_double(0.5)).to_double() == -1.0);
    CHECK(unit.log2_mantissa(WMantissa::from_double(0.125)).to_double() == -3.0);
}

TEST_CASE("selection: trilinear levels and γ, Vulkan's nearest level, magnification") {
    const HardwareConfig cfg;
    const LodUnit unit(cfg);
    struct Want {
        double lambda;
        int fine, coarse;
        double gamma;
    };
    for (const Want& w :
         {Want{2.25, 2, 3, 0.25}, Want{0.0, 0, 1, 0.0}, Want{-1.5, 0, 1, 0.0},
          Want{3.99609375, 3, 4, 0.99609375}, Want{4.5, 4, 4, 0.0}, Want{12.0, 4, 4, 0.0}}) {
        CAPTURE(w.lambda);
        const LodSetup s = setup_with_k(w.lambda, 5, Filter::Trilinear);
        const LodOut o = unit.compute(s, w_one());
        CHECK(o.lambda.to_double() == w.lambda);
        CHECK(int(o.fine) == w.fine);
        CHECK(int(o.coarse) == w.coarse);
        CHECK(o.gamma.to_double() == w.gamma);
        CHECK(bool(o.flags & kMagnified) == (w.lambda < 0));
        CHECK(bool(o.flags & kClampedHigh) == (w.lambda > 4));
        const LodGolden g = lod_select(s, w.lambda);
        CHECK(g.fine == w.fine);
        CHECK(g.coarse == w.coarse);
        CHECK(g.gamma == w.gamma);
    }
    // Nearest level: ⌈λ + ½⌉ − 1, i.e. λ ≤ ½ → 0, ½ < λ ≤ 1½ → 1, …
    for (const auto& want :
         {std::pair{0.5, 0}, {0.50390625, 1}, {1.5, 1}, {1.50390625, 2}, {-3.0, 0}, {9.0, 4}}) {
        const double lambda = want.first;
        const int level = want.second;
        CAPTURE(lambda);
        for (Filter f : {Filter::Nearest, Filter::Bilinear}) {
            const LodSetup s = setup_with_k(lambda, 5, f);
            const LodOut o = unit.compute(s, w_one());
            CHECK(int(o.fine) == level);
            CHECK(int(o.coarse) == level);
            CHECK(o.gamma.raw() == 0);
            CHECK(lod_select(s, lambda).fine == level);
        }
    }
    // One level only: never a second lookup.
    const LodOut one = unit.compute(setup_with_k(2.5, 1, Filter::Trilinear), w_one());
    CHECK(one.fine == 0);
    CHECK(one.coarse == 0);
    CHECK(one.gamma.raw() == 0);
}

TEST_CASE("bias and clamps, behind-the-eye input") {
    const LodUnit unit{HardwareConfig{}};
    LodSetup s = setup_with_k(3.0, 10, Filter::Trilinear);
    s.bias = Lambda::from_double(1.25);
    CHECK(unit.compute(s, w_one()).lambda.to_double() == 4.25);
    s.max_lod = Lambda::from_double(3.5);
    LodOut o = unit.compute(s, w_one());
    CHECK(o.lambda.to_double() == 3.5);
    CHECK(o.flags == kClampedHigh);
    s.bias = Lambda::from_double(-5);
    s.min_lod = Lambda::from_double(-1);
    o = unit.compute(s, w_one());
    CHECK(o.lambda.to_double() == -1);
    CHECK(o.flags == (kClampedLow | kMagnified));
    CHECK(lod_select(s, 3.0).lambda == -1);
    LodIn behind; // w_mant = 0: the perspective stage's kBehindEye
    o = unit.compute(s, behind);
    CHECK(o.flags == kNoW);
    CHECK(o.lambda.raw() == 0);
}

TEST_CASE(
    "stage-local: |λ − λ_golden| ≤ 1 LSB of s5.8 on dense grids, through the perspective stage") {
    const int w = 320, h = 240;
    for (int distance : {0, 1})
        for (int footprint : {0, 1}) {
            HardwareConfig cfg;
            cfg.lod_distance = distance;
            cfg.lod_footprint = footprint;
            const PerspectiveUnit persp(cfg);
            const LodUnit unit(cfg);
            TextureBinding b;
            double max_lsb = 0, max_study = 0;
            long n = 0;
            for (const Scene1& sc : scenes(w, h)) {
                const View v = make_view(sc.cam);
                const PerspectiveSetup ps = make_perspective_setup(v, sc.plane, sc.tw, sc.th, cfg);
                const LodSetup ls = make_lod_setup(v, sc.plane, sc.tw, sc.th, 13, b, cfg);
                for (int y = 0; y < h; ++y)
                    for (int x = 0; x < w; ++x) {
                        const PerspectiveOut po =
                            persp.divide(ps, PerspectiveUnit::evaluate(ps, x, y));
                        if (!po.valid()) continue;
                        const LodIn in{po.w_mant, po.w_exp, x, y};
                        const LodOut o = unit.compute(ls, in);
                        const LodGolden g = lod_golden_local(ls, in, cfg);
                        max_lsb =
                            std::max(max_lsb, std::fabs(o.lambda.to_double() - g.lambda) / kLsb);
                        ++n;
                        // The chain agrees with the study's exact geometry (W folded correctly).
                        const LodStudy st = lod_study(v, sc.plane, sc.tw, sc.th, cfg, x, y);
                        const double want = std::clamp(distance ? st.paper_exact_d : st.paper_z,
                                                       -16.0, 15.99609375);
                        max_study =
                            std::max(max_study, std::fabs(o.lambda.to_double() - want) / kLsb);
                    }
            }
            CHECK(n > 100000);
            CHECK(max_lsb <= 1.0);
            CHECK(max_study <= 2.0); // adds W's and K_plane's quantisation
            if (report())
                std::printf("grids distance %d footprint %d: %ld px, max %.3f LSB local, %.3f LSB "
                            "vs exact geometry\n",
                            distance, footprint, n, max_lsb, max_study);
        }
}

TEST_CASE("stage-local: ≤ 1 LSB on 10^6 random inputs, both distance modes and all filters") {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> uni(0, 1);
    double max_lsb = 0;
    long mismatched_levels = 0;
    for (int distance : {0, 1}) {
        HardwareConfig cfg;
        cfg.lod_distance = distance;
        const LodUnit unit(cfg);
        for (int i = 0; i < 500000; ++i) {
            LodSetup s;
            s.k_plane =
                Log2Value::from_double(80 * uni(rng) - 40).keep_frac(int(cfg.lod_log2_frac_bits));
            s.bias = Lambda::from_double(4 * uni(rng) - 2);
            s.min_lod = Lambda::from_double(-16 + 8 * uni(rng));
            s.max_lod = Lambda::from_double(8 + 7.99 * uni(rng));
            s.levels = 1 + int(rng() % 15);
            s.filter = Filter(rng() % 3);
            s.width = 1 + int(rng() % 8192);
            s.height = 1 + int(rng() % 8192);
            s.inv_focal2 = InvFocal2::from_double(1 / std::pow(1 + 8000 * uni(rng), 2));
            // Pixel aspects 1/16 … 16: a²/f² up to the u8.40's top.
            const double aspect = std::exp2(8 * uni(rng) - 4);
            s.inv_focal2_x = InvFocal2::from_double(std::min(
                aspect * aspect * s.inv_focal2.to_double(), InvFocal2::highest().to_double()));
            LodIn in;
            in.w_mant = WMantissa::from_raw((std::uint64_t(1) << 39) | (rng() >> 25));
            in.w_exp = int(rng() % 41) - 20;
            in.x = int(rng() % unsigned(s.width));
            in.y = int(rng() % unsigned(s.height));
            const LodOut o = unit.compute(s, in);
            const LodGolden g = lod_golden_local(s, in, cfg);
            const double e = std::fabs(o.lambda.to_double() - g.lambda) / kLsb;
            max_lsb = std::max(max_lsb, e);
            // Levels agree unless λ sits within the error of a selection boundary.
            const double edge = s.filter == Filter::Trilinear ? g.lambda : g.lambda + 0.5;
            const double dist = std::fabs(edge - std::round(edge));
            if (dist > 2 * kLsb && (o.fine != g.fine || o.coarse != g.coarse)) ++mismatched_levels;
            if (o.fine == g.fine && o.coarse == g.coarse && dist > 2 * kLsb)
                CHECK(std::fabs(o.gamma.to_double() - g.gamma) <= 1.0 * kLsb + 1e-12);
        }
    }
    CHECK(max_lsb <= 1.0);
    CHECK(mismatched_levels == 0);
    if (report()) std::printf("random LOD inputs: max %.3f LSB\n", max_lsb);
}

TEST_CASE("footprint: paper (F = 2) is Vulkan's ρ_max (F = 1) plus exactly one level") {
    const View v = make_view(camera({0, 1, 0}, {0, 0, 8}, 50, 64, 48));
    const Object p = plane({-8, 0, 0}, {16, 0, 0}, {0, 0, 16});
    HardwareConfig vulkan, paper;
    vulkan.lod_footprint = 0;
    paper.lod_footprint = 1;
    const LodSetup a = make_lod_setup(v, p, 256, 256, 9, TextureBinding{}, vulkan);
    const LodSetup b = make_lod_setup(v, p, 256, 256, 9, TextureBinding{}, paper);
    CHECK(b.k_plane_exact - a.k_plane_exact == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(b.k_plane.raw() - a.k_plane.raw() == (1 << Log2Value::frac_bits));
    const LodStudy sa = lod_study(v, p, 256, 256, vulkan, 20, 40);
    const LodStudy sb = lod_study(v, p, 256, 256, paper, 20, 40);
    CHECK(sb.ellipse - sa.ellipse == doctest::Approx(1.0));
    CHECK(sb.paper_z - sa.paper_z == doctest::Approx(1.0));
}

TEST_CASE("exact distance: λ grows by log2(1 + (Xs²+Ys²)/f²), zero at the screen centre") {
    HardwareConfig z, exact;
    exact.lod_distance = 1;
    const LodUnit uz(z), ue(exact);
    LodSetup s = setup_with_k(2.0, 12, Filter::Trilinear);
    s.width = 401;
    s.height = 301;
    const double f = 250;
    s.inv_focal2 = InvFocal2::from_double(1 / (f * f));
    s.inv_focal2_x = s.inv_focal2;
    for (auto [x, y] : {std::pair{200, 150}, {0, 0}, {400, 300}, {37, 250}}) {
        LodIn in = w_one();
        in.x = x;
        in.y = y;
        const double xs = x + 0.5 - 200.5, ys = 150.5 - (y + 0.5);
        const double want = std::log2(1 + (xs * xs + ys * ys) / (f * f));
        const double got =
            ue.compute(s, in).lambda.to_double() - uz.compute(s, in).lambda.to_double();
        CHECK(std::fabs(got - want) <= 1.0 * kLsb);
        if (x == 200 && y == 150) CHECK(got == 0);
    }
}

TEST_CASE("LOD study: the three diameters and how they differ") {
    HardwareConfig cfg;
    cfg.lod_footprint = 1;
    // A wall facing the camera squarely: at the screen centre D = Z = d and the footprint is a
    // circle of F·s·d/f texels.
    const View v = make_view(camera({0, 0, 0}, {0, 0, 1}, 60, 640, 480));
    const Object wall = plane({-2, 2, 5}, {4, 0, 0}, {0, -4, 0});
    const LodStudy c = lod_study(v, wall, 512, 512, cfg, 319.5, 239.5);
    const double want = std::log2(2 * 128.0 * 5 / v.focal);
    CHECK(c.paper_exact_d == doctest::Approx(want).epsilon(1e-12));
    CHECK(c.paper_z == doctest::Approx(want).epsilon(1e-12));
    CHECK(c.ellipse == doctest::Approx(want).epsilon(1e-12));
    // The D ≈ Z approximation is off by log2(D²/Z²) = log2(1 + (Xs²+Ys²)/f²) (SPEC §4.2).
    const View tv = make_view(camera({0, 1.5, 0}, {0, 0, 4}, 50, 640, 480));
    const Object floor = plane({-16, 0, 0}, {32, 0, 0}, {0, 0, 32});
    for (auto [x, y] : {std::pair{0.0, 479.0}, {639.0, 300.0}, {100.0, 420.0}, {319.5, 239.5}}) {
        const LodStudy st = lod_study(tv, floor, 1024, 1024, cfg, x, y);
        const double xs = tv.xs(x), ys = tv.ys(y);
        CHECK(std::fabs(st.paper_exact_d - st.paper_z -
                        std::log2(1 + (xs * xs + ys * ys) / (tv.focal * tv.focal))) < 1e-9);
    }
    // Isotropic texture on the floor, centre column: the plane's steepest direction is the
    // screen's vertical, where the Jacobian's major axis is |∂P/∂Ys|·s = s·Z²/(f·d) (derivation
    // in docs/stage_lod.md): the exact ellipse equals the Z formula there, and the exact-D
    // formula only on the centre row (D = Z). The D formula assumes a constant angle per pixel.
    for (double y = 260; y < 480; y += 20) {
        const LodStudy st = lod_study(tv, floor, 1024, 1024, cfg, 319.5, y);
        CHECK(st.ellipse == doctest::Approx(st.paper_z).epsilon(1e-9));
        CHECK(st.paper_exact_d > st.paper_z);
    }
    const LodStudy centre = lod_study(tv, floor, 1024, 1024, cfg, 319.5, 239.5);
    CHECK(centre.ellipse == doctest::Approx(centre.paper_exact_d).epsilon(1e-9));
    if (report()) {
        for (auto [x, y] :
             {std::pair{319.5, 239.5}, {319.5, 470.0}, {0.0, 479.0}, {639.0, 250.0}}) {
            const LodStudy st = lod_study(tv, floor, 1024, 1024, cfg, x, y);
            std::printf("study floor (%g, %g): exact-D %.4f  Z %.4f  ellipse %.4f\n", x, y,
                        st.paper_exact_d, st.paper_z, st.ellipse);
        }
    }
}

TEST_CASE("non-square pixels: δ = max(δx, δy) in K_plane, the exact-D term and the study") {
    // A wall facing the camera squarely at d = 5 (4 units of a 512-texel texture: s = 128
    // texels per unit), 640×480, fov_y 60°: f = 240/tan 30° = 240·√3 pixel heights. A pixel
    // a = δx/δy wide is a/f wide and 1/f high at unit distance; the paper's δ is max(a, 1)/f,
    // so at the screen centre (D = Z = d) λ = log2(F·s·δ·d) with F = 2 (lod.footprint = paper).
    HardwareConfig cfg;
    cfg.lod_footprint = 1;
    const double f = 240 * std::sqrt(3.0);
    const Object wall = plane({-2, 2, 5}, {4, 0, 0}, {0, -4, 0});
    for (double a : {1.0 / 16, 0.5, 1.0, 2.0, 16.0}) {
        CAPTURE(a);
        Camera cam = camera({0, 0, 0}, {0, 0, 1}, 60, 640, 480);
        cam.pixel_aspect = a;
        const View v = make_view(cam);
        CHECK(v.focal == doctest::Approx(f).epsilon(1e-12));
        const double want = std::log2(2 * 128.0 * std::max(a, 1.0) * 5 / f);
        const LodSetup s = make_lod_setup(v, wall, 512, 512, 10, TextureBinding{}, cfg);
        CHECK(s.k_plane_exact - 2 * std::log2(f / 5) == doctest::Approx(want).epsilon(1e-12));
        const LodStudy c = lod_study(v, wall, 512, 512, cfg, 319.5, 239.5);
        CHECK(c.paper_exact_d == doctest::Approx(want).epsilon(1e-12));
        CHECK(c.paper_z == doctest::Approx(want).epsilon(1e-12));
        // The Jacobian's major axis: the footprint's larger side, a/f or 1/f, times s·d.
        CHECK(c.ellipse == doctest::Approx(want).epsilon(1e-12));
        // Off the centre the D ≈ Z error is log2(1 + (a²·Xs² + Ys²)/f²): a pixel's column
        // lies a·Xs pixel heights from the axis.
        for (auto [x, y] : {std::pair{0, 0}, {639, 100}, {400, 479}}) {
            const double xs = x + 0.5 - 320, ys = 240 - (y + 0.5);
            const double term = std::log2(1 + (a * a * xs * xs + ys * ys) / (f * f));
            const LodStudy st = lod_study(v, wall, 512, 512, cfg, x, y);
            CHECK(st.paper_exact_d - st.paper_z == doctest::Approx(term).epsilon(1e-9));
            // The datapath's exact-D term (lod.distance = exact) against the same number.
            HardwareConfig z = cfg, exact = cfg;
            exact.lod_distance = 1;
            const LodUnit uz(z), ue(exact);
            LodIn in; // W = 2^(w_exp − 1) near 2^(K/2): λ near 0 without the term
            in.w_mant = WMantissa::from_double(0.5);
            in.w_exp = int(std::lround(s.k_plane_exact / 2)) + 1;
            in.x = x;
            in.y = y;
            const double got =
                ue.compute(s, in).lambda.to_double() - uz.compute(s, in).lambda.to_double();
            CHECK(std::fabs(got - term) <= 1.0 * kLsb);
        }
    }
    // Square pixels: the exact-D constants are one number, 1/f², as before the aspect existed.
    const LodSetup sq = make_lod_setup(make_view(camera({0, 0, 0}, {0, 0, 1}, 60, 640, 480)), wall,
                                       512, 512, 10, TextureBinding{}, cfg);
    CHECK(sq.inv_focal2.raw() == sq.inv_focal2_x.raw());
}
