// The free-form path end to end (SPEC §4.6, docs/stage_volume.md): the curved-surface LOD
// against hand derivations and its stage-local golden, seam and pole pixels (λ and the
// address continuous, flags set), the error table of every free-form regression scene, and
// determinism of the traces.
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/scene.hpp"
#include "texsim/surface_lod.hpp"
#include "unit/freeform.hpp"

using texsim::testing::read_all;
using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;

namespace {

const char* kFreeformRegression[] = {"scenes/regress/two_ellipsoids.json",
                                     "scenes/regress/cylinder.json",
                                     "scenes/regress/heightnet.json"};

// One free form at (0, 0, z) seen from the origin along +Z, fov_y 40°, 65×49 pixels (odd, so
// the centre pixel's ray is the view axis), a 256×256 checker, default hardware.
std::string one_object(const std::string& type_and_shape, const std::string& rotate,
                       const std::string& mapping, double z, int w = 65, int h = 49) {
    std::ostringstream s;
    s << R"({"camera": {"position": [0, 0, 0], "look_at": [0, 0, 10], "fov_y_deg": 40,
                        "resolution": [)"
      << w << ", " << h << R"(]},
      "textures": {"c": {"type": "checker", "size": [256, 256], "squares": 16}},
      "objects": [{)"
      << type_and_shape << R"(, "placement": {"translate": [0, 0, )" << z << R"(], "rotate_deg": )"
      << rotate << R"(}, "mapping": ")" << mapping << R"(", "texture": {"ref": "c"}}]})";
    return s.str();
}

texsim::PixelResult pixel(const texsim::Pipeline& p, int x, int y) {
    auto rows = p.start_row(x, y);
    return p.evaluate(x, y, rows);
}

std::vector<texsim::PixelResult> frame(const texsim::Pipeline& p) {
    std::vector<texsim::PixelResult> out;
    const int w = p.scene().camera.width, h = p.scene().camera.height;
    for (int y = 0; y < h; ++y) {
        auto rows = p.start_row(0, y);
        for (int x = 0; x < w; ++x) {
            out.push_back(p.evaluate(x, y, rows));
            p.step_row(rows);
        }
    }
    return out;
}

} // namespace

TEST_CASE("curved-surface LOD at the view axis equals the hand-derived diameter") {
    // Unit sphere / cylinder at distance 5, axis turned to world +Y: the centre ray meets the
    // equator at D = d = 4 (the tangent plane faces the eye). One pixel covers Ø = D²/(f·d)
    // = 4/f object units; F = 2 (lod.footprint = paper); texels per object unit there:
    //   spherical_colatitude  s_U = s_V = 256/(2π)
    //   cylindrical           s_U = 256/(2π), s_V = 256/2 (the larger)
    const double f = 24.5 / std::tan(20.0 * std::numbers::pi / 180);
    struct Case {
        std::string shape, mapping;
        double texels_per_unit;
    };
    const Case cases[] = {
        {R"("type": "sphere", "radius": 1)", "spherical_colatitude", 256 / (2 * std::numbers::pi)},
        {R"("type": "cylinder", "radius": 1, "half_height": 1)", "cylindrical", 128.0},
    };
    for (const Case& c : cases) {
        TempDir dir;
        const texsim::Scene s = texsim::load_scene(
            dir.write("s.json", one_object(c.shape, "[-90, 0, 0]", c.mapping, 5)));
        const texsim::Pipeline p(s);
        const texsim::PixelResult px = pixel(p, 32, 24);
        REQUIRE(px.object == 0);
        REQUIRE(px.freeform);
        REQUIRE(px.texture);
        const double expected = std::log2(2 * (4 / f) * c.texels_per_unit);
        INFO(c.mapping << ": expected " << expected);
        CHECK(px.freeform->t * f == doctest::Approx(4.0)); // the ray's length is f per unit t
        // Rounding: λ to 1/256, the three setup constants to 2^−13 each, D² and d to 2^−40.
        CHECK(std::fabs(px.texture->lod.lambda.to_double() - expected) <= 1.5 / 256);
        CHECK(px.texture->lambda_e2e == doctest::Approx(expected).epsilon(1e-9));
        // The ray-differential ellipse: a circle of D/f object units, through the same
        // texel density (its major axis is the larger of the two scales).
        CHECK(px.freeform->lambda_ellipse == doctest::Approx(expected).epsilon(1e-6));
    }
}

TEST_CASE("the surface LOD datapath is within 1 LSB of its stage-local golden") {
    texsim::HardwareConfig cfg;
    texsim::SurfaceLodUnit unit(cfg);
    texsim::View view;
    view.focal = 400;
    texsim::TextureBinding b;
    texsim::Object ob;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> coord(-1, 1), logd(-2, 12), frac(0.01, 1);
    for (texsim::VolumeMapping m :
         {texsim::VolumeMapping::Linear, texsim::VolumeMapping::Cylindrical,
          texsim::VolumeMapping::Spherical, texsim::VolumeMapping::SphericalColatitude}) {
        ob.mapping = m;
        ob.placement.scale = {1.5, 2, 3};
        const auto setup = texsim::make_surface_lod_setup(view, ob, 256, 128, 9, b, cfg);
        double worst = 0;
        int poles = 0;
        for (int i = 0; i < 4000; ++i) {
            texsim::SurfaceLodIn in;
            // Some points close to the axis, so that the pole rule acts.
            const double k = (i % 4 == 0) ? 1e-3 : 1.0;
            in.coord = {texsim::quantise_object_coord(k * coord(rng), 16),
                        texsim::quantise_object_coord(k * coord(rng), 16),
                        texsim::quantise_object_coord(coord(rng), 16)};
            const double dist = std::exp2(logd(rng));
            in.dist2 = texsim::quantise_distance(dist * dist);
            in.plane_dist = texsim::quantise_distance(dist * frac(rng));
            const auto out = unit.compute(setup, in);
            const auto g = texsim::surface_lod_formula(
                setup, in.coord.x.to_double(), in.coord.y.to_double(), in.coord.z.to_double(),
                in.dist2.to_double(), in.plane_dist.to_double(), false);
            const double err = std::fabs(out.lod.lambda.to_double() - g.select.lambda) * 256;
            worst = std::max(worst, err);
            if (out.flags & texsim::kSurfacePole) ++poles;
            // The same level, unless the golden λ lies within the error of a level boundary.
            const double to_boundary = std::fabs(g.select.lambda - std::round(g.select.lambda));
            if (to_boundary * 256 > err) CHECK(out.lod.fine == g.select.fine);
        }
        MESSAGE(std::string(texsim::to_string(m)) << ": worst " << worst << " LSB of lambda, "
                                                  << poles << " inputs under the pole rule");
        CHECK(worst <= 1.0);
        if (m != texsim::VolumeMapping::Linear) CHECK(poles > 0);
    }
}

TEST_CASE("mapped coordinates become texel coordinates by one rounding, half up") {
    using texsim::MappedCoord;
    CHECK(texsim::mapped_to_texel(MappedCoord::from_double(0.5), 256).to_double() == 128.0);
    // 1 LSB of U (2^−24) × 256 = 2^−16: below half an LSB of u (2^−9), rounds to 0.
    CHECK(texsim::mapped_to_texel(MappedCoord::from_raw(1), 256).raw() == 0);
    // 2^−17 × 256 = 2^−9: exactly half an LSB, rounds up to 2^−8.
    CHECK(texsim::mapped_to_texel(MappedCoord::from_raw(128), 256).raw() == 1);
    CHECK(texsim::mapped_to_texel(MappedCoord::from_raw(-128), 256).raw() == 0);
    // A non-power-of-two size: 0.75 × 100 = 75.
    CHECK(texsim::mapped_to_texel(MappedCoord::from_double(0.75), 100).to_double() == 75.0);
}

TEST_CASE("seam and pole pixels: λ and the address are continuous, the flags are set") {
    // A unit sphere with its +Z pole towards the eye (rotated 180° about Y), paper's spherical
    // mapping: the pole is the centre pixel, the seam (object −X) runs from it to the right.
    TempDir dir;
    const texsim::Scene s =
        texsim::load_scene(dir.write("s.json", one_object(R"("type": "sphere", "radius": 1)",
                                                          "[0, 180, 0]", "spherical", 4, 33, 33)));
    const texsim::Pipeline p(s);
    const auto px = frame(p);
    const int w = 33, h = 33;
    const double cap = std::log2(2 * 256 / std::numbers::pi); // log2(F·w/π), the pole's limit
    int pole_flags = 0, seam_flags = 0, seam_pairs = 0;
    double worst_dlambda = 0, worst_step = 0, max_lambda = -100;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const texsim::PixelResult& a = px[std::size_t(y * w + x)];
            if (!a.freeform || !a.texture) continue;
            const texsim::FreeformResult& fa = *a.freeform;
            max_lambda = std::max(max_lambda, a.texture->lod.lambda.to_double());
            if (fa.lod.flags & texsim::kSurfacePole) {
                ++pole_flags;
                // The rule acts only where the footprint covers the axis.
                const double rho = std::hypot(fa.object_point.x, fa.object_point.y);
                CHECK(rho <= std::exp2(fa.lod.log2_footprint.to_double()));
            }
            if (fa.map.flags & texsim::kVolumeSeam) {
                ++seam_flags;
                CHECK(fa.map.u.raw() == 0);
            }
            for (const auto& [nx, ny] : {std::pair{x + 1, y}, std::pair{x, y + 1}}) {
                if (nx >= w || ny >= h) continue;
                const texsim::PixelResult& b = px[std::size_t(ny * w + nx)];
                if (!b.freeform || !b.texture) continue;
                const texsim::FreeformResult& fb = *b.freeform;
                const auto& la = a.texture->lod;
                const auto& lb = b.texture->lod;
                // λ's continuity where the surface faces the eye (d ≥ D/2); towards the
                // silhouette λ rises as 1/d, by design, in every mapping.
                auto facing = [](const texsim::FreeformResult& f) {
                    return 4 * f.hit.plane_dist.to_double() * f.hit.plane_dist.to_double() >=
                           f.hit.dist2.to_double();
                };
                if (facing(fa) && facing(fb))
                    worst_dlambda = std::max(
                        worst_dlambda, std::fabs(la.lambda.to_double() - lb.lambda.to_double()));
                // The texel step between neighbours, in texels of the coarser level either
                // samples: U across the seam by the wrapped difference.
                const int level = std::max(la.coarse, lb.coarse);
                const double du =
                    texsim::wrapped_turn_difference(fa.map.u, fb.map.u).to_double() * 256;
                const double dv = (fa.map.v.to_double() - fb.map.v.to_double()) * 256;
                const double step = std::max(std::fabs(du), std::fabs(dv)) / std::exp2(level);
                worst_step = std::max(worst_step, step);
                CHECK(step <= 1.0);
                // The addresses: the fine texel indices, modulo the level's width.
                if (la.fine == lb.fine) {
                    const int lw = std::max(1, 256 >> la.fine);
                    int di = (a.texture->addr.fine.i[0] - b.texture->addr.fine.i[0]) % lw;
                    if (di > lw / 2) di -= lw;
                    if (di < -lw / 2) di += lw;
                    CHECK(std::abs(di) <= (1 << (level - la.fine)) + 1);
                }
                if (std::fabs(fa.map.u.to_double() - fb.map.u.to_double()) > 0.5) ++seam_pairs;
            }
        }
    }
    MESSAGE("pole flags " << pole_flags << ", seam flags " << seam_flags << ", seam pairs "
                          << seam_pairs << ", max |dλ| " << worst_dlambda << ", max step "
                          << worst_step << " coarse texels, max λ " << max_lambda << " (cap " << cap
                          << ")");
    CHECK(pole_flags > 0);
    CHECK(seam_flags > 0);
    CHECK(seam_pairs > 0);
    // Neighbouring hits are at most one footprint Ø apart and the rule keeps ρ ≥ Ø/2, so ρ
    // changes by at most 3× between neighbours: |Δλ| ≤ log2 3, plus the footprint's own
    // change and rounding (one λ LSB each side).
    CHECK(worst_dlambda <= std::log2(3.0) + 2.0 / 256);
    CHECK(max_lambda <= cap + 3.0 / 256);
    // The pole pixel itself: the exact footprint (no rule) is unbounded there.
    const texsim::PixelResult& centre = px[std::size_t(16 * w + 16)];
    REQUIRE(centre.freeform);
    CHECK((centre.freeform->map.flags & texsim::kVolumePole) != 0);
    CHECK(centre.freeform->lambda_ellipse > cap);
}

