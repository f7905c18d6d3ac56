// The pipeline is composed from the scene (SPEC §1, issue 7): a scene without contour bindings
// builds no contour unit (seen through the Pipeline API and `texsim info`), one with them
// does, the filter of each binding is the one the scene names, and the functional model
// without goldens produces exactly the bit-exact fields of the full model.
#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/scene.hpp"

using texsim::testing::read_all;
using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;

namespace {

bool has(const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
}

// The "pipeline …" line of `texsim info` and the stage lines under it.
std::string info_pipeline(const std::string& scene) {
    const auto r = run_cli({"info", source_path(scene)});
    REQUIRE(r.code == 0);
    const std::size_t at = r.out.find("\npipeline ");
    REQUIRE(at != std::string::npos);
    return r.out.substr(at + 1);
}

} // namespace

TEST_CASE("a scene without contour textures builds no contour stage; one with them does") {
    const texsim::Scene plain =
        texsim::load_scene(source_path("scenes/regress/plane_checker.json"));
    REQUIRE(std::none_of(plain.objects.begin(), plain.objects.end(),
                         [](const texsim::Object& o) { return bool(o.contour); }));
    const texsim::Pipeline p(plain);
    CHECK_FALSE(p.has_contour());
    CHECK_FALSE(has(p.stage_names(), "contour"));
    CHECK(p.stage_names() ==
          std::vector<std::string>{"perspective", "lod", "address", "fetch", "filter"});
    const std::string info = info_pipeline("scenes/regress/plane_checker.json");
    CHECK(info.find("contour") == std::string::npos);
    CHECK(info.find("  filter: modes trilinear") != std::string::npos);

    const texsim::Scene with = texsim::load_scene(source_path("scenes/regress/plane_contour.json"));
    REQUIRE(std::any_of(with.objects.begin(), with.objects.end(),
                        [](const texsim::Object& o) { return bool(o.contour); }));
    const texsim::Pipeline q(with);
    CHECK(q.has_contour());
    CHECK(q.stage_names().back() == "contour");
    const std::string info_c = info_pipeline("scenes/regress/plane_contour.json");
    CHECK(info_c.find("-> filter -> contour\n") != std::string::npos);
    CHECK(info_c.find("\n  contour: ") != std::string::npos);

    // The contour effect switched off: the bindings are still sampled, the unit is not built.
    texsim::Scene off = with;
    off.effects.contour = false;
    const texsim::Pipeline r(off);
    CHECK_FALSE(r.has_contour());
    CHECK_FALSE(has(r.stage_names(), "contour"));
}

TEST_CASE("free forms compose their own units: no perspective unit without planes") {
    // cylinder: a free form only, textured; no plane, so no perspective rows.
    const texsim::Scene ff = texsim::load_scene(source_path("scenes/regress/cylinder.json"));
    REQUIRE(std::all_of(ff.objects.begin(), ff.objects.end(),
                        [](const texsim::Object& o) { return texsim::is_free_form(o.kind); }));
    const texsim::Pipeline p(ff);
    REQUIRE(p.freeform() != nullptr);
    CHECK(p.stage_names() ==
          std::vector<std::string>{"hit", "mapping", "lod", "address", "fetch", "filter"});
    CHECK(p.start_row(0, 0).empty());
    const std::string info = info_pipeline("scenes/regress/cylinder.json");
    CHECK(info.find("pipeline hit -> mapping -> lod") != std::string::npos);
    CHECK(info.find("  perspective:") == std::string::npos);
    CHECK(info.find("  mapping: ") != std::string::npos);

    // A plane-only scene builds no free-form path (no Embree device).
    const texsim::Pipeline planar(
        texsim::load_scene(source_path("scenes/regress/plane_checker.json")));
    CHECK(planar.freeform() == nullptr);

    // The ray-marched phantom: the volume unit and the march are composed in.
    const texsim::Pipeline tomo(texsim::load_scene(source_path("scenes/regress/tomography.json")));
    CHECK(has(tomo.stage_names(), "volume"));
    CHECK(has(tomo.stage_names(), "march"));
    CHECK_FALSE(has(p.stage_names(), "volume"));
    CHECK_FALSE(has(p.stage_names(), "march"));
}

TEST_CASE("each binding's filter is bound at setup to the mode the scene names") {
    texsim::Scene s = texsim::load_scene(source_path("scenes/regress/plane_checker.json"));
    for (texsim::Filter f :
         {texsim::Filter::Nearest, texsim::Filter::Bilinear, texsim::Filter::Trilinear}) {
        s.objects[0].texture->filter = f;
        const texsim::Pipeline p(s);
        CHECK(p.filters() == std::vector<texsim::Filter>{f});
        // Distinct modes bind distinct functions.
        const texsim::FilterFn fn = p.planes()[0].texture->filter;
        const bool bound = fn != nullptr;
        REQUIRE(bound);
        texsim::Scene other = s;
        other.objects[0].texture->filter =
            f == texsim::Filter::Nearest ? texsim::Filter::Bilinear : texsim::Filter::Nearest;
        const texsim::Pipeline q(other);
        const bool distinct = q.planes()[0].texture->filter != fn;
        CHECK(distinct);
    }
}

