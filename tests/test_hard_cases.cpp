// The hard-case catalogue (issue 6, SPEC §1: hard cases stay numerically stable). One TEST_CASE
// per case; the comment above each states the expected behaviour, docs/hard_cases.md has the
// same catalogue as a table (case, behaviour, flags, bounds, test name).
//
// Cases run through the real pipeline where possible: each scene is built here as JSON, loaded
// by the strict loader and rendered in-process with Pipeline and run_frame, and every pixel is
// held to the invariants of check_frame() (documented flags, outputs within their formats'
// bounds, stage-local errors within the SPEC §7 targets, finite goldens). Exact boundary values
// go through the stage units directly. Expectations are derived independently in each test:
// integer floor division and modular arithmetic for indices, closed forms for colours.
//
// Properties that the stage suites already test thoroughly are referenced, not repeated:
//   test_perspective.cpp "hard cases: behind the eye gives zeros and kBehindEye, the horizon
//     saturates, never wraps"; test_address.cpp "texel centres, texel boundaries and the
//     extremes of s16.8", "wrap modes on indices far beyond s16.8 (periodicity)";
//   test_contour.cpp "contour: saturation at lambda = -16, never wrapped", "contour: continuity
//     at lambda = 0"; test_trilinear.cpp "a constant texture gives exactly that constant, every
//     weight and guard-bit setting".
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"

using namespace texsim;
using texsim::testing::run_cli;
using texsim::testing::TempDir;