TEST_CASE("error table of every free-form regression scene: the targets hold") {
    for (const char* rel : kFreeformRegression) {
        const texsim::Scene scene = texsim::load_scene(source_path(rel));
        const texsim::Pipeline p(scene);
        REQUIRE(p.freeform() != nullptr);
        texsim::StatsSink stats(p);
        texsim::run_frame(p, {&stats}, nullptr);
        std::ostringstream table;
        stats.stats.print(table);
        MESSAGE(std::string(rel) << "\n" << table.str());
        for (const auto& s : stats.stats.stats()) {
            INFO(rel << ": " << s.name << " max " << s.max << " mean " << s.mean());
            CHECK(s.passed());
        }
        for (const char* name : {"vol.u local", "vol.v local", "vol.w local", "lod.lambda local",
                                 "trilinear local", "trilinear e2e", "surf.lod paper-ellipse"}) {
            const texsim::ErrorStat* s = stats.stats.find(name);
            REQUIRE(s != nullptr);
            CHECK_MESSAGE(s->count > 0, name);
        }
    }
}

TEST_CASE("free-form traces are deterministic and carry the free-form stages") {
    TempDir dir;
    for (const char* rel : kFreeformRegression) {
        const std::string a = dir.file("a.trace"), b = dir.file("b.trace");
        for (const std::string& out : {a, b}) {
            const auto r = run_cli({"trace", source_path(rel), "-o", out, "--timing", "--quiet"});
            INFO(r.err);
            REQUIRE(r.code == 0);
        }
        const std::string ta = read_all(a);
        CHECK(ta == read_all(b));
        for (const char* stage : {"stage hit ", "stage vol.map ", "stage surf.lod ", " hit x=",
                                  " vol.map u=", " surf.lod footprint=", " tex.lod lambda="})
            CHECK_MESSAGE(ta.find(stage) != std::string::npos, rel << ": " << stage);
    }
}

