// The functional fast path (unit/fast_sampler.*) against the bit-exact units: the two run
// the same lane code, so these tests check the composition (batches, padding, the fetch, which
// level is blended, forward differences) and that every SIMD target gives the same bits: random
// numerators over every knob that changes the datapath, every filter and wrap mode, on every
// target this CPU and binary have and the portable one; and whole full-size frames of the
// planar scenes against Pipeline::evaluate.
#include <doctest/doctest.h>

#include "test_util.hpp"
#include "texsim/error.hpp"
#include "texsim/simd.hpp"
#include "unit/fast_sampler.hpp"
#include "unit/pipeline.hpp"

using texsim::testing::source_path;
using texsim::testing::TempDir;
using texsim::testing::TestRng;

namespace {

// A texture of random texels (w × h, written through OpenImageIO): a checker's two colours
// would hide a channel mix-up.
std::string write_noise(const TempDir& dir, int w, int h, TestRng& rng) {
    std::vector<unsigned char> px(std::size_t(w) * std::size_t(h) * 4);
    for (unsigned char& c : px) c = (unsigned char)rng.byte();
    const std::string path =
        dir.file("noise_" + std::to_string(w) + "x" + std::to_string(h) + ".png");
    texsim::testing::write_rgba8_image(path, w, h, px);
    return path;
}

struct Case {
    std::string knobs; // JSON of the "hardware" object's groups
    texsim::Filter filter = texsim::Filter::Trilinear;
    texsim::Wrap wrap_s = texsim::Wrap::Repeat, wrap_t = texsim::Wrap::Repeat;
    int tex_w = 64, tex_h = 32;
    std::string extra; // more binding keys
};

Case make(std::string knobs, texsim::Filter f = texsim::Filter::Trilinear,
          texsim::Wrap s = texsim::Wrap::Repeat, texsim::Wrap t = texsim::Wrap::Repeat, int w = 64,
          int h = 32, std::string extra = "") {
    return Case{std::move(knobs), f, s, t, w, h, std::move(extra)};
}

texsim::Scene scene_for(const TempDir& dir, const Case& c, TestRng& rng) {
    std::ostringstream s;
    s << R"({"camera": {"position": [0, 1, 0], "look_at": [0, 0.8, 10], "up": [0, 1, 0],
                        "fov_y_deg": 70, "resolution": [96, 64]},
             "textures": {"noise": {"type": "image", "file": ")"
      << write_noise(dir, c.tex_w, c.tex_h, rng) << R"("}},
             "objects": [{"type": "plane", "origin": [0, 0, 0], "u_axis": [3, 0, 0.5],
                          "v_axis": [-0.25, 0, 2],
                          "texture": {"ref": "noise", "filter": ")"
      << texsim::to_string(c.filter) << R"(", "wrap": [")" << texsim::to_string(c.wrap_s)
      << R"(", ")" << texsim::to_string(c.wrap_t) << R"("], "border_color": [9, 200, 33, 140])"
      << c.extra << R"(}}],
             "hardware": {)"
      << c.knobs << "}}";
    return texsim::load_scene(dir.write("scene.json", s.str()));
}

// Numerators of one pixel: the plane's own (so the coordinates are the scene's), scaled or
// replaced now and then to reach the horizon (tiny W), behind the eye (W ≤ 0), saturated u, v
// and the coarsest levels.
texsim::PerspectiveNumerators numerators(const texsim::PerspectiveSetup& s, TestRng& rng, int w,
                                         int h, int coef_bits) {
    texsim::PerspectiveNumerators n =
        texsim::PerspectiveUnit::evaluate(s, rng.below(w), rng.below(h));
    const std::int64_t limit = std::int64_t(1) << (coef_bits - 2);
    const auto random_value = [&] {
        return std::int64_t(rng.gen() % std::uint64_t(2 * limit)) - limit;
    };
    switch (rng.below(8)) {
    case 0: // the horizon: W tiny, u, v large or saturated
        n.n[2] = std::int64_t(rng.below(1 << 12)) - 16;
        break;
    case 1: // anything in range
        for (std::int64_t& v : n.n) v = random_value();
        break;
    case 2: // W small: coarse levels and clamped λ
        n.n[2] >>= rng.below(24);
        break;
    default:
        break;
    }
    return n;
}

// The units in sequence, as Pipeline::evaluate runs them.
struct Units {
    explicit Units(const texsim::HardwareConfig& cfg)
        : persp(cfg), lod(cfg), address(cfg), trilinear(cfg) {}
    texsim::PerspectiveUnit persp;
    texsim::LodUnit lod;
    texsim::AddressUnit address;
    texsim::TrilinearUnit trilinear;
};

// How often a case reached the horizon, saturation and the two-level blend.
struct Coverage {
    std::size_t behind = 0, saturated = 0, two_levels = 0, samples = 0;
    void add(const Coverage& o) {
        behind += o.behind;
        saturated += o.saturated;
        two_levels += o.two_levels;
        samples += o.samples;
    }
    // The cases of a test, together, reach what they are for.
    void check() const {
        CHECK(behind > samples / 100);
        CHECK(saturated > samples / 100);
        CHECK(two_levels > samples / 20);
    }
};

// A pixel's lookup through the units, as Pipeline::evaluate runs them.
texsim::FastSample unit_sample(const Units& units, const texsim::BoundTexture& t,
                               const texsim::PerspectiveNumerators& n, int x, int y,
                               texsim::PerspectiveOut& po, texsim::AddressOut& ao) {
    po = units.persp.divide(t.persp, n);
    const texsim::LodOut lo = units.lod.compute(t.lod, {po.w_mant, po.w_exp, x, y});
    ao = units.address.compute(t.address, po.u, po.v, lo);
    const texsim::TrilinearOut tri =
        t.filter(units.trilinear, *t.image, t.binding.border, ao, lo.gamma);
    texsim::FastSample s;
    s.color = tri.color;
    s.t_unrounded = std::uint16_t(tri.unrounded[3].raw());
    s.lambda = std::int32_t(lo.lambda.raw());
    const auto footprint = [](const texsim::LevelAddress& a) {
        texsim::FastFootprint f;
        f.level = a.level;
        f.i = a.i;
        f.j = a.j;
        f.alpha = std::uint8_t(a.alpha.raw());
        f.beta = std::uint8_t(a.beta.raw());
        f.addr = a.addr;
        return f;
    };
    s.fine = footprint(ao.fine);
    if (t.binding.filter == texsim::Filter::Trilinear) s.coarse = footprint(ao.coarse);
    s.two_levels = ao.two_levels;
    return s;
}

bool same_footprint(const texsim::FastFootprint& a, const texsim::FastFootprint& b) {
    return a.level == b.level && a.i == b.i && a.j == b.j && a.alpha == b.alpha &&
           a.beta == b.beta && a.addr == b.addr;
}

bool same_sample(const texsim::FastSample& a, const texsim::FastSample& b) {
    return a.color == b.color && a.t_unrounded == b.t_unrounded && a.lambda == b.lambda &&
           same_footprint(a.fine, b.fine) && same_footprint(a.coarse, b.coarse) &&
           a.two_levels == b.two_levels;
}

// Random lookups of a case through the units on the CPU's best target (the expectation), then
// on every target this CPU and binary have, the portable one included: the units again, and the
// fast path's single lookups, colour batches (arrays and forward differences) and footprint
// batches, each lookup compared in every field.
Coverage check_case(const Case& c, int samples) {
    TempDir dir;
    TestRng rng;
    const texsim::Scene scene = scene_for(dir, c, rng);
    const texsim::Pipeline p(scene, texsim::PipelineOptions{false});
    const texsim::BoundTexture& t = *p.planes()[0].texture;
    const texsim::HardwareConfig& cfg = scene.hardware;
    const Units units(cfg);
    const texsim::FastSampler& fast = *t.fast;
    INFO("knobs {" << c.knobs << "} filter " << std::string(texsim::to_string(c.filter)) << " wrap "
                   << std::string(texsim::to_string(c.wrap_s)) << "/"
                   << std::string(texsim::to_string(c.wrap_t)) << " " << c.tex_w << "x" << c.tex_h
                   << c.extra);
    const int w = scene.camera.width, h = scene.camera.height, coef = int(cfg.persp_coef_bits);
    std::size_t behind = 0, saturated = 0, two_levels = 0;
    std::vector<texsim::PerspectiveNumerators> n;
    std::vector<int> xs;
    std::vector<texsim::FastSample> expect;
    const int y = rng.below(h);
    texsim::force_simd_target("");
    for (int k = 0; k < samples; ++k) {
        n.push_back(numerators(t.persp, rng, w, h, coef));
        xs.push_back(rng.below(w));
        texsim::PerspectiveOut po;
        texsim::AddressOut ao;
        expect.push_back(unit_sample(units, t, n.back(), xs.back(), y, po, ao));
        behind += po.valid() ? 0 : 1;
        saturated += po.flags & (texsim::kSaturatedU | texsim::kSaturatedV) ? 1 : 0;
        two_levels += ao.two_levels ? 1 : 0;
    }
    constexpr int kBatch = texsim::FastSampler::kBatch;
    for (const std::string& target : texsim::simd_targets()) {
        texsim::force_simd_target(target);
        INFO("SIMD target " << target);
        std::size_t units_differ = 0, single_differ = 0, batch_differ = 0, footprint_differ = 0;
        for (int k = 0; k < samples; ++k) {
            texsim::PerspectiveOut po;
            texsim::AddressOut ao;
            const texsim::FastSample& e = expect[std::size_t(k)];
            units_differ +=
                same_sample(unit_sample(units, t, n[std::size_t(k)], xs[std::size_t(k)], y, po, ao),
                            e)
                    ? 0
                    : 1;
            const bool same = same_sample(fast.sample(n[std::size_t(k)], xs[std::size_t(k)], y), e);
            if (!same && single_differ < 3) {
                const texsim::FastSample g = fast.sample(n[std::size_t(k)], xs[std::size_t(k)], y);
                const auto show = [](const texsim::FastSample& q) {
                    std::ostringstream o;
                    o << "colour " << int(q.color[0]) << "," << int(q.color[1]) << ","
                      << int(q.color[2]) << "," << int(q.color[3]) << " T " << q.t_unrounded
                      << " lambda " << q.lambda << " fine L" << int(q.fine.level) << " i "
                      << q.fine.i[0] << "," << q.fine.i[1] << " j " << q.fine.j[0] << ","
                      << q.fine.j[1] << " a " << int(q.fine.alpha) << " b " << int(q.fine.beta)
                      << " coarse L" << int(q.coarse.level) << " two " << q.two_levels;
                    return o.str();
                };
                MESSAGE("pixel " << xs[std::size_t(k)] << " N " << n[std::size_t(k)].n[0] << " "
                                 << n[std::size_t(k)].n[1] << " " << n[std::size_t(k)].n[2]
                                 << "\n  units " << show(e) << "\n  fast  " << show(g));
            }
            single_differ += same ? 0 : 1;
        }
        for (int first = 0; first < samples; first += kBatch) {
            const int m = std::min(kBatch, samples - first);
            const std::size_t f = std::size_t(first);
            std::vector<std::int64_t> u(static_cast<std::size_t>(m)), v(u), wv(u);
            for (std::size_t i = 0; i < std::size_t(m); ++i) {
                u[i] = n[f + i].n[0];
                v[i] = n[f + i].n[1];
                wv[i] = n[f + i].n[2];
            }
            texsim::FastSampler::Numerators arrays;
            arrays.u = u.data();
            arrays.v = v.data();
            arrays.w = wv.data();
            std::vector<texsim::Rgba8> colour(static_cast<std::size_t>(m));
            std::vector<std::uint16_t> tu(static_cast<std::size_t>(m));
            std::vector<std::int32_t> lambda(static_cast<std::size_t>(m));
            fast.colour_batch(arrays, xs.data() + f, y, m,
                              {colour.data(), tu.data(), lambda.data()});
            for (std::size_t i = 0; i < std::size_t(m); ++i)
                batch_differ += colour[i] == expect[f + i].color &&
                                        tu[i] == expect[f + i].t_unrounded &&
                                        lambda[i] == expect[f + i].lambda
                                    ? 0
                                    : 1;
            std::vector<texsim::FastSample> all(static_cast<std::size_t>(m)),
                footprints(static_cast<std::size_t>(m));
            fast.sample_batch(n.data() + f, xs.data() + f, y, m, all.data());
            fast.sample_batch(n.data() + f, xs.data() + f, y, m, footprints.data(),
                              texsim::FastSampler::Outputs::Footprints);
            for (std::size_t i = 0; i < std::size_t(m); ++i) {
                const texsim::FastSample &e = expect[f + i], &g = footprints[i];
                batch_differ += same_sample(all[i], e) ? 0 : 1;
                footprint_differ += g.lambda == e.lambda && same_footprint(g.fine, e.fine) &&
                                            same_footprint(g.coarse, e.coarse) &&
                                            g.two_levels == e.two_levels
                                        ? 0
                                        : 1;
            }
        }
        // Forward differences: the plane's own numerators along a scanline from a random start.
        const int x0 = rng.below(w);
        const int span = std::min(kBatch, w - x0);
        texsim::FastSampler::Numerators affine;
        affine.affine = true;
        const texsim::PerspectiveNumerators start =
            texsim::PerspectiveUnit::evaluate(t.persp, x0, y);
        affine.start = start.n;
        affine.step = t.persp.a;
        std::vector<int> cols(static_cast<std::size_t>(span));
        for (int i = 0; i < span; ++i) cols[std::size_t(i)] = x0 + i;
        std::vector<texsim::Rgba8> colour(static_cast<std::size_t>(span));
        fast.colour_batch(affine, cols.data(), y, span, {colour.data()});
        texsim::PerspectiveNumerators step = start;
        for (int i = 0; i < span; ++i, texsim::PerspectiveUnit::step_x(t.persp, step)) {
            texsim::PerspectiveOut po;
            texsim::AddressOut ao;
            batch_differ +=
                colour[std::size_t(i)] == unit_sample(units, t, step, x0 + i, y, po, ao).color ? 0
                                                                                               : 1;
        }
        CHECK(units_differ == 0);
        CHECK(single_differ == 0);
        CHECK(batch_differ == 0);
        CHECK(footprint_differ == 0);
    }
    texsim::force_simd_target("");
    return {behind, saturated, two_levels, std::size_t(samples)};
}

} // namespace

TEST_CASE("fast sampler: every knob of the datapath, bit for bit against the units") {
    const std::vector<std::string> knobs = {
        "",
        R"("persp": {"recip_frac_bits": 16, "newton_steps": 1})",
        R"("persp": {"recip_frac_bits": 40, "newton_steps": 4, "seed_index_bits": 12, "seed_bits": 24})",
        R"("persp": {"newton_steps": 0, "seed_index_bits": 3, "seed_bits": 4, "uv_frac_bits": 3})",
        R"("persp": {"coef_bits": 48}, "lod": {"log2_table_bits": 10, "log2_frac_bits": 16})",
        R"("persp": {"coef_bits": 12, "recip_frac_bits": 8})",
        R"("lod": {"log2_table_bits": 1, "log2_interpolate": 0, "log2_frac_bits": 4, "lambda_frac_bits": 1})",
        R"("lod": {"footprint": "vulkan", "lambda_frac_bits": 5}, "address": {"subtexel_bits": 1})",
        R"("lod": {"distance": "exact"})",
        R"("address": {"subtexel_bits": 4}, "trilinear": {"guard_bits": 0})",
        R"("trilinear": {"guard_bits": 8})",
    };
    Coverage all;
    for (const std::string& k : knobs) all.add(check_case(make(k), 3000));
    all.check();
}

TEST_CASE("fast sampler: every filter and wrap mode, square, oblong and odd sizes") {
    using texsim::Filter;
    using texsim::Wrap;
    Coverage all;
    for (Filter f : {Filter::Nearest, Filter::Bilinear, Filter::Trilinear})
        for (Wrap w : {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge, Wrap::ClampToBorder})
            all.add(check_case(make("", f, w, Wrap::ClampToBorder == w ? Wrap::Repeat : w), 1500));
    all.add(check_case(make("", Filter::Trilinear, Wrap::Repeat, Wrap::ClampToEdge, 48, 20), 2000));
    all.add(check_case(make("", Filter::Trilinear, Wrap::Repeat, Wrap::Repeat, 1, 128), 2000));
    all.add(
        check_case(make("", Filter::Bilinear, Wrap::MirroredRepeat, Wrap::Repeat, 37, 19), 2000));
    all.add(
        check_case(make("", Filter::Trilinear, Wrap::Repeat, Wrap::MirroredRepeat, 192, 32), 2000));
    all.add(check_case(make("", Filter::Trilinear, Wrap::ClampToBorder, Wrap::ClampToBorder, 256,
                            256, R"(, "lod_bias": 1.5, "min_lod": 0.25, "max_lod": 3.5)"),
                       2000));
    all.check();
}

TEST_CASE("SIMD targets: the portable one and the CPU's own are run, and can be forced") {
    const std::vector<std::string> targets = texsim::simd_targets();
    REQUIRE(!targets.empty());
    CHECK(targets.back() == "EMU128"); // the portable target is always there, and last
    for (const std::string& t : targets) {
        texsim::force_simd_target(t);
        CHECK(texsim::simd_target() == t);
    }
    texsim::force_simd_target("");
    CHECK(texsim::simd_target() == targets.front());
    CHECK_THROWS_AS(texsim::force_simd_target("no-such-target"), texsim::InputError);
    CHECK(texsim::simd_target() == targets.front());
}

TEST_CASE("fast path: full-size frames of the planar scenes equal evaluate()") {
    // The regression scenes are 64×48; a full frame reaches more levels, more wrap-arounds and
    // more batch layouts (rows part background, part plane).
    for (const char* rel :
         {"scenes/plane_checker.json", "scenes/plane_mips.json", "scenes/plane_contour.json"}) {
        const texsim::Scene scene = texsim::load_scene(source_path(rel));
        const texsim::Pipeline p(scene, texsim::PipelineOptions{false});
        const int w = scene.camera.width;
        std::vector<texsim::Rgba8> span(static_cast<std::size_t>(w));
        std::size_t differ = 0, textured = 0;
        for (int y = 0; y < scene.camera.height; ++y) {
            p.shade_span(0, y, w, span.data());
            std::vector<texsim::PerspectiveNumerators> rows = p.start_row(0, y);
            for (int x = 0; x < w; ++x, p.step_row(rows)) {
                const texsim::PixelResult px = p.evaluate(x, y, rows);
                differ += span[std::size_t(x)] == px.color ? 0 : 1;
                textured += px.texture || px.contour ? 1 : 0;
            }
        }
        INFO(rel);
        CHECK(textured > std::size_t(w) * std::size_t(scene.camera.height) / 4);
        CHECK(differ == 0);
    }
}

TEST_CASE("fast path: a span's lookups equal each pixel's, footprints and all") {
    // Outputs::All against every field of the per-pixel lookups; Outputs::Footprints (the
    // timing model's source) against λ, the footprints and two_levels.
    using Outputs = texsim::FastSampler::Outputs;
    for (const std::string& rel : texsim::testing::planar_regression_scenes()) {
        const texsim::Scene scene = texsim::load_scene(source_path(rel));
        const texsim::Pipeline p(scene, texsim::PipelineOptions{false});
        const int w = scene.camera.width;
        std::vector<texsim::PixelLookups> span(static_cast<std::size_t>(w)), footprints(span);
        std::size_t differ = 0, differ_footprints = 0, looked = 0;
        const auto same_footprints = [](const texsim::FastSample& a, const texsim::FastSample& b) {
            return a.lambda == b.lambda && a.fine.level == b.fine.level && a.fine.i == b.fine.i &&
                   a.fine.j == b.fine.j && a.two_levels == b.two_levels &&
                   (!a.two_levels || (a.coarse.level == b.coarse.level &&
                                      a.coarse.i == b.coarse.i && a.coarse.j == b.coarse.j));
        };
        for (int y = 0; y < scene.camera.height; ++y) {
            const int x0 = y % 5; // spans that start mid-row
            REQUIRE(p.lookups_span(x0, y, w - x0, span.data()));
            REQUIRE(p.lookups_span(x0, y, w - x0, footprints.data(), Outputs::Footprints));
            std::vector<texsim::PerspectiveNumerators> rows = p.start_row(x0, y);
            for (int x = x0; x < w; ++x, p.step_row(rows)) {
                texsim::PixelLookups one;
                REQUIRE(p.lookups(x, y, rows, one));
                const texsim::PixelLookups& s = span[std::size_t(x - x0)];
                const texsim::PixelLookups& f = footprints[std::size_t(x - x0)];
                bool same = s.object == one.object && s.count == one.count;
                bool same_f = f.object == one.object && f.count == one.count;
                for (int k = 0; same && k < one.count; ++k) {
                    const texsim::FastSample &a = s.sample[std::size_t(k)],
                                             &b = one.sample[std::size_t(k)];
                    same = s.chain[std::size_t(k)] == one.chain[std::size_t(k)] &&
                           a.color == b.color && a.t_unrounded == b.t_unrounded &&
                           same_footprints(a, b) && a.coarse.i == b.coarse.i &&
                           a.coarse.j == b.coarse.j && a.coarse.level == b.coarse.level;
                }
                for (int k = 0; same_f && k < one.count; ++k)
                    same_f = f.chain[std::size_t(k)] == one.chain[std::size_t(k)] &&
                             same_footprints(f.sample[std::size_t(k)], one.sample[std::size_t(k)]);
                differ += same ? 0 : 1;
                differ_footprints += same_f ? 0 : 1;
                looked += std::size_t(one.count);
            }
        }
        INFO(rel);
        CHECK(looked > 0);
        CHECK(differ == 0);
        CHECK(differ_footprints == 0);
    }
}