namespace {

constexpr double kUvLsb = 1.0 / 256;     // s16.8
constexpr double kLambdaLsb = 1.0 / 256; // s5.8
constexpr Wrap kWraps[] = {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge,
                           Wrap::ClampToBorder};

// ---------------------------------------------------------------------------------------------
// Scenes as JSON, rendered in-process.

std::string num(double v) {
    std::ostringstream s;
    s.precision(17);
    s << v;
    return s.str();
}
std::string vec(double x, double y, double z) {
    return "[" + num(x) + ", " + num(y) + ", " + num(z) + "]";
}

struct SceneText {
    std::string camera;
    std::string textures = "{}";
    std::string objects = "[]";
    std::string tail; // further top-level members, each with a leading comma
    std::string json() const {
        return "{\"camera\": " + camera + ", \"textures\": " + textures +
               ", \"objects\": " + objects + ", \"background\": [1, 2, 3, 4]" + tail + "}";
    }
};

std::string camera(glm::dvec3 pos, glm::dvec3 at, double fov, int w, int h,
                   const std::string& up = "") {
    return "{\"position\": " + vec(pos.x, pos.y, pos.z) +
           ", \"look_at\": " + vec(at.x, at.y, at.z) + ", \"fov_y_deg\": " + num(fov) +
           ", \"resolution\": [" + std::to_string(w) + ", " + std::to_string(h) + "]" +
           (up.empty() ? "" : ", \"up\": " + up) + "}";
}

std::string plane(glm::dvec3 o, glm::dvec3 u, glm::dvec3 v, const std::string& rest) {
    return "{\"type\": \"plane\", \"origin\": " + vec(o.x, o.y, o.z) +
           ", \"u_axis\": " + vec(u.x, u.y, u.z) + ", \"v_axis\": " + vec(v.x, v.y, v.z) +
           (rest.empty() ? "" : ", " + rest) + "}";
}

class CollectSink : public FrameSink {
public:
    void pixel(const PixelResult& px) override { pixels.push_back(px); }
    std::vector<PixelResult> pixels;
};

struct Frame {
    Scene scene;
    std::unique_ptr<Pipeline> pipeline;
    std::vector<PixelResult> pixels;
    int width = 0, height = 0;
    const PixelResult& at(int x, int y) const {
        return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    }
};

Frame render(const SceneText& st) {
    TempDir dir;
    const std::string path = dir.write("scene.json", st.json());
    Frame f;
    f.scene = load_scene(path);
    f.pipeline = std::make_unique<Pipeline>(f.scene);
    CollectSink sink;
    run_frame(*f.pipeline, {&sink}, nullptr);
    f.pixels = std::move(sink.pixels);
    f.width = f.scene.camera.width;
    f.height = f.scene.camera.height;
    REQUIRE(f.pixels.size() == std::size_t(f.width) * std::size_t(f.height));
    return f;
}

// ---------------------------------------------------------------------------------------------
// The invariants every pixel of every hard-case frame must hold.

struct Violations {
    long n = 0;
    std::string first;
    void add(bool bad, const PixelResult& px, const char* what) {
        if (!bad) return;
        if (n++ == 0)
            first = std::string(what) + " at pixel (" + std::to_string(px.x) + ", " +
                    std::to_string(px.y) + ")";
    }
};

void check_level(Violations& v, const PixelResult& px, const BoundTexture& t,
                 const LevelAddress& a) {
    const auto& sz = t.address.level_size[a.level];
    const bool border_s = t.binding.wrap_s == Wrap::ClampToBorder;
    const bool border_t = t.binding.wrap_t == Wrap::ClampToBorder;
    for (int k = 0; k < 2; ++k) {
        const int i = a.i[std::size_t(k)], j = a.j[std::size_t(k)];
        v.add(!((i >= 0 && i < sz[0]) || (border_s && i == -1)), px, "texel index i outside");
        v.add(!((j >= 0 && j < sz[1]) || (border_t && j == -1)), px, "texel index j outside");
    }
    for (int k = 0; k < 4; ++k) {
        const bool border = a.i[std::size_t(k & 1)] < 0 || a.j[std::size_t(k >> 1)] < 0;
        v.add(bool(a.border_mask >> k & 1) != border, px, "border mask");
        v.add(!border && a.addr[std::size_t(k)] >= t.address.image_bytes, px, "texel address");
    }
}

void check_sample(Violations& v, const PixelResult& px, const BoundTexture& t,
                  const SampleResult& s) {
    const LodOut& l = s.lod;
    const TextureBinding& b = t.binding;
    // λ inside the binding's clamps, the levels inside the chain, γ a proper weight.
    v.add(l.lambda < Lambda::from_double(b.min_lod) || l.lambda > Lambda::from_double(b.max_lod),
          px, "lambda outside [min_lod, max_lod]");
    v.add(l.fine >= t.lod.levels || l.coarse >= t.lod.levels, px, "level beyond the chain");
    v.add(l.coarse != l.fine && l.coarse != l.fine + 1, px, "coarse not fine or fine + 1");
    v.add(bool(l.flags & kMagnified) != (l.lambda.raw() < 0), px, "kMagnified flag");
    v.add((l.lambda.raw() < 0) && (l.fine != 0 || l.gamma.raw() != 0), px,
          "magnified: not level 0 with gamma 0");
    v.add(l.flags & kNoW, px, "kNoW on a visible pixel");
    v.add(l.lambda.raw() > std::int64_t(t.lod.levels - 1) * 256 && !(l.flags & kClampedHigh), px,
          "lambda beyond the last level without kClampedHigh");
    v.add(l.fine == l.coarse && l.gamma.raw() != 0, px, "gamma without a second level");
    v.add(std::fabs(l.lambda.to_double() - s.lambda_local) > kLambdaLsb, px,
          "lambda beyond 1 LSB of the stage-local golden");
    v.add(!std::isfinite(s.lambda_e2e), px, "end-to-end lambda not finite");
    // Addresses inside the levels, colour between the texels used, within 1 LSB locally.
    check_level(v, px, t, s.addr.fine);
    if (s.addr.two_levels) check_level(v, px, t, s.addr.coarse);
    const Quad fine = fetch_quad(*t.image, s.addr.fine, b.border);
    Quad both[2] = {fine, s.addr.two_levels ? fetch_quad(*t.image, s.addr.coarse, b.border) : fine};
    const int nq = b.filter == Filter::Nearest ? 1 : 4;
    for (std::size_t k = 0; k < 4; ++k) {
        bool ok = false;
        // Between min and max over both levels' texels.
        int lo = 255, hi = 0;
        for (const Quad& q : both)
            for (int i = 0; i < nq; ++i)
                lo = std::min<int>(lo, q[std::size_t(i)][k]),
                hi = std::max<int>(hi, q[std::size_t(i)][k]);
        ok = s.tri.color[k] >= lo && s.tri.color[k] <= hi;
        v.add(!ok, px, "colour outside the texels used");
        v.add(std::fabs(s.tri.color[k] - s.color_local[k]) > 1.0, px,
              "colour beyond 1 LSB of the stage-local golden");
        v.add(!(s.color_e2e[k] >= 0 && s.color_e2e[k] <= 255), px,
              "end-to-end colour not finite or outside 0 … 255");
    }
}

// Returns the number of violations (and names the first); counts in `stats` if given.
struct FrameStats {
    long background = 0, visible = 0, saturated = 0, magnified = 0, clamped_high = 0;
};

Violations check_frame(const Frame& f, FrameStats* stats = nullptr) {
    Violations v;
    FrameStats st;
    for (const PixelResult& px : f.pixels) {
        if (px.object < 0) {
            ++st.background;
            v.add(px.color != f.scene.background, px, "background pixel not the background");
            v.add(px.texture.has_value() || px.contour.has_value(), px, "background sampled");
            continue;
        }
        ++st.visible;
        const PlaneSetup& plane = f.pipeline->planes()[std::size_t(px.object)];
        const PerspectiveOut& p = px.persp;
        v.add(!p.valid(), px, "visible pixel behind the eye");
        v.add(!(p.w_mant.to_double() >= 0.5 && p.w_mant.to_double() < 1), px, "W not normalised");
        // Saturation: clamped to the end of s16.8 with the golden's sign, never wrapped; else
        // within 1 LSB of the stage-local golden.
        const TexCoord* c[2] = {&p.u, &p.v};
        const double g[2] = {px.persp_local.u, px.persp_local.v};
        const std::uint8_t flag[2] = {kSaturatedU, kSaturatedV};
        for (int k = 0; k < 2; ++k) {
            if (p.flags & flag[k]) {
                v.add(*c[k] != (g[k] > 0 ? TexCoord::highest() : TexCoord::lowest()), px,
                      "saturated coordinate not clamped with the golden's sign");
                v.add(std::fabs(g[k]) <= 32767.99, px, "saturated but the golden is in range");
            } else {
                v.add(std::fabs(c[k]->to_double() - g[k]) > kUvLsb, px,
                      "u/v beyond 1 LSB of the stage-local golden");
            }
        }
        if (p.flags & (kSaturatedU | kSaturatedV)) ++st.saturated;
        if (px.texture) {
            check_sample(v, px, *plane.texture, *px.texture);
            if (px.texture->lod.flags & kMagnified) ++st.magnified;
            if (px.texture->lod.flags & kClampedHigh) ++st.clamped_high;
        }
        if (px.contour) {
            const ContourResult& cr = *px.contour;
            check_sample(v, px, *plane.shape, cr.shape);
            if (cr.shape.lod.flags & kMagnified) ++st.magnified;
            v.add(!(cr.out.t.to_double() >= 0 && cr.out.t.to_double() <= 1), px, "T outside [0,1]");
            v.add(std::fabs(cr.out.t.to_double() - cr.t_local) >
                      std::ldexp(1.0, -int(f.scene.hardware.contour_frac_bits)),
                  px, "T beyond 1 LSB of the stage-local golden");
            v.add(!std::isfinite(cr.t_e2e), px, "end-to-end T not finite");
        }
        for (std::size_t k = 0; k < 4; ++k)
            v.add(!(px.color_e2e[k] >= 0 && px.color_e2e[k] <= 255), px,
                  "final end-to-end colour not finite or outside 0 … 255");
    }
    if (stats) *stats = st;
    return v;
}

#define CHECK_FRAME(frame, stats)                                                                  \
    do {                                                                                           \
        const Violations v_ = check_frame(frame, stats);                                           \
        INFO("first violation: " << v_.first);                                                     \
        CHECK(v_.n == 0);                                                                          \
    } while (0)

// The stage units at the defaults.
const HardwareConfig kDefaults{};

TexCoord coord(std::int64_t raw) {
    return TexCoord::from_raw(raw);
}

using texsim::testing::expect_wrap;
using texsim::testing::floor_div;

AddressSetup address_setup(int w, int h, Wrap ws, Wrap wt, Filter f = Filter::Bilinear) {
    TextureBinding b;
    b.wrap_s = ws;
    b.wrap_t = wt;
    b.filter = f;
    MipLevel l0;
    l0.width = w;
    l0.height = h;
    l0.texels.assign(std::size_t(w) * std::size_t(h), Rgba8{0, 0, 0, 0});
    return make_address_setup(build_mip_chain("t", l0), b, Layout::MipPair);
}

// Camera of the floor scenes: looking along +z.
const glm::dvec3 kEye{0, 1, 0};

} // namespace

