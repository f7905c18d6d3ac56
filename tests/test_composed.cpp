// The pipeline is composed from the scene (SPEC §1, issue 7): a scene without contour bindings
// builds no contour unit (seen through the Pipeline API and `texsim info`), one with them
// does, the filter of each binding is the one the scene names, and the functional model
// without goldens produces exactly the bit-exact fields of the full model.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/scene.hpp"
#include "unit/freeform.hpp"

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

// Every field of a pixel's result as numbers (a volume's: its colours) (bit-exact fields by their
// raw values, goldens as they are), in a fixed order: two results are equal when these are bit for
// bit.
struct Fields {
    std::vector<double> v;
    template <class F>
    void fixed(const F& f) {
        v.push_back(double(f.raw()));
    }
    void add(double d) { v.push_back(d); }
    void colour(const texsim::Rgba8& c) {
        for (int k = 0; k < 4; ++k) add(c[std::size_t(k)]);
    }
    void golden(const texsim::PerspectiveGolden& g) {
        for (double d : {g.u, g.v, g.w, g.behind ? 1.0 : 0.0}) add(d);
    }
    void level(const texsim::LevelAddress& a) {
        add(a.level);
        for (int k = 0; k < 2; ++k) {
            add(a.i[std::size_t(k)]);
            add(a.j[std::size_t(k)]);
        }
        fixed(a.alpha);
        fixed(a.beta);
        for (const texsim::CoordSplit* c : {&a.su, &a.sv}) {
            add(c->block);
            add(c->local);
            fixed(c->weight);
            add(c->drop);
        }
        for (std::uint32_t x : a.addr) add(x);
        add(a.border_mask);
    }
    void sample(const texsim::SampleResult& s) {
        fixed(s.lod.lambda);
        add(s.lod.fine);
        add(s.lod.coarse);
        fixed(s.lod.gamma);
        add(s.lod.flags);
        level(s.addr.fine);
        level(s.addr.coarse);
        add(s.addr.two_levels);
        colour(s.tri.color);
        for (const texsim::Blend& b : s.tri.unrounded) fixed(b);
        add(s.lambda_local);
        for (double d : s.color_local) add(d);
        add(s.lambda_e2e);
        for (double d : {s.study.paper_exact_d, s.study.paper_z, s.study.ellipse}) add(d);
        for (double d : s.color_e2e) add(d);
    }
    explicit Fields(const texsim::PixelResult& px) {
        for (int d : {px.x, px.y, px.object}) add(d);
        fixed(px.persp.u);
        fixed(px.persp.v);
        fixed(px.persp.w_mant);
        add(px.persp.w_exp);
        fixed(px.persp.recip);
        add(px.persp.flags);
        golden(px.persp_local);
        golden(px.persp_e2e);
        add(px.chain_count);
        for (int k = 0; k < px.chain_count; ++k) {
            const texsim::ChainLookup& c = px.chain[std::size_t(k)];
            fixed(c.persp.u);
            fixed(c.persp.v);
            fixed(c.persp.w_mant);
            add(c.persp.w_exp);
            golden(c.persp_local);
            golden(c.persp_e2e);
            sample(c.sample);
        }
        if (px.chain_count > 0) {
            for (const texsim::TexCoord* t :
                 {&px.offset.du, &px.offset.dv, &px.moved_u, &px.moved_v})
                fixed(*t);
            for (double d : px.offset_local) add(d);
            for (double d : px.offset_e2e) add(d);
        }
        add(px.texture.has_value());
        if (px.texture) sample(*px.texture);
        add(px.contour.has_value());
        if (px.contour) {
            const texsim::ContourResult& c = *px.contour;
            sample(c.shape);
            sample(c.inside);
            sample(c.outside);
            add(c.inside_textured);
            add(c.outside_textured);
            fixed(c.out.t);
            add(c.out.t8);
            colour(c.out.color);
            fixed(c.out.delta);
            add(c.out.shift);
            fixed(c.out.gamma);
            add(c.out.magnified);
            for (double d : {c.t_local, c.t_exact, c.t_e2e}) add(d);
        }
        add(px.freeform.has_value());
        if (px.freeform) {
            const texsim::FreeformResult& r = *px.freeform;
            add(r.t);
            for (int k = 0; k < 3; ++k) add(r.object_point[k]);
            for (const auto* c : {&r.hit.coord.x, &r.hit.coord.y, &r.hit.coord.z}) fixed(*c);
            for (const auto* d : {&r.hit.dist2, &r.hit.plane_dist}) {
                fixed(d->mant);
                add(d->exp);
            }
            for (const auto* c : {&r.map.u, &r.map.v, &r.map.w}) fixed(*c);
            add(r.map.flags);
            for (const auto* g : {&r.map_local, &r.map_e2e})
                for (double d : {g->u, g->v, g->w}) add(d);
            fixed(r.lod.lod.lambda);
            fixed(r.lod.log2_footprint);
            fixed(r.lod.log2_su);
            fixed(r.lod.log2_sv);
            add(r.lod.flags);
            for (double d : {r.lambda_ellipse, r.lambda_paper}) add(d);
            add(r.last_level);
        }
        add(px.volume.has_value());
        if (px.volume) {
            colour(px.volume->color);
            for (double d : px.volume->color_e2e) add(d);
        }
        colour(px.color);
        for (double d : px.color_e2e) add(d);
    }
    // Bit for bit, so that NaN equals NaN (the LOD study's, beyond a horizon).
    bool operator==(const Fields& o) const {
        return v.size() == o.v.size() &&
               std::memcmp(v.data(), o.v.data(), v.size() * sizeof(double)) == 0;
    }
};