TEST_CASE("a free-form scene's EXR has the free-form channels") {
    TempDir dir;
    const std::string exr = dir.file("out.exr");
    const auto r =
        run_cli({"render", source_path("scenes/regress/cylinder.json"), "-o", exr, "--quiet"});
    INFO(r.err);
    REQUIRE(r.code == 0);
    const texsim::Scene scene = texsim::load_scene(source_path("scenes/regress/cylinder.json"));
    const texsim::Pipeline p(scene);
    const auto names = texsim::ExrSink::channel_names(p);
    for (const char* n : {"hit.x", "hit.y", "hit.z", "vol.u", "vol.v", "vol.w", "vol.flags",
                          "surf.flags", "lod.lambda", "study.ellipse"})
        CHECK_MESSAGE(std::find(names.begin(), names.end(), n) != names.end(), n);
}

TEST_CASE("non-square pixels: the curved-surface LOD takes δ = max(δx, δy)") {
    // The sphere of the test above, spherical_colatitude (s_U = s_V = 256/(2π) at the
    // equator), seen with pixels a = δx/δy wide: a pixel is 1/f high and a/f wide at unit
    // distance, so at D = d = 4 its footprint is 4a/f by 4/f object units. The paper's
    // diameter takes δ = max(a, 1)/f: Ø = 4·max(a, 1)/f; the ray-differential ellipse's major
    // axis is the footprint's larger side, the same.
    const double f = 24.5 / std::tan(20.0 * std::numbers::pi / 180);
    const double s_u = 256 / (2 * std::numbers::pi);
    for (double a : {0.5, 1.0, 2.0, 3.0}) {
        TempDir dir;
        std::string json = one_object(R"("type": "sphere", "radius": 1)", "[-90, 0, 0]",
                                      "spherical_colatitude", 5);
        const std::string key = R"("fov_y_deg": 40,)";
        json.replace(json.find(key), key.size(),
                     R"("fov_y_deg": 40, "pixel_aspect": )" + std::to_string(a) + ",");
        const texsim::Scene s = texsim::load_scene(dir.write("s.json", json));
        CHECK(s.camera.pixel_aspect == a);
        const texsim::Pipeline p(s);
        const texsim::PixelResult px = pixel(p, 32, 24);
        REQUIRE(px.freeform);
        REQUIRE(px.texture);
        const double expected = std::log2(2 * (4 * std::max(a, 1.0) / f) * s_u);
        INFO("a = " << a << ": expected " << expected);
        CHECK(std::fabs(px.texture->lod.lambda.to_double() - expected) <= 1.5 / 256);
        CHECK(px.texture->lambda_e2e == doctest::Approx(expected).epsilon(1e-9));
        CHECK(px.freeform->lambda_ellipse == doctest::Approx(expected).epsilon(1e-6));
    }
}