// =============================================================================================
// The horizon, W → 0+. A floor seen from 1 unit above with a dense texture (6400 texels per
// unit), the camera looking horizontally: rows above the horizon are background (W ≤ 0,
// kBehindEye), rows just below it have W → 0+: u and v saturate to the end of s16.8 with
// kSaturatedU / kSaturatedV and the sign of the true quotient (never wrapped), λ clamps at
// max_lod with kClampedHigh and selects the last level, and λ never increases from the
// horizon toward the eye (down every column). Every pixel holds the check_frame() invariants.
TEST_CASE("hard: the horizon, W -> 0+: u, v saturate with flags, lambda clamps high, no wrap") {
    SceneText st;
    st.camera = camera(kEye, {0, 1, 10}, 60, 64, 48);
    st.textures = R"({"t": {"type": "checker", "size": [64, 64], "squares": 4}})";
    st.objects = "[" +
                 plane({0, 0, 0}, {0.01, 0, 0}, {0, 0, 0.01},
                       R"("texture": {"ref": "t", "wrap": "repeat"})") +
                 "]";
    const Frame f = render(st);
    FrameStats s;
    CHECK_FRAME(f, &s);
    // Rows 0 … 23 look above the horizon (Ys > 0): background. Rows 24 … 47 see the floor.
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 64; ++x) CHECK((f.at(x, y).object < 0) == (y < 24));
    // Row 24 (Ys = −1/2): W of order 1/(2·f) of the near rows: all saturated, λ at max_lod.
    for (int x = 0; x < 64; ++x) {
        const PixelResult& px = f.at(x, 24);
        CHECK((px.persp.flags & kSaturatedV));
        CHECK(px.persp.v == TexCoord::highest()); // v grows with the distance: +, not wrapped
        CHECK((px.texture->lod.flags & kClampedHigh));
        CHECK(px.texture->lod.lambda == Lambda::highest()); // max_lod 15.996 = the end of s5.8
        CHECK(px.texture->lod.fine == 6);                   // 64×64: levels 0 … 6
        CHECK(px.texture->lod.coarse == 6);
        CHECK(px.texture->lod.gamma.raw() == 0);
    }
    // Toward the eye λ never increases (W grows linearly down a column: exact integers).
    for (int x = 0; x < 64; x += 7)
        for (int y = 25; y < 48; ++y)
            CHECK(f.at(x, y).texture->lod.lambda <= f.at(x, y - 1).texture->lod.lambda);
    CHECK(s.saturated >= 64);
    CHECK(s.clamped_high >= 64);
}

// The horizon exactly through a row of pixel centres (odd height, camera level), and a rolled
// camera whose horizon crosses the frame at a slant: there the exact W is 0 or tiny and the
// quantised W a few LSBs either side of it. Either a pixel is behind the eye (fixed W ≤ 0)
// and shows the background, or it is valid with W of a few LSBs: u, v saturated with flags, λ
// at max_lod (on the level horizon row). The golden chain, whose exact W may say "no hit"
// where the fixed W is positive, must still give finite values (no NaN level index: it takes
// the horizon limit λ = +∞). With persp.coef_bits = 12 the quantised and the exact W disagree
// in sign near the horizon, which the test requires to happen.
TEST_CASE("hard: the horizon through pixel centres, fixed and exact W disagree in sign") {
    long disagree12 = 0;
    for (const char* up : {"[0, 1, 0]", "[0.21, 1, 0]", "[-0.37, 1, 0.1]"})
        for (int coef_bits : {32, 12}) {
            const std::string up_text = up;
            CAPTURE(up_text);
            CAPTURE(coef_bits);
            const bool level = up_text == "[0, 1, 0]";
            SceneText st;
            st.camera = camera(kEye, {0, level ? 1 : 0.93, 10}, 60, 65, 49, up);
            st.textures = R"({"t": {"type": "checker", "size": [64, 64], "squares": 4}})";
            st.objects = "[" +
                         plane({-3, 0, 0.5}, {0.3, 0, 0}, {0.05, 0, 0.3},
                               R"("texture": {"ref": "t", "wrap": "mirrored_repeat"})") +
                         "]";
            st.tail =
                R"(, "hardware": {"persp": {"coef_bits": )" + std::to_string(coef_bits) + "}}";
            const Frame f = render(st);
            FrameStats s;
            CHECK_FRAME(f, &s);
            long disagree = 0;
            for (const PixelResult& px : f.pixels) {
                if (px.object < 0) continue;
                if (px.persp_e2e.behind) ++disagree;
                CHECK(std::isfinite(px.texture->lambda_e2e));
            }
            if (level) {
                for (int x = 0; x < 65; ++x) {
                    const PixelResult& px = f.at(x, 24); // Ys = 0: the horizon row
                    if (px.object < 0) continue;
                    CHECK((px.persp.flags & (kSaturatedU | kSaturatedV)));
                    CHECK(px.texture->lod.lambda == Lambda::highest());
                }
                for (int y = 0; y < 24; ++y) CHECK(f.at(32, y).object < 0);
            }
            if (coef_bits == 12) disagree12 += disagree;
        }
    MESSAGE(disagree12 << " visible pixels whose exact W is <= 0 at coef_bits 12");
    CHECK(disagree12 > 0);
}

