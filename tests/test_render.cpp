// The testbench end to end on the regression scenes: the SPEC §7 accuracy rows on every
// pixel, EXR channels, stage traces and `texsim diff` naming a changed stage and field.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <OpenImageIO/imageio.h>

#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/scene.hpp"
#include "texsim/trace.hpp"

using texsim::testing::read_all;
using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;

TEST_CASE("SPEC §7 accuracy rows hold on every pixel of every regression scene") {
    for (const std::string& rel : texsim::testing::planar_regression_scenes()) {
        const texsim::Scene scene = texsim::load_scene(source_path(rel));
        const texsim::Pipeline p(scene);
        texsim::StatsSink stats(p);
        texsim::run_frame(p, {&stats}, nullptr);
        std::ostringstream table;
        stats.stats.print(table);
        MESSAGE(rel << "\n" << table.str());
        for (const auto& s : stats.stats.stats()) {
            INFO(rel << ": " << s.name << " max " << s.max << " mean " << s.mean());
            CHECK(s.passed());
        }
        // Every target-carrying row saw pixels (the scene exercises that stage).
        for (const char* name : {"persp.u local", "persp.v local", "lod.lambda local",
                                 "trilinear local", "trilinear e2e"}) {
            const texsim::ErrorStat* s = stats.stats.find(name);
            REQUIRE(s != nullptr);
            CHECK(s->count > 0);
        }
        if (std::string(rel).find("contour") != std::string::npos)
            CHECK(stats.stats.find("contour.T local")->count > 0);
    }
}

TEST_CASE("render writes an EXR with RGBA and every stage channel, matching the trace") {
    TempDir dir;
    const std::string exr = dir.file("out.exr"), tr = dir.file("out.trace");
    const auto r = run_cli({"render", source_path("scenes/regress/plane_checker.json"), "-o", exr,
                            "--trace", tr, "--quiet"});
    INFO(r.err);
    REQUIRE(r.code == 0);
    auto in = OIIO::ImageInput::open(exr);
    REQUIRE(in);
    const OIIO::ImageSpec& spec = in->spec();
    CHECK(spec.width == 64);
    CHECK(spec.height == 48);
    for (const char* name : {"R", "G", "B", "A", "persp.u", "persp.v", "lod.lambda", "lod.level",
                             "err.persp.u", "err.trilinear", "e2e.color"})
        CHECK_MESSAGE(spec.channelindex(name) >= 0, name);
    std::vector<float> px(std::size_t(spec.width) * spec.height * spec.nchannels);
    REQUIRE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, px.data()));
    // Each pixel's R in the EXR is the trace's pixel r / 255 (half precision).
    texsim::trace::Reader reader(tr);
    const std::size_t pixel_stage = reader.header().find_stage("pixel");
    const int rch = spec.channelindex("R");
    texsim::trace::Record rec;
    int compared = 0;
    while (reader.next(rec)) {
        if (rec.stage != pixel_stage) continue;
        const float exr_r = px[(std::size_t(rec.y) * spec.width + rec.x) * spec.nchannels + rch];
        CHECK(std::fabs(exr_r - float(rec.bits[1]) / 255.0f) < 1.0f / 1024);
        ++compared;
    }
    CHECK(compared == 64 * 48);
}

TEST_CASE("an output that cannot be written is an error before any work, leaving no file") {
    TempDir dir;
    const std::string scene = source_path("scenes/regress/plane_checker.json");
    auto r = run_cli({"render", scene, "-o", dir.file("no/such/folder/out.exr")});
    CHECK(r.code == 2);
    CHECK(r.err.find("no/such/folder/out.exr") != std::string::npos);
    r = run_cli({"render", scene, "-o", dir.path().string()});
    CHECK(r.code == 2);
    r = run_cli({"render", scene, "-o", "/dev/full"});
    CHECK(r.code == 2);
    CHECK(r.err.find("/dev/full") != std::string::npos);
    // A bad scene leaves no output either.
    r = run_cli({"render", dir.write("bad.json", "{\"camera\": 1"), "-o", dir.file("x.exr")});
    CHECK(r.code == 2);
    CHECK(!std::filesystem::exists(dir.file("x.exr")));
    std::size_t files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
        (void)e;
        ++files;
    }
    CHECK(files == 1); // only bad.json: no temporary left behind
}

TEST_CASE("texsim diff names the stage and field of a one-bit change") {
    TempDir dir;
    const std::string scene = source_path("scenes/regress/plane_mips.json");
    const std::string a = dir.file("a.trace");
    REQUIRE(run_cli({"trace", scene, "-o", a, "--quiet"}).code == 0);
    CHECK(run_cli({"diff", a, a}).code == 0);

    // Flip the lowest bit of tex.lod's lambda in the record of pixel (20, 30).
    std::string text = read_all(a);
    const std::string key = "\n20 30 tex.lod lambda=";
    const auto p = text.find(key);
    REQUIRE(p != std::string::npos);
    const std::size_t digit = text.find(' ', p + key.size()) - 1;
    const char c = text[digit];
    const int v = (c >= 'a') ? c - 'a' + 10 : c - '0';
    text[digit] = "0123456789abcdef"[v ^ 1];
    const std::string b = dir.write("b.trace", text);
    const auto r = run_cli({"diff", a, b});
    INFO(r.out << r.err);
    CHECK(r.code == 1);
    CHECK(r.out.find("(20, 30)") != std::string::npos);
    CHECK(r.out.find("tex.lod") != std::string::npos);
    CHECK(r.out.find("lambda") != std::string::npos);

    // A change in the model itself: one fraction bit less of λ moves tex.lod first.
    const std::string hw = dir.write("hw.json", R"({"lod": {"lambda_frac_bits": 7}})");
    std::string s = read_all(scene);
    s.replace(s.find("\"objects\""), 9, "\"hardware\": \"" + hw + "\", \"objects\"");
    // Texture and scene paths stay valid: the scene has only procedural textures.
    const std::string scene2 = dir.write("scene2.json", s);
    const std::string c2 = dir.file("c.trace");
    REQUIRE(run_cli({"trace", scene2, "-o", c2, "--quiet"}).code == 0);
    const auto r2 = run_cli({"diff", a, c2});
    CHECK(r2.code == 1);
    CHECK(r2.out.find("tex.lod") != std::string::npos);
    CHECK(r2.out.find("lambda") != std::string::npos);
}