TEST_CASE(
    "scenes/anamorphic.json: pixels twice as wide, the floor and the ellipsoids one level up") {
    // two_ellipsoids through 320×480 pixels of aspect 2 (the same field of view as 640×480):
    // δ = max(δx, δy) = 2/f, so K_plane of the floor and k_footprint of each ellipsoid are
    // exactly one level above the square-pixel scene's (the same f: fov_y and height agree).
    const texsim::Scene wide = texsim::load_scene(source_path("scenes/anamorphic.json"));
    const texsim::Scene square = texsim::load_scene(source_path("scenes/two_ellipsoids.json"));
    CHECK(wide.camera.pixel_aspect == 2);
    const texsim::Pipeline pw(wide), ps(square);
    CHECK(pw.view().focal == ps.view().focal);
    const auto& floor_w = pw.planes()[2].texture;
    const auto& floor_s = ps.planes()[2].texture;
    REQUIRE(floor_w);
    REQUIRE(floor_s);
    CHECK(floor_w->lod.k_plane_exact - floor_s->lod.k_plane_exact ==
          doctest::Approx(1.0).epsilon(1e-12));
    for (int object : {0, 1}) {
        const auto* fw = pw.freeform()->setup(object);
        const auto* fs = ps.freeform()->setup(object);
        REQUIRE((fw && fw->texture && fs && fs->texture));
        CHECK(fw->texture->lod.k_footprint_exact - fs->texture->lod.k_footprint_exact ==
              doctest::Approx(1.0).epsilon(1e-12));
    }
    // The whole frame (a quarter of it) within every accuracy target.
    TempDir dir;
    const auto r = run_cli({"render", source_path("scenes/anamorphic.json"), "-o",
                            dir.file("a.exr"), "--resolution", "80x120", "--check", "--quiet"});
    INFO(r.out << r.err);
    CHECK(r.code == 0);
}
