// The scene and configuration loaders are strict: each class of bad input is an error that
// names the file, the JSON path and the bad value, with exit status 2.
#include <doctest/doctest.h>

#include <cstdlib>
#include <set>
#include <sys/wait.h>

#include "test_util.hpp"
#include "texsim/config.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"

using texsim::testing::run_cli;
using texsim::testing::TempDir;

namespace {

const char* kGoodScene = R"({
  "camera": {"position": [0, 1, 0], "look_at": [0, 0.5, 10], "fov_y_deg": 60,
             "resolution": [64, 48]},
  "textures": {"checker": {"type": "checker", "size": [64, 64], "squares": 4}},
  "objects": [
    {"type": "plane", "origin": [0, 0, 0], "u_axis": [4, 0, 0], "v_axis": [0, 0, 4],
     "texture": {"ref": "checker", "wrap": "repeat", "filter": "trilinear"}},
    {"type": "plane", "origin": [0, 5, 0], "u_axis": [1, 0, 0], "v_axis": [0, 0, 1]},
    {"type": "plane", "origin": [0, 9, 0], "u_axis": [1, 0, 0], "v_axis": [0, 0, 1],
     "texture": {"ref": "checker", "wrap": "clamp_to_edge"}}
  ]
})";

std::string edited(const std::string& from, const std::string& to) {
    return texsim::testing::replaced_once(kGoodScene, from, to);
}

const auto& expect_error = texsim::testing::expect_info_error;

} // namespace

TEST_CASE("a well-formed scene loads and info describes it") {
    TempDir dir;
    const auto r = run_cli({"info", dir.write("scene.json", kGoodScene)});
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(r.out.find("camera 64x48") != std::string::npos);
    CHECK(r.out.find("checker (trilinear, wrap repeat/repeat") != std::string::npos);
    CHECK(r.out.find("objects 3") != std::string::npos);
}

TEST_CASE("unknown key names its JSON path") {
    expect_error(edited(R"("wrap": "clamp_to_edge")", R"("wrap": "clamp_to_edge", "wrapp": 1)"),
                 {"objects[2].texture.wrapp", "unknown key"});
    expect_error(edited(R"("fov_y_deg": 60)", R"("fov_y_deg": 60, "fov": 1)"),
                 {"camera.fov", "unknown key"});
}

TEST_CASE("bad choice names the path and the value") {
    expect_error(edited(R"("wrap": "clamp_to_edge")", R"("wrap": "clamp")"),
                 {"objects[2].texture.wrap", "clamp_to_border", "\"clamp\""});
}

TEST_CASE("wrong type names the path, the expected and the actual type") {
    expect_error(edited(R"("fov_y_deg": 60)", R"("fov_y_deg": "60")"),
                 {"camera.fov_y_deg", "expected a number", "\"60\""});
    expect_error(edited(R"("resolution": [64, 48])", R"("resolution": [64.5, 48])"),
                 {"camera.resolution[0]", "expected an integer", "64.5"});
    expect_error(edited(R"("origin": [0, 5, 0])", R"("origin": [0, 5])"),
                 {"objects[1].origin", "array of 3"});
}

TEST_CASE("out-of-range value names the path, the range and the value") {
    expect_error(edited(R"("fov_y_deg": 60)", R"("fov_y_deg": 190)"),
                 {"camera.fov_y_deg", "out of range", "190"});
    expect_error(edited(R"("squares": 4)", R"("squares": 0)"),
                 {"textures.checker.squares", "out of range [1, 4096]"});
}

TEST_CASE("non-finite number is an error") {
    // 1e999 overflows a double: nlohmann reads it as infinity.
    expect_error(edited(R"("fov_y_deg": 60)", R"("fov_y_deg": 1e999)"),
                 {"camera.fov_y_deg", "non-finite"});
    expect_error(edited(R"("origin": [0, 5, 0])", R"("origin": [0, -1e999, 0])"),
                 {"objects[1].origin[1]", "non-finite"});
}

TEST_CASE("missing required key") {
    expect_error(edited(R"("position": [0, 1, 0], )", ""), {"camera.position", "missing"});
}

TEST_CASE("dangling texture reference") {
    expect_error(edited(R"("ref": "checker", "wrap": "repeat")", R"("ref": "chequer")"),
                 {"objects[0].texture.ref", "no texture", "chequer"});
}

TEST_CASE("missing and unreadable image files") {
    TempDir dir;
    const std::string missing = edited(R"({"type": "checker", "size": [64, 64], "squares": 4})",
                                       R"({"type": "image", "file": "nope.png"})");
    expect_error(missing, {"textures.checker.file", "nope.png"});
    // A file that exists but is not an image.
    const std::string garbage_path = dir.write("garbage.png", "this is not a PNG file");
    const std::string corrupt = edited(R"({"type": "checker", "size": [64, 64], "squares": 4})",
                                       R"({"type": "image", "file": ")" + garbage_path + R"("})");
    expect_error(corrupt, {"textures.checker.file", "garbage.png"});
}