// Behind the eye, W ≤ 0: a plane entirely behind the camera gives no visible pixel — every
// pixel is the background and nothing is sampled. A plane half behind (the camera inside a
// tilted wall's half-space) keeps only the pixels whose ray meets it in front. At the stage
// level W = 0, −1 and −2^62 give kBehindEye with u = v = W = 0 and the LOD stage answers kNoW
// with λ = 0 (see also test_perspective.cpp "hard cases: behind the eye …").
TEST_CASE("hard: behind the eye, W <= 0: pixel invalid, background, nothing sampled") {
    SceneText st;
    st.camera = camera({0, 0, 0}, {0, 0, 1}, 60, 32, 24);
    st.textures = R"({"t": {"type": "checker", "size": [16, 16]}})";
    st.objects =
        "[" + plane({-1, -1, -2}, {2, 0, 0}, {0, 2, 0}, R"("texture": {"ref": "t"})") + "]";
    Frame f = render(st);
    FrameStats s;
    CHECK_FRAME(f, &s);
    CHECK(s.background == 32 * 24);
    // A floor below the eye extending behind it: the upper half of the image is sky.
    st.objects =
        "[" + plane({-50, -1, -50}, {100, 0, 0}, {0, 0, 100}, R"("texture": {"ref": "t"})") + "]";
    f = render(st);
    CHECK_FRAME(f, &s);
    CHECK(s.background == 32 * 12);
    CHECK(s.visible == 32 * 12);

    const PerspectiveUnit persp(kDefaults);
    const LodUnit lod(kDefaults);
    PerspectiveSetup ps;
    ps.exp = {10, 10, 30};
    for (std::int64_t w : {std::int64_t(0), std::int64_t(-1), -(std::int64_t(1) << 62)}) {
        const PerspectiveOut o = persp.divide(ps, PerspectiveNumerators{{1 << 30, -7, w}});
        CHECK(o.flags == kBehindEye);
        CHECK(o.u.raw() == 0);
        CHECK(o.v.raw() == 0);
        CHECK(o.w_mant.raw() == 0);
        const LodOut l = lod.compute(LodSetup{}, LodIn{o.w_mant, o.w_exp, 0, 0});
        CHECK(l.flags == kNoW);
        CHECK(l.lambda.raw() == 0);
        CHECK(l.fine == 0);
        CHECK(l.gamma.raw() == 0);
    }
}

// A plane through the eye (d = 0), tilted or containing the view direction (seen exactly
// edge-on): it projects to a line and covers no pixel. The setup gives all-zero rows, every
// pixel is kBehindEye and shows what is behind it (here the background, or a second plane), and
// the LOD setup saturates K_plane instead of dividing by d = 0.
TEST_CASE("hard: a plane through the eye and a plane seen exactly edge-on cover no pixel") {
    const std::string tex = R"("texture": {"ref": "t"})";
    for (const auto& axes : {std::pair{glm::dvec3{1, 0, 0}, glm::dvec3{0, 0, 1}},     // edge-on
                             std::pair{glm::dvec3{1, 0.3, 0}, glm::dvec3{0, 0.2, 1}}, // tilted
                             std::pair{glm::dvec3{0, 1, 0}, glm::dvec3{0, 0, 1}}}) {  // vertical
        SceneText st;
        st.camera = camera({0, 0, 0}, {0, 0, 1}, 60, 33, 25);
        st.textures = R"({"t": {"type": "checker", "size": [16, 16]}})";
        // The plane through the eye, and a wall behind it at z = 5.
        st.objects = "[" + plane({0, 0, 0}, axes.first * 10.0, axes.second * 10.0, tex) + ", " +
                     plane({-4, 4, 5}, {8, 0, 0}, {0, -8, 0}, tex) + "]";
        const Frame f = render(st);
        FrameStats s;
        CHECK_FRAME(f, &s);
        long through = 0;
        for (const PixelResult& px : f.pixels) through += px.object == 0;
        CHECK(through == 0);
        const PlaneSetup& p0 = f.pipeline->planes()[0];
        CHECK(p0.persp.a == std::array<std::int64_t, 3>{});
        CHECK(p0.persp.c == std::array<std::int64_t, 3>{});
        CHECK(p0.texture->lod.k_plane == Log2Value::highest());
        CHECK(s.visible > 0); // the wall behind shows through everywhere it is in view
    }
}

// A plane nearly through the eye (the eye 10^-9 above it): every hit is within ~10^-7 of the
// eye, so the visible half of the image sees the texture magnified far beyond λ = −16: λ clamps
// at min_lod −16 with kClampedLow and kMagnified on every visible pixel, level 0, γ = 0; the
// setup's row exponents (W of order 10^9) stay in range, no undefined behaviour.
TEST_CASE("hard: a plane at distance 1e-9 from the eye") {
    SceneText st;
    st.camera = camera({0, 0, 0}, {0, 0.2, 1}, 60, 32, 24);
    st.textures = R"({"t": {"type": "checker", "size": [256, 256]}})";
    st.objects = "[" +
                 plane({-5, -1e-9, -5}, {10, 0, 0}, {0, 0, 10},
                       R"("texture": {"ref": "t", "wrap": "clamp_to_edge"})") +
                 "]";
    const Frame f = render(st);
    FrameStats s;
    CHECK_FRAME(f, &s);
    CHECK(s.visible > 0);
    CHECK(s.magnified == s.visible);
    for (const PixelResult& px : f.pixels) {
        if (px.object < 0) continue;
        CHECK(px.texture->lod.lambda == Lambda::lowest());
        CHECK((px.texture->lod.flags & kClampedLow));
    }
}

// Grazing angles, λ beyond the last level: a floor seen far away at a low angle with a
// MipColors texture (one flat colour per level). Wherever λ ≥ levels − 1 the lookup uses the
// coarsest level only: fine = coarse = last, γ = 0, kClampedHigh, and the colour is exactly
// that level's palette colour. Wherever γ = 0 the colour is exactly the fine level's colour.
TEST_CASE("hard: grazing angles, lambda beyond the last level: coarsest level, gamma 0") {
    SceneText st;
    st.camera = camera(kEye, {0, 0.9, 10}, 40, 64, 48);
    st.textures = R"({"m": {"type": "mip_colors", "size": [32, 32]}})";
    st.objects =
        "[" +
        plane({-10, 0, 0}, {20, 0, 0}, {0, 0, 20}, R"("texture": {"ref": "m", "wrap": "repeat"})") +
        "]";
    const Frame f = render(st);
    FrameStats s;
    CHECK_FRAME(f, &s);
    long beyond = 0;
    for (const PixelResult& px : f.pixels) {
        if (px.object < 0) continue;
        const LodOut& l = px.texture->lod;
        if (l.lambda.raw() >= 5 * 256) { // 32×32: levels 0 … 5
            ++beyond;
            CHECK(l.fine == 5);
            CHECK(l.coarse == 5);
            CHECK(l.gamma.raw() == 0);
            CHECK(px.color == mip_palette()[5]);
            if (l.lambda.raw() > 5 * 256) CHECK((l.flags & kClampedHigh));
        }
        if (l.gamma.raw() == 0) CHECK(px.color == mip_palette()[l.fine]);
    }
    CHECK(beyond > 100);
}

