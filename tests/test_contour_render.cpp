// SPEC §4.5 on a rendered frame: a contour edge stays 1–2 pixels wide at 2×, 4×, …, 64×
// magnification, measured on the EXR's contour.T channel, while the blended t it comes from
// widens with the magnification.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <OpenImageIO/imageio.h>

#include "test_util.hpp"

using texsim::testing::run_cli;
using texsim::testing::TempDir;

namespace {

constexpr int kW = 64, kH = 16;
constexpr double kFocal = 32;      // pixels: fov_y = 2·atan(8/32)
constexpr double kEdgeTexel = 8.0; // the edge sits at u = 8 texels
constexpr double kRamp = 1.5;      // t rises 0 → 1 over 1.5 texels (as the glyph textures)

// A 16×4 texture whose T column i is a distance-like ramp across a vertical edge at u = 8.
std::string write_edge_texture(const TempDir& dir) {
    const int w = 16, h = 4;
    std::vector<unsigned char> px(std::size_t(w) * h * 4, 255);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const double t = std::clamp(0.5 + (i + 0.5 - kEdgeTexel) / kRamp, 0.0, 1.0);
            px[(std::size_t(j) * w + i) * 4 + 3] =
                (unsigned char)std::min(255.0, std::round(t * 256));
        }
    const std::string path = dir.file("edge.png");
    texsim::testing::write_rgba8_image(path, w, h, px);
    return path;
}

// A plane facing the camera (looking down −z, so +x is right) at z = −1 with M pixels per
// texel; the edge `offset` pixels right of the screen centre.
std::string scene_json(const std::string& texture, double m, double offset) {
    const double texel = m / kFocal; // world units per texel at z = 1
    const double x0 = -kEdgeTexel * texel + offset / kFocal;
    std::ostringstream s;
    s.precision(17);
    s << R"({"camera": {"position": [0, 0, 0], "look_at": [0, 0, -1], "fov_y_deg": )"
      << 2 * std::atan(8.0 / kFocal) * 180 / M_PI << R"(, "resolution": [)" << kW << ", " << kH
      << R"(]}, "textures": {"edge": {"type": "image", "file": ")" << texture << R"("}},
      "objects": [{"type": "plane", "origin": [)"
      << x0 << ", " << 2 * texel << R"(, -1],
        "u_axis": [)"
      << 16 * texel << R"(, 0, 0], "v_axis": [0, )" << -4 * texel << R"(, 0],
        "contour": {"shape": {"ref": "edge", "wrap": "clamp_to_edge", "filter": "trilinear"},
                    "inside": {"color": [255, 255, 0, 255]},
                    "outside": {"color": [0, 0, 255, 255]}}}]})";
    return s.str();
}

// The middle row of a channel.
std::vector<float> middle_row(const std::string& exr, const char* channel) {
    auto in = OIIO::ImageInput::open(exr);
    REQUIRE(in);
    const int c = in->spec().channelindex(channel);
    REQUIRE(c >= 0);
    std::vector<float> all(std::size_t(kW) * kH * in->spec().nchannels);
    REQUIRE(in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::FLOAT, all.data()));
    std::vector<float> row(kW);
    for (int x = 0; x < kW; ++x)
        row[std::size_t(x)] = all[(std::size_t(kH / 2) * kW + x) * in->spec().nchannels + c];
    return row;
}

// For each magnification, 32 renders move the edge by 1/32 pixel steps; every pixel of the
// middle row gives T at its distance from the edge, so together they sample the edge's
// profile T(distance) every 1/32 pixel. The texture's t ramps 0 → 1 over 1.5 texels,
// 1.5·M pixels; sharpened by Ps texels per pixel it ramps over 1.5·M·Ps pixels: with
// contour.rule = paper Ps is the paper's diameter 2/M (3 pixels, 10–90 %: 2.4; from M = 4: at
// M = 2 the paper's λ is 0, an ordinary texture), with contour.rule = footprint Ps = 1/M
// (1.5 pixels, 10–90 %: 1.2). The shift-add's log2_fraction γ' makes it up to 6.2 % narrower.
void check_edge_width(const std::vector<std::string>& sets, double width,
                      const std::vector<double>& magnifications) {
    TempDir dir;
    const std::string tex = write_edge_texture(dir);
    constexpr int kSteps = 32;
    const double w1090_want = 0.8 * width;
    for (double m : magnifications) {
        std::vector<std::pair<double, float>> profile; // (pixel centre − edge, T)
        for (int k = 0; k < kSteps; ++k) {
            const double offset = double(k) / kSteps;
            const std::string scene = dir.write("edge.json", scene_json(tex, m, offset));
            const std::string exr = dir.file("edge.exr");
            std::vector<std::string> args = {"render", scene, "-o", exr, "--quiet", "--check"};
            args.insert(args.end(), sets.begin(), sets.end());
            const auto r = run_cli(args);
            INFO("magnification " << m << ": " << r.out << r.err);
            REQUIRE(r.code == 0);
            const auto T = middle_row(exr, "contour.T");
            int partial = 0; // pixels strictly inside the ramp
            for (float v : T) partial += v > 0.0f && v < 1.0f;
            // The ramp 0 < T < 1 is at most width + 0.5 wide (checked below): an open interval
            // of that length holds at most ⌈width + 0.5⌉ pixel centres (1.5 → 2, 3 → 4).
            CHECK(partial <= int(std::ceil(width + 0.5)));
            CHECK(T.front() == 0.0f); // far outside: exactly the outside layer
            CHECK(T.back() == 1.0f);  // far inside
            for (int x = 0; x < kW; ++x)
                profile.emplace_back(x + 0.5 - kW / 2 - offset, T[std::size_t(x)]);
        }
        std::sort(profile.begin(), profile.end());
        // T is monotonic across the edge, and where it leaves 0 and reaches 1 gives its width.
        double first_above0 = 1e9, last_below1 = -1e9, at10 = 1e9, at90 = 1e9;
        for (std::size_t i = 0; i < profile.size(); ++i) {
            const auto [d, t] = profile[i];
            if (i) CHECK(t >= profile[i - 1].second);
            if (t > 0.0f) first_above0 = std::min(first_above0, d);
            if (t < 1.0f) last_below1 = std::max(last_below1, d);
            if (t >= 0.1f) at10 = std::min(at10, d);
            if (t >= 0.9f) at90 = std::min(at90, d);
        }
        const double full = last_below1 - first_above0, w1090 = at90 - at10;
        MESSAGE("magnification " << m << ": T rises 0 -> 1 over " << full << " px, 10%-90% over "
                                 << w1090 << " px");
        // Give or take the shift-add's ≤ 6.2 % (narrower), the 8-bit texels and the
        // 1/32-pixel sampling.
        CHECK(full >= width - 0.5);
        CHECK(full <= width + 0.5);
        CHECK(w1090 >= w1090_want * (1 - 0.062) - 2.0 / kSteps);
        CHECK(w1090 <= w1090_want + 2.0 / kSteps);
        // Without sharpening the blended t would ramp over 1.5·M pixels.
        CHECK(full < 1.5 * m);
    }
}

} // namespace

TEST_CASE("a contour edge is 3 pixels wide from 4x to 64x magnification (contour.rule = paper)") {
    check_edge_width({}, 3.0, {4, 8, 16, 32, 64});
}

TEST_CASE("a contour edge stays 1-2 pixels wide from 2x to 64x (contour.rule = footprint)") {
    check_edge_width({"--set", "contour.rule=footprint"}, 1.5, {2, 4, 8, 16, 32, 64});
}