TEST_CASE("the functional model without goldens gives the same bit-exact trace") {
    const TempDir dir;
    for (const std::string& rel : texsim::testing::regression_scenes()) {
        const texsim::Scene scene = texsim::load_scene(source_path(rel));
        const texsim::Pipeline full(scene);
        const texsim::Pipeline functional(scene, texsim::PipelineOptions{false});
        CHECK(full.options().goldens);
        CHECK_FALSE(functional.options().goldens);
        {
            texsim::TraceSink a(full, dir.file("full.trace"));
            texsim::run_frame(full, {&a}, nullptr);
            texsim::TraceSink b(functional, dir.file("functional.trace"));
            texsim::run_frame(functional, {&b}, nullptr);
        }
        const std::string a = read_all(dir.file("full.trace"));
        INFO(rel);
        CHECK(a.size() > 1000);
        CHECK(a == read_all(dir.file("functional.trace")));
        // And the goldens really are skipped: the first textured pixel's end-to-end λ and
        // LOD-study values are computed only by the full model.
        std::vector<texsim::PerspectiveNumerators> rows =
            full.start_row(0, scene.camera.height - 1);
        const int y = scene.camera.height - 1;
        for (int x = 0; x < scene.camera.width; ++x) {
            const texsim::PixelResult f = full.evaluate(x, y, rows);
            const texsim::PixelResult g = functional.evaluate(x, y, rows);
            full.step_row(rows);
            const texsim::SampleResult* fs = f.texture   ? &*f.texture
                                             : f.contour ? &f.contour->shape
                                                         : nullptr;
            const texsim::SampleResult* gs = g.texture   ? &*g.texture
                                             : g.contour ? &g.contour->shape
                                                         : nullptr;
            if (!fs) continue;
            REQUIRE(gs != nullptr);
            CHECK(fs->study.paper_z != 0.0);
            CHECK(gs->study.paper_z == 0.0);
            CHECK(g.color == f.color);
            break;
        }
    }
}

TEST_CASE("the functional fast path gives evaluate()'s colour on every pixel") {
    std::vector<texsim::Scene> scenes;
    for (const std::string& rel : texsim::testing::regression_scenes()) {
        scenes.push_back(texsim::load_scene(source_path(rel)));
        texsim::Scene off = scenes.back();
        off.effects.mipmap = false;
        off.effects.contour = false;
        scenes.push_back(off);
    }
    // Every filter on the checker; and a second, untextured plane, so visibility divides.
    for (texsim::Filter f : {texsim::Filter::Nearest, texsim::Filter::Bilinear}) {
        texsim::Scene s = scenes[0];
        s.objects[0].texture->filter = f;
        scenes.push_back(s);
    }
    {
        texsim::Scene s = scenes[0];
        texsim::Object below = s.objects[0];
        below.origin.y -= 0.5; // below: both planes valid on many pixels, the textured one nearer
        below.texture.reset();
        s.objects.push_back(below);
        scenes.push_back(s);
    }
    for (const texsim::Scene& scene : scenes) {
        const texsim::Pipeline p(scene, texsim::PipelineOptions{false});
        std::size_t differ = 0, span_differ = 0, textured = 0;
        const int w = scene.camera.width;
        std::vector<texsim::Rgba8> span(static_cast<std::size_t>(w)),
            tail(static_cast<std::size_t>(w));
        for (int y = 0; y < scene.camera.height; ++y) {
            std::vector<texsim::PerspectiveNumerators> rows = p.start_row(0, y);
            p.shade_span(0, y, w, span.data());
            // A span that starts mid-row, with a last batch shorter than the others.
            const int x0 = 1 + y % 7;
            p.shade_span(x0, y, w - x0, tail.data());
            for (int x = 0; x < w; ++x) {
                const texsim::PixelResult px = p.evaluate(x, y, rows);
                differ += p.shade(x, y, rows) == px.color ? 0 : 1;
                span_differ += span[std::size_t(x)] == px.color ? 0 : 1;
                if (x >= x0) span_differ += tail[std::size_t(x - x0)] == px.color ? 0 : 1;
                textured += px.texture || px.contour || px.freeform || px.volume ? 1 : 0;
                p.step_row(rows);
            }
        }
        INFO(scene.file << " objects " << scene.objects.size());
        CHECK(textured > scene.camera.width * scene.camera.height / 8); // coverage
        CHECK(differ == 0);
        CHECK(span_differ == 0);
    }
}