// Extreme magnification, λ ≤ −8 down to −16 (min_lod): a plane 1 unit ahead covered by a
// 4×4 texture, so one texel spans ~10 pixels (λ ≈ −2 before the bias), with lod_bias −6, −10
// and −16 driving λ to ≈ −8, ≈ −12 and the clamp −16. Every pixel samples level 0 only with
// kMagnified and γ = 0; λ never goes below −16 (kClampedLow when the bias pushes it past).
// At the unit level λ = −8, −12, −16 and −24 (clamped) select level 0 with the same flags.
TEST_CASE("hard: extreme magnification, lambda <= -8 down to -16: level 0, flags") {
    for (double bias : {-6.0, -10.0, -16.0}) {
        CAPTURE(bias);
        SceneText st;
        st.camera = camera({0, 0, 0}, {0, 0, 1}, 60, 48, 32);
        st.textures = R"({"t": {"type": "checker", "size": [4, 4], "squares": 2}})";
        st.objects = "[" +
                     plane({-1, 0.6, 1}, {2, 0, 0}, {0, -1.2, 0},
                           R"("texture": {"ref": "t", "wrap": "clamp_to_edge", "lod_bias": )" +
                               num(bias) + "}") +
                     "]";
        const Frame f = render(st);
        FrameStats s;
        CHECK_FRAME(f, &s);
        CHECK(s.visible == 48 * 32);
        CHECK(s.magnified == s.visible);
        for (const PixelResult& px : f.pixels) {
            const LodOut& l = px.texture->lod;
            CHECK(l.lambda.to_double() <= std::max(bias - 2.0, -16.0));
            CHECK(l.lambda >= Lambda::lowest());
            CHECK(l.fine == 0);
            CHECK(l.gamma.raw() == 0);
            if (bias == -16.0) CHECK(l.lambda == Lambda::lowest());
            if (bias == -16.0) CHECK((l.flags & kClampedLow));
        }
    }
    const LodUnit unit(kDefaults);
    LodSetup ls;
    ls.levels = 9;
    ls.min_lod = Lambda::from_double(-16);
    ls.max_lod = Lambda::from_double(15.99609375);
    for (double lam : {-8.0, -12.0, -16.0, -24.0}) {
        // λ = K − 2·log2 W with W = 1 (w_mant 0.5, w_exp 1): K = λ.
        ls.k_plane = Log2Value::from_double(lam);
        const LodOut o = unit.compute(ls, LodIn{WMantissa::from_double(0.5), 1, 0, 0});
        CHECK(o.lambda.to_double() == std::max(lam, -16.0));
        CHECK(o.fine == 0);
        CHECK(o.coarse == 1);
        CHECK(o.gamma.raw() == 0);
        CHECK((o.flags & kMagnified));
        CHECK(bool(o.flags & kClampedLow) == (lam < -16));
    }
}

// Contour with Ps → 0 (λ = −16): the shift-add sharpening saturates: T is exactly 0 or 1
// except where t is exactly 0.5, and the colour is exactly the outside or the inside layer
// (or their blend at 0.5). Rendered with min_lod = max_lod = −16 so that the shape's λ is −16
// everywhere (log2 Ps = λ: contour.rule = paper, the default). With min_lod = max_lod = 0
// (log2 Ps exactly 0) the contour is an ordinary texture:
// T = t exactly (continuity at λ = 0; the unit-level sweep of λ = −1/256 … +1/256 is
// test_contour.cpp "contour: continuity at lambda = 0").
TEST_CASE("hard: contour with Ps -> 0 (lambda = -16) saturates, lambda exactly 0 gives T = t") {
    for (const char* lod : {R"("min_lod": -16, "max_lod": -16)", R"("min_lod": 0, "max_lod": 0)"}) {
        const std::string lod_text = lod;
        CAPTURE(lod_text);
        const bool ps_zero = std::string(lod).find("-16") != std::string::npos;
        SceneText st;
        st.camera = camera({0, 0, 0}, {0, 0, 1}, 50, 64, 24);
        st.textures = R"({"g": {"type": "contour_glyphs", "size": [96, 32], "text": "A0o"}})";
        st.objects =
            "[" +
            plane({-1.2, 0.4, 1.5}, {2.4, 0, 0}, {0, -0.8, 0},
                  std::string(R"("contour": {"shape": {"ref": "g", "wrap": "clamp_to_edge", )") +
                      lod + R"(}, "inside": {"color": [250, 200, 40, 255]},)" +
                      R"( "outside": {"color": [10, 20, 200, 255]}})") +
            "]";
        const Frame f = render(st);
        FrameStats s;
        CHECK_FRAME(f, &s);
        CHECK(s.visible == 64 * 24);
        long edge = 0, in = 0, out = 0;
        for (const PixelResult& px : f.pixels) {
            const ContourResult& c = *px.contour;
            const double t = c.shape.tri.unrounded[3].to_double() / 256;
            const double T = c.out.t.to_double();
            if (ps_zero) {
                CHECK(c.shape.lod.lambda == Lambda::lowest());
                CHECK(c.out.lambda == Lambda::lowest());
                CHECK(c.out.shift == 16);
                if (t == 0.5) {
                    CHECK(T == 0.5);
                    ++edge;
                } else {
                    CHECK(T == (t > 0.5 ? 1.0 : 0.0));
                    CHECK(px.color ==
                          (t > 0.5 ? Rgba8{250, 200, 40, 255} : Rgba8{10, 20, 200, 255}));
                    ++(t > 0.5 ? in : out);
                }
            } else {
                CHECK(c.shape.lod.lambda.raw() == 0); // log2 Ps = λ = 0
                CHECK(c.out.lambda.raw() == 0);
                CHECK(!c.out.magnified);
                CHECK(T == t); // 8 + 4 guard bits = contour.frac_bits 12: exact
                (t > 0.5 ? in : out) += 1;
            }
        }
        CHECK(in > 0);
        CHECK(out > 0);
        MESSAGE(lod_text << ": " << in << " inside, " << out << " outside, " << edge
                         << " on the edge");
    }
}