// The regression scenes, each with mipmap and contour off too, the checker under every filter
// and with a second, untextured plane below it (visibility then divides).
std::vector<texsim::Scene> composition_scenes() {
    std::vector<texsim::Scene> scenes;
    for (const std::string& rel : texsim::testing::regression_scenes()) {
        scenes.push_back(texsim::load_scene(source_path(rel)));
        texsim::Scene off = scenes.back();
        off.effects.mipmap = false;
        off.effects.contour = false;
        scenes.push_back(off);
    }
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
    return scenes;
}

} // namespace

TEST_CASE("a scene without contour textures builds no contour stage, one with them does") {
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
        // A free form's too: its mapping's end-to-end golden is the full model's alone.
        if (!full.freeform()) continue;
        std::size_t freeform_pixels = 0;
        for (int y = 0; y < scene.camera.height; ++y) {
            std::vector<texsim::PerspectiveNumerators> r = full.start_row(0, y);
            for (int x = 0; x < scene.camera.width; ++x, full.step_row(r)) {
                const texsim::PixelResult f = full.evaluate(x, y, r);
                if (!f.freeform || f.volume) continue;
                const texsim::PixelResult g = functional.evaluate(x, y, r);
                REQUIRE(g.freeform.has_value());
                ++freeform_pixels;
                CHECK(g.freeform->map_e2e.u == 0.0);
                CHECK(g.freeform->map_local.u == 0.0);
                CHECK(g.color == f.color);
                CHECK(g.freeform->map.u.raw() == f.freeform->map.u.raw());
            }
        }
        if (!full.freeform()->volume()) CHECK(freeform_pixels > 0);
    }
}

TEST_CASE("the functional fast path gives evaluate()'s colour on every pixel") {
    const std::vector<texsim::Scene> scenes = composition_scenes();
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

TEST_CASE("evaluate_span gives evaluate()'s result, field for field, on every pixel") {
    // The batched stages (FastSampler::stage_batch) against the units one pixel at a time, with
    // and without goldens, over whole rows and over spans that start mid-row.
    for (const texsim::Scene& scene : composition_scenes()) {
        for (bool goldens : {true, false}) {
            const texsim::Pipeline p(scene, texsim::PipelineOptions{goldens});
            const int w = scene.camera.width;
            std::vector<texsim::PixelResult> span(static_cast<std::size_t>(w)),
                tail(static_cast<std::size_t>(w));
            std::size_t differ = 0, textured = 0;
            for (int y = 0; y < scene.camera.height; ++y) {
                p.evaluate_span(0, y, w, span.data());
                const int x0 = 1 + y % 7;
                p.evaluate_span(x0, y, w - x0, tail.data());
                std::vector<texsim::PerspectiveNumerators> rows = p.start_row(0, y);
                for (int x = 0; x < w; ++x, p.step_row(rows)) {
                    const Fields one(p.evaluate(x, y, rows));
                    differ += Fields(span[std::size_t(x)]) == one ? 0 : 1;
                    if (x >= x0) differ += Fields(tail[std::size_t(x - x0)]) == one ? 0 : 1;
                    const texsim::PixelResult& px = span[std::size_t(x)];
                    textured += px.texture || px.contour ? 1 : 0;
                }
            }
            INFO(scene.file << " objects " << scene.objects.size() << " goldens " << goldens);
            CHECK(differ == 0);
            if (!p.freeform()) CHECK(textured > std::size_t(w * scene.camera.height / 8));
        }
    }
}