TEST_CASE("malformed and truncated JSON") {
    const std::string s = kGoodScene;
    expect_error(s.substr(0, s.size() / 2), {"invalid JSON", "line"});
    expect_error("", {"invalid JSON"});
    expect_error("{\"camera\": [1,, 2]}", {"invalid JSON"});
}

TEST_CASE("missing scene file") {
    const auto r = run_cli({"info", "/nonexistent/scene.json"});
    CHECK(r.code == 2);
    CHECK(r.err.find("/nonexistent/scene.json") != std::string::npos);
    CHECK(r.err.find("cannot open") != std::string::npos);
}

TEST_CASE("the texsim process itself exits 2 on an unknown key and on truncated JSON") {
    TempDir dir;
    const std::string bad =
        dir.write("bad.json", edited(R"("fov_y_deg": 60)", R"("fov_y_deg": 60, "zoom": 2)"));
    const std::string errfile = dir.file("err.txt");
    int status = std::system(
        (std::string(TEXSIM_BINARY) + " info " + bad + " >/dev/null 2>" + errfile).c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    std::ifstream in(errfile);
    const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(err.find("camera.zoom") != std::string::npos);

    const std::string s = kGoodScene;
    const std::string cut = dir.write("cut.json", s.substr(0, 100));
    status = std::system((std::string(TEXSIM_BINARY) + " info " + cut + " 2>/dev/null").c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
}

TEST_CASE("hardware configuration inline and by file") {
    TempDir dir;
    // Inline, with a bad knob value.
    expect_error(edited(R"("objects")", R"("hardware": {"persp": {"newton_steps": 9}}, "objects")"),
                 {"hardware.persp.newton_steps", "out of range [0, 4]", "9"});
    expect_error(edited(R"("objects")", R"("hardware": {"perspective": {}}, "objects")"),
                 {"hardware.perspective", "unknown configuration group"});
    expect_error(edited(R"("objects")", R"("hardware": {"lod": {"distance": "far"}}, "objects")"),
                 {"hardware.lod.distance", "z|exact", "\"far\""});
    // By file, relative to the scene file.
    dir.write("hw.json", R"({"persp": {"newton_steps": 1}, "lod": {"distance": "exact"}})");
    const std::string scene =
        dir.write("scene.json", edited(R"("objects")", R"("hardware": "hw.json", "objects")"));
    const texsim::Scene s = texsim::load_scene(scene);
    CHECK(s.hardware.persp_newton_steps == 1);
    CHECK(s.hardware.lod_distance == 1);
    // A bad knob in the configuration file names that file.
    const std::string hw = dir.write("hw.json", R"({"persp": {"newton_steps": true}})");
    try {
        texsim::load_scene(scene);
        FAIL("expected an InputError");
    } catch (const texsim::InputError& e) {
        const std::string what = e.what();
        CHECK(what.find(hw) != std::string::npos);
        CHECK(what.find("persp.newton_steps") != std::string::npos);
        CHECK(what.find("expected an integer") != std::string::npos);
    }
}

TEST_CASE("every knob is declared once with a default inside its range") {
    std::set<std::string> names;
    for (const auto& k : texsim::knobs()) {
        INFO(k.name());
        CHECK(names.insert(k.name()).second);
        CHECK(k.min <= k.def);
        CHECK(k.def <= k.max);
        CHECK(!k.doc.empty());
        if (!k.choices.empty()) CHECK(std::int64_t(k.choice_names().size()) == k.max + 1);
    }
    // docs/configuration.md holds the table `texsim config --markdown` prints, verbatim.
    std::ifstream doc(texsim::testing::source_path("docs/configuration.md"));
    const std::string text((std::istreambuf_iterator<char>(doc)), std::istreambuf_iterator<char>());
    const auto md = run_cli({"config", "--markdown"});
    REQUIRE(md.code == 0);
    CHECK_MESSAGE(text.find(md.out) != std::string::npos,
                  "docs/configuration.md is out of date: paste `texsim config --markdown`");
    // config --dump round-trips through the strict loader.
    const auto r = run_cli({"config", "--dump"});
    REQUIRE(r.code == 0);
    TempDir dir;
    const texsim::HardwareConfig c = texsim::load_config_file(dir.write("c.json", r.out));
    CHECK(c == texsim::HardwareConfig{});
    // The hash names the configuration: one knob changed changes it.
    texsim::HardwareConfig d;
    d.persp_newton_steps = 1;
    CHECK(texsim::config_hash(d) != texsim::config_hash(c));
}