// Coordinates far outside the texture (±2^15 texels, the ends of s16.8) in every wrap mode,
// at every level of a power-of-two and a non-power-of-two texture: the unit's texel indices
// equal the independently computed ⌊(u·2^−L − ½)⌋ through the mode's modular formula, always
// inside the level (or −1 = border for clamp_to_border), never wrapped through the integer
// range. Through the pipeline, a plane whose (s, t) lie ~±500 periods away (u ≈ ±8000 texels):
// clamp_to_border shows exactly the border colour, clamp_to_edge exactly an edge texel's colour.
TEST_CASE("hard: coordinates far outside the texture (+-2^15 texels) in every wrap mode") {
    const AddressUnit unit(kDefaults);
    const std::int64_t lo = TexCoord::raw_min, hi = TexCoord::raw_max; // ±2^23 raw
    const std::int64_t raws[] = {lo, lo + 1, lo + 127, lo + 128, lo + 129,
                                 -1, 0,      hi - 128, hi - 127, hi};
    long checked = 0;
    for (const auto& sz :
         {std::array<int, 2>{64, 64}, std::array<int, 2>{100, 37}, std::array<int, 2>{1, 256}})
        for (Wrap w : kWraps) {
            const AddressSetup s = address_setup(sz[0], sz[1], w, w);
            for (int level = 0; level < int(s.level_size.size()); ++level)
                for (std::int64_t ru : raws)
                    for (std::int64_t rv : {lo, hi, ru}) {
                        const LevelAddress a = unit.level(s, coord(ru), coord(rv), level, level);
                        const int lw = s.level_size[std::size_t(level)][0];
                        const int lh = s.level_size[std::size_t(level)][1];
                        const std::int64_t half = std::int64_t(1) << (7 + level);
                        const std::int64_t one = std::int64_t(1) << (8 + level);
                        const std::int64_t iu = floor_div(ru - half, one);
                        const std::int64_t iv = floor_div(rv - half, one);
                        CHECK(a.i[0] == expect_wrap(w, iu, lw));
                        CHECK(a.i[1] == expect_wrap(w, iu + 1, lw));
                        CHECK(a.j[0] == expect_wrap(w, iv, lh));
                        CHECK(a.j[1] == expect_wrap(w, iv + 1, lh));
                        // α = the top 8 fraction bits of u·2^−L − ½.
                        CHECK(a.alpha.raw() == ((ru - half) - iu * one) >> level);
                        ++checked;
                    }
        }
    CHECK(checked > 1000);

    // Through the pipeline: s, t around −500 and +500 (a 16×16 texture: u ≈ ±8000 texels).
    for (Wrap w : kWraps) {
        const std::string wrap_name = to_string(w);
        CAPTURE(wrap_name);
        for (double off : {-500.0, 500.0}) {
            SceneText st;
            st.camera = camera({0, 0, 0}, {0, 0, 1}, 40, 32, 24);
            st.textures = R"({"t": {"type": "checker", "size": [16, 16], "squares": 2,
                                    "colors": [[200, 10, 10, 255], [10, 200, 10, 255]]}})";
            st.objects = "[" +
                         plane({-1 - 2 * off, 1 - 2 * off, 3}, {2, 0, 0}, {0, 2, 0},
                               std::string(R"("texture": {"ref": "t", "wrap": ")") + to_string(w) +
                                   R"(", "border_color": [7, 8, 9, 10]})") +
                         "]";
            const Frame f = render(st);
            FrameStats s;
            CHECK_FRAME(f, &s);
            CHECK(s.visible == 32 * 24);
            for (const PixelResult& px : f.pixels) {
                CHECK(std::fabs(px.persp.u.to_double() - (16 * off + 8)) < 14);
                if (w == Wrap::ClampToBorder) CHECK(px.color == Rgba8{7, 8, 9, 10});
                if (w == Wrap::ClampToEdge)
                    CHECK((px.color == Rgba8{200, 10, 10, 255} ||
                           px.color == Rgba8{10, 200, 10, 255}));
            }
        }
    }
}

// Coordinates exactly on texel centres and on texel boundaries (stage units, exact values):
// at a centre α = β = 0 and the bilinear lookup returns exactly that texel; on a boundary
// α = ½ and the lookup is exactly the rounded-half-up average ⌊(a + b + 1)/2⌋ of the two
// texels (both rows equal here); nearest on a boundary takes the texel to the right, one LSB
// below it the texel to the left. The address-level sweep over levels and signs is
// test_address.cpp "texel centres, texel boundaries and the extremes of s16.8".
TEST_CASE("hard: coordinates exactly on texel centres and texel boundaries") {
    const AddressUnit unit(kDefaults);
    const TrilinearUnit tri(kDefaults);
    MipLevel l0;
    l0.width = 8;
    l0.height = 4;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 8; ++i)
            l0.texels.push_back(Rgba8{std::uint8_t(31 * i), std::uint8_t(255 - 13 * i),
                                      std::uint8_t(i % 2 ? 255 : 0), std::uint8_t(64 * j)});
    const MipChain chain = build_mip_chain("t", l0);
    const TextureImage image = make_texture_image(chain, Layout::MipPair);
    for (Wrap w : kWraps) {
        const AddressSetup s = address_setup(8, 4, w, Wrap::ClampToEdge);
        const AddressSetup sn = address_setup(8, 4, w, Wrap::ClampToEdge, Filter::Nearest);
        for (int i = -10; i < 18; ++i) {
            const std::int64_t ei = expect_wrap(w, i, 8);
            const std::int64_t ej = expect_wrap(w, i - 1, 8);
            const Rgba8 border{0, 0, 0, 0};
            const auto texel = [&](std::int64_t k) { return k < 0 ? border : l0.at(int(k), 1); };
            // Centre of texel (i, 1): u = i + ½, v = 1.5.
            LevelAddress a = unit.level(s, coord(256 * i + 128), coord(384), 0, 0);
            CHECK(a.alpha.raw() == 0);
            CHECK(a.beta.raw() == 0);
            CHECK(a.i[0] == ei);
            TrilinearOut o = tri.bilinear(fetch_quad(image, a, border), a.alpha, a.beta);
            CHECK(o.color == texel(ei));
            // Boundary between texels i − 1 and i: u = i.
            a = unit.level(s, coord(256 * i), coord(384), 0, 0);
            CHECK(a.alpha.raw() == 128);
            CHECK(a.i[0] == ej);
            CHECK(a.i[1] == ei);
            o = tri.bilinear(fetch_quad(image, a, border), a.alpha, a.beta);
            for (std::size_t k = 0; k < 4; ++k)
                CHECK(int(o.color[k]) == (texel(ej)[k] + texel(ei)[k] + 1) / 2);
            CHECK(unit.level(sn, coord(256 * i), coord(384), 0, 0).i[0] == ei);
            CHECK(unit.level(sn, coord(256 * i - 1), coord(384), 0, 0).i[0] == ej);
        }
    }
}

// 1×1 and very non-square textures (1×256, 256×1), every wrap mode: a 1-texel side gives
// texel 0 on both sides of the footprint (or the border), each level's size follows
// max(1, ⌊w/2⌋) and the chain ends at 1×1 (9 levels), λ uses the denser axis, and through the
// pipeline a MipColors texture shows exactly its level's colour wherever γ = 0 and otherwise
// a colour between the two levels' colours. A 1×1 texture is a constant: exactly its texel.
TEST_CASE("hard: 1x1 and very non-square textures (1x256, 256x1)") {
    for (const char* size : {"[1, 1]", "[1, 256]", "[256, 1]"}) {
        for (Wrap w : kWraps) {
            const std::string size_text = size;
            CAPTURE(size_text);
            const std::string wrap_name = to_string(w);
            CAPTURE(wrap_name);
            SceneText st;
            st.camera = camera(kEye, {0, 0.6, 10}, 60, 48, 32);
            st.textures = std::string(R"({"m": {"type": "mip_colors", "size": )") + size + "}}";
            st.objects = "[" +
                         plane({-3, 0, 0}, {6, 0, 0}, {0, 0, 6},
                               std::string(R"("texture": {"ref": "m", "wrap": ")") + to_string(w) +
                                   R"(", "border_color": [7, 8, 9, 10]})") +
                         "]";
            const Frame f = render(st);
            FrameStats s;
            CHECK_FRAME(f, &s);
            const MipChain& chain = f.pipeline->textures()[0];
            CHECK(chain.levels_count() == (std::string(size) == "[1, 1]" ? 1 : 9));
            CHECK(chain.levels.back().width == 1);
            CHECK(chain.levels.back().height == 1);
            for (const PixelResult& px : f.pixels) {
                if (px.object < 0) continue;
                const SampleResult& r = *px.texture;
                const int fine = r.lod.fine, coarse = r.lod.coarse;
                const LevelAddress& a = r.addr.fine;
                if (chain.levels[std::size_t(fine)].width == 1 && w != Wrap::ClampToBorder)
                    CHECK((a.i[0] == 0 && a.i[1] == 0));
                if (chain.levels[std::size_t(fine)].height == 1 && w != Wrap::ClampToBorder)
                    CHECK((a.j[0] == 0 && a.j[1] == 0));
                if (w == Wrap::ClampToBorder) continue; // border texels mix in
                const Rgba8 cf = mip_palette()[std::size_t(fine)];
                const Rgba8 cc = mip_palette()[std::size_t(coarse)];
                if (r.lod.gamma.raw() == 0 || !r.addr.two_levels) CHECK(px.color == cf);
                for (std::size_t k = 0; k < 4; ++k)
                    CHECK((px.color[k] >= std::min(cf[k], cc[k]) &&
                           px.color[k] <= std::max(cf[k], cc[k])));
            }
        }
    }
}

// A constant texture at every LOD gives exactly the constant: a checker whose two colours are
// equal (so every box-filtered level is that colour too) on a floor from the eye's feet to the
// horizon (λ from magnification through beyond the last level), every filter and every wrap
// mode but clamp_to_border: every visible pixel is exactly the constant, and the stage-local
// and end-to-end goldens agree with it.
TEST_CASE("hard: a constant texture at every LOD gives exactly the constant") {
    const Rgba8 k{37, 200, 3, 91};
    for (const char* filter : {"nearest", "bilinear", "trilinear"})
        for (Wrap w : {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge}) {
            const std::string filter_name = filter;
            CAPTURE(filter_name);
            const std::string wrap_name = to_string(w);
            CAPTURE(wrap_name);
            SceneText st;
            st.camera = camera(kEye, {0, 0.95, 10}, 90, 48, 48);
            st.textures = R"({"c": {"type": "checker", "size": [100, 60], "squares": 7,
                                    "colors": [[37, 200, 3, 91], [37, 200, 3, 91]]}})";
            st.objects = "[" +
                         plane({-40, 0, -1}, {80, 0, 0}, {0, 0, 80},
                               std::string(R"("texture": {"ref": "c", "wrap": ")") + to_string(w) +
                                   R"(", "filter": ")" + filter + R"("})") +
                         "]";
            const Frame f = render(st);
            FrameStats s;
            CHECK_FRAME(f, &s);
            CHECK(s.magnified > 0);
            double lmax = -100;
            for (const PixelResult& px : f.pixels) {
                if (px.object < 0) continue;
                CHECK(px.color == k);
                for (std::size_t c = 0; c < 4; ++c) {
                    CHECK(px.texture->color_local[c] == double(k[c]));
                    CHECK(px.texture->color_e2e[c] == doctest::Approx(double(k[c])));
                }
                lmax = std::max(lmax, px.texture->lod.lambda.to_double());
            }
            CHECK(lmax > 6); // 100×60: levels 0 … 6 — the far rows are beyond the last
        }
}

// Huge and non-finite values in scene files: each is an InputError naming the file and the
// JSON path, and nothing reaches the pipeline: 1e308 coordinates (beyond |x| ≤ 1e6), 1e999 and
// −1e999 (overflow to ±∞ while parsing), NaN / Infinity tokens (not JSON), negative sizes,
// resolution 0 and 16385, a field of view of 0 or 180°, integers beyond int64, a fractional
// integer, a bias of 1e308.
TEST_CASE("hard: huge and non-finite values in scene files are errors naming the key path") {
    const std::string good = R"({"camera": {"position": [0, 1, 0], "look_at": [0, 0, 10],
        "fov_y_deg": 60, "resolution": [16, 12]},
      "textures": {"t": {"type": "checker", "size": [16, 16], "squares": 4}},
      "objects": [{"type": "plane", "origin": [0, 0, 0], "u_axis": [1, 0, 0], "v_axis": [0, 0, 1],
                   "texture": {"ref": "t", "lod_bias": 0}}]})";
    struct Bad {
        std::string from, to, path, what;
    };
    const std::vector<Bad> bads = {
        {R"("origin": [0, 0, 0])", R"("origin": [0, 1e308, 0])", "objects[0].origin[1]",
         "out of range"},
        {R"("position": [0, 1, 0])", R"("position": [-1e308, 1, 0])", "camera.position[0]",
         "out of range"},
        {R"("u_axis": [1, 0, 0])", R"("u_axis": [1e999, 0, 0])", "objects[0].u_axis[0]",
         "non-finite"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": -1e999)", "camera.fov_y_deg", "non-finite"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": NaN)", "camera.fov_y_deg", "invalid JSON"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": nan)", "camera.fov_y_deg", "invalid JSON"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": Infinity)", "camera.fov_y_deg", "invalid JSON"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": -Infinity)", "camera.fov_y_deg", "invalid JSON"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": 0)", "camera.fov_y_deg", "out of range"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": 180)", "camera.fov_y_deg", "out of range"},
        {R"("size": [16, 16])", R"("size": [-16, 16])", "textures.t.size[0]", "out of range"},
        {R"("size": [16, 16])", R"("size": [16, 0])", "textures.t.size[1]", "out of range"},
        {R"("size": [16, 16])", R"("size": [16, 16385])", "textures.t.size[1]", "out of range"},
        {R"("resolution": [16, 12])", R"("resolution": [0, 12])", "camera.resolution[0]",
         "out of range"},
        {R"("resolution": [16, 12])", R"("resolution": [16, -1])", "camera.resolution[1]",
         "out of range"},
        {R"("resolution": [16, 12])", R"("resolution": [16385, 12])", "camera.resolution[0]",
         "out of range"},
        {R"("resolution": [16, 12])", R"("resolution": [16, 1e20])", "camera.resolution[1]",
         "expected an integer"},
        {R"("resolution": [16, 12])", R"("resolution": [16, 12.5])", "camera.resolution[1]",
         "expected an integer"},
        {R"("squares": 4)", R"("squares": 18446744073709551615)", "textures.t.squares",
         "integer too large"},
        {R"("squares": 4)", R"("squares": 18446744073709551616)", "textures.t.squares",
         "expected an integer"},
        {R"("squares": 4)", R"("squares": -9223372036854775808)", "textures.t.squares",
         "out of range"},
        {R"("lod_bias": 0)", R"("lod_bias": 1e308)", "objects[0].texture.lod_bias", "out of range"},
        {R"("lod_bias": 0)", R"("lod_bias": 4.9e-324)", "", ""}, // a denormal: a fine bias
    };
    TempDir dir;
    for (const Bad& b : bads) {
        std::string s = good;
        const auto p = s.find(b.from);
        REQUIRE(p != std::string::npos);
        s.replace(p, b.from.size(), b.to);
        const std::string path = dir.write("scene.json", s);
        CAPTURE(b.to);
        if (b.path.empty()) {
            CHECK_NOTHROW(Pipeline{load_scene(path)});
            continue;
        }
        try {
            (void)load_scene(path);
            FAIL("no error for " << b.to);
        } catch (const InputError& e) {
            const std::string msg = e.what();
            INFO("message: " << msg);
            CHECK(msg.find(path) != std::string::npos);
            CHECK(msg.find(b.path) != std::string::npos);
            CHECK(msg.find(b.what) != std::string::npos);
        }
    }
    // And the command line: exit status 2, the message on stderr, nothing on stdout.
    std::string s = good;
    s.replace(s.find(R"("fov_y_deg": 60)"), 15, R"("fov_y_deg": 1e999)");
    const auto r = run_cli({"info", dir.write("inf.json", s)});
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find("camera.fov_y_deg: non-finite number") != std::string::npos);
}

// Camera degeneracies: look_at == position, up parallel or antiparallel to the view direction,
// a zero up vector, and an up vector so small that its length underflows, are InputErrors
// naming camera.*; a valid up vector of any scale (1e-150 … 1e6) gives the same orthonormal
// view as the unit vector, so the loader and the view setup agree on what is degenerate (no
// std::invalid_argument escapes from the pipeline).
TEST_CASE("hard: camera degeneracies: look_at == position, up parallel, zero or tiny up") {
    const auto scene = [](const std::string& pos, const std::string& at, const std::string& up) {
        return R"({"camera": {"position": )" + pos + R"(, "look_at": )" + at + R"(, "up": )" + up +
               R"(, "resolution": [8, 6]}, "objects": [{"type": "plane", "origin": [0, 0, 5],
               "u_axis": [1, 0, 0], "v_axis": [0, 1, 0]}]})";
    };
    struct Bad {
        std::string pos, at, up, what;
    };
    const std::vector<Bad> bads = {
        {"[1, 2, 3]", "[1, 2, 3]", "[0, 1, 0]", "look_at must differ from position"},
        {"[1e6, 1e6, 1e6]", "[1e6, 1e6, 1e6]", "[0, 1, 0]", "look_at must differ"},
        {"[0, 0, 0]", "[0, 5, 0]", "[0, 1, 0]", "up must not be parallel"},
        {"[0, 0, 0]", "[0, 5, 0]", "[0, -3, 0]", "up must not be parallel"},
        {"[0, 0, 0]", "[0, 0, 1]", "[0, 0, 0]", "up"},
        {"[0, 0, 0]", "[0, 0, 1]", "[0, 1e-200, 0]", "up"},
        {"[0, 0, 0]", "[0, 0, 1]", "[0, 1e-300, 1]", "up must not be parallel"},
    };
    TempDir dir;
    for (const Bad& b : bads) {
        CAPTURE(b.up);
        const std::string path = dir.write("cam.json", scene(b.pos, b.at, b.up));
        try {
            (void)load_scene(path);
            FAIL("no error");
        } catch (const InputError& e) {
            const std::string msg = e.what();
            INFO("message: " << msg);
            CHECK(msg.find("camera") != std::string::npos);
            CHECK(msg.find(b.what) != std::string::npos);
        }
    }
    const View unit_up = make_view(
        load_scene(dir.write("u.json", scene("[0, 0, 0]", "[0, 0, 1]", "[0.3, 1, 0]"))).camera);
    for (const char* up : {"[3e-151, 1e-150, 0]", "[3e-101, 1e-100, 0]", "[300000, 1e6, 0]"}) {
        CAPTURE(up);
        const Scene s = load_scene(dir.write("ok.json", scene("[0, 0, 0]", "[0, 0, 1]", up)));
        const View v = make_view(s.camera);
        for (int i = 0; i < 3; ++i) {
            CHECK(v.right[i] == doctest::Approx(unit_up.right[i]).epsilon(1e-12));
            CHECK(v.up[i] == doctest::Approx(unit_up.up[i]).epsilon(1e-12));
        }
        CHECK_NOTHROW(Pipeline{s});
    }
}
