// Bad input end to end (issue 6, item 5): every class of bad input to `texsim render` and
// `texsim trace` is a clear error naming what was wrong (the file, and the JSON path or the
// problem), exit status 2, nothing on stdout, and no output file — finished or partial, or a
// temporary — left in the output folder.
//
// Classes: malformed or truncated JSON (every prefix of a valid scene), unknown keys at every
// level, JSON nested too deeply, missing or corrupt texture files, unsupported image formats or
// sizes (a deep image, 20000×1, a zero-byte file, a folder), a bad hardware
// configuration file, an unwritable output path and a full disk (/dev/full).
// test_scene.cpp covers the loader's own messages on single edits; here every case goes
// through the whole command and the output folder is inspected afterwards.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <OpenImageIO/deepdata.h>
#include <OpenImageIO/imageio.h>

#include "test_util.hpp"

using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string& kScene = texsim::testing::kSmallScene;

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    REQUIRE(p != std::string::npos);
    s.replace(p, from.size(), to);
    return s;
}

std::set<std::string> listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

// Runs texsim with `args`; expects exit 2, no stdout, stderr naming every needle, and the
// folder `out_dir` holding exactly what it held before.
void expect_error(const std::vector<std::string>& args, const std::vector<std::string>& needles,
                  const fs::path& out_dir) {
    const std::set<std::string> before = listing(out_dir);
    const auto r = run_cli(args);
    INFO("args: " << [&] {
        std::string s;
        for (const auto& a : args) s += a + " ";
        return s;
    }());
    INFO("stderr: " << r.err);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find("error") != std::string::npos);
    for (const auto& n : needles) CHECK(r.err.find(n) != std::string::npos);
    CHECK(listing(out_dir) == before); // no output, no temporary left behind
}

// render (EXR + trace) and trace alike.
void expect_both(const TempDir& dir, const std::string& scene,
                 const std::vector<std::string>& needles) {
    expect_error({"render", scene, "-o", dir.file("out.exr"), "--trace", dir.file("out.trace")},
                 needles, dir.path());
    expect_error({"trace", scene, "-o", dir.file("out.trace")}, needles, dir.path());
}

void write_image(const std::string& path, int w, int h, int channels) {
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    OIIO::ImageSpec spec(w, h, channels, OIIO::TypeDesc::UINT8);
    REQUIRE(out->open(path, spec));
    std::vector<unsigned char> px(std::size_t(w) * h * channels, 77);
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
    REQUIRE(out->close());
}

std::string image_scene(const std::string& file) {
    return replaced(kScene, R"({"type": "checker", "size": [32, 32], "squares": 4})",
                    R"({"type": "image", "file": ")" + file + R"("})");
}

} // namespace

TEST_CASE("bad input: the valid scene renders, so each failure below is the edit's") {
    TempDir dir;
    const std::string scene = dir.write("scene.json", kScene);
    const auto r = run_cli(
        {"render", scene, "-o", dir.file("out.exr"), "--trace", dir.file("out.trace"), "-q"});
    CHECK(r.code == 0);
    CHECK(listing(dir.path()) == std::set<std::string>{"out.exr", "out.trace", "scene.json"});
}

TEST_CASE("bad input: malformed JSON, and every truncation of a valid scene") {
    TempDir dir;
    for (const std::string& text :
         {std::string("{"), std::string("{\"camera\": }"), std::string("[1, 2,]"),
          std::string("{'camera': 1}"), std::string("\x00\x01", 2),
          std::string("{\"camera\": {\"position\": [0, 1, 0]}} trailing"),
          std::string("{\"a\": \"unterminated"), std::string("{\"a\": tru}")}) {
        const std::string scene = dir.write("bad.json", text);
        expect_both(dir, scene, {scene, "invalid JSON"});
    }
    // A byte-order mark is allowed (nlohmann skips it): the empty object then lacks its keys.
    const std::string bom = dir.write("bom.json", "\xef\xbb\xbf{}");
    expect_both(dir, bom, {bom, "camera", "missing required key"});
    // Every proper prefix, in steps (the whole command: exit 2, nothing written).
    for (std::size_t n = 0; n < kScene.size() - 1; n += 23) {
        CAPTURE(n);
        const std::string scene = dir.write("cut.json", kScene.substr(0, n));
        expect_error({"trace", scene, "-o", dir.file("out.trace")}, {scene}, dir.path());
    }
}

TEST_CASE("bad input: JSON nested too deeply is an error, not a stack overflow") {
    TempDir dir;
    const int depth = 100000;
    const std::string scene = dir.write("deep.json", "{\"camera\": " + std::string(depth, '[') +
                                                         std::string(depth, ']') + "}");
    expect_both(dir, scene, {scene, "camera"});
}

TEST_CASE("bad input: unknown keys at every level name their JSON path") {
    TempDir dir;
    const std::vector<std::pair<std::string, std::string>> edits = {
        {R"("camera": {)", R"("camra": 1, "camera": {)"},
        {R"("fov_y_deg": 60)", R"("fov_y_deg": 60, "zoom": 2)"},
        {R"("squares": 4)", R"("squares": 4, "sqares": 4)"},
        {R"("filter": "trilinear")", R"("filter": "trilinear", "anisotropy": 16)"},
        {R"("u_axis": [4, 0, 0])", R"("u_axis": [4, 0, 0], "w_axis": [0, 1, 0])"},
        {R"("newton_steps": 2)", R"("newton_steps": 2, "newton_stpes": 2)"},
        {R"("persp": {)", R"("perspective": {}, "persp": {)"},
    };
    const std::vector<std::string> paths = {"camra",
                                            "camera.zoom",
                                            "textures.t.sqares",
                                            "objects[0].texture.anisotropy",
                                            "objects[0].w_axis",
                                            "hardware.persp.newton_stpes",
                                            "hardware.perspective"};
    for (std::size_t i = 0; i < edits.size(); ++i) {
        const std::string scene =
            dir.write("unknown.json", replaced(kScene, edits[i].first, edits[i].second));
        expect_both(dir, scene, {scene, paths[i], "unknown"});
    }
}

TEST_CASE("bad input: camera.pixel_aspect out of range or not a number names the key") {
    TempDir dir;
    const std::vector<std::pair<std::string, std::string>> bad = {
        {"0", "out of range [0.0625, 16]"},
        {"-1", "out of range [0.0625, 16]"},
        {"17", "out of range [0.0625, 16]"},
        {R"("2")", "expected a number, not string (got \"2\")"},
    };
    for (const auto& edit : bad) {
        const std::string& value = edit.first;
        const std::string& message = edit.second;
        CAPTURE(value);
        const std::string scene =
            dir.write("aspect.json", replaced(kScene, R"("fov_y_deg": 60)",
                                              R"("fov_y_deg": 60, "pixel_aspect": )" + value));
        expect_both(dir, scene, {scene, "camera.pixel_aspect", message});
    }
}

TEST_CASE("bad input: missing or corrupt texture files") {
    TempDir dir;
    // Missing.
    std::string scene = dir.write("s.json", image_scene("nope.png"));
    expect_both(dir, scene, {scene, "textures.t.file", "nope.png"});
    // Not an image at all, under an image's name.
    const std::string garbage = dir.write("garbage.png", "this is not a PNG file\n");
    scene = dir.write("s.json", image_scene(garbage));
    expect_both(dir, scene, {"garbage.png"});
    // A valid PNG cut after its header: opens, then fails to decode while the pipeline is
    // built — after the outputs were checked, before any was created.
    const std::string good = dir.file("good.png");
    write_image(good, 64, 64, 4);
    std::ifstream in(good, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string cut = dir.write("cut.png", bytes.substr(0, 60));
    fs::remove(good);
    scene = dir.write("s.json", image_scene(cut));
    expect_both(dir, scene, {"cut.png"});
}

TEST_CASE("bad input: unsupported image formats and sizes") {
    TempDir dir;
    // A zero-byte file.
    const std::string empty = dir.write("empty.png", "");
    std::string scene = dir.write("s.json", image_scene(empty));
    expect_both(dir, scene, {"empty.png"});
    // A folder where the image should be (OpenImageIO's HEIF plugin loops allocating on one,
    // so the loader refuses it before OpenImageIO sees it).
    fs::create_directory(dir.file("folder.png"));
    scene = dir.write("s.json", image_scene(dir.file("folder.png")));
    expect_both(dir, scene, {"folder.png", "folder, not a file"});
    // A named pipe: opening it for reading would block until a writer comes.
    const std::string fifo = dir.file("pipe.png");
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    scene = dir.write("s.json", image_scene(fifo));
    expect_both(dir, scene, {"pipe.png", "not a regular file"});
    fs::remove(fifo);
    // 20000 × 1: wider than 16384 texels.
    const std::string wide = dir.file("wide.png");
    write_image(wide, 20000, 1, 3);
    scene = dir.write("s.json", image_scene(wide));
    expect_both(dir, scene, {"wide.png", "20000x1", "1 to 16384"});
    // A deep OpenEXR image (several samples per pixel).
    const std::string deep = dir.file("deep.exr");
    {
        auto out = OIIO::ImageOutput::create(deep);
        REQUIRE(out);
        OIIO::ImageSpec spec(4, 4, 4, OIIO::TypeDesc::FLOAT);
        spec.deep = true;
        REQUIRE(out->open(deep, spec));
        OIIO::DeepData dd(spec);
        for (int p = 0; p < 16; ++p) dd.set_samples(p, 2);
        REQUIRE(out->write_deep_image(dd));
        REQUIRE(out->close());
    }
    scene = dir.write("s.json", image_scene(deep));
    expect_both(dir, scene, {"deep.exr", "deep"});
}

TEST_CASE("bad input: a bad hardware configuration file") {
    TempDir dir;
    std::string scene =
        dir.write("s.json", replaced(kScene, R"("hardware": {"persp": {"newton_steps": 2}})",
                                     R"("hardware": "missing.json")"));
    expect_both(dir, scene, {"hardware", "missing.json"});
    const std::string cfg = dir.write("cfg.json", R"({"persp": {"newton_steps": 2,)");
    scene = dir.write("s.json", replaced(kScene, R"("hardware": {"persp": {"newton_steps": 2}})",
                                         R"("hardware": "cfg.json")"));
    expect_both(dir, scene, {cfg, "invalid JSON"});
    dir.write("cfg.json", R"({"persp": {"newton_steps": 99}})");
    expect_both(dir, scene, {cfg, "persp.newton_steps", "out of range"});
}

TEST_CASE("bad input: unwritable output paths are refused before any work") {
    TempDir dir;
    const std::string scene = dir.write("s.json", kScene);
    for (const std::string& out : {dir.file("no/such/folder/out.exr"), dir.path().string(),
                                   std::string("/dev/full"), std::string("/proc/version")}) {
        CAPTURE(out);
        expect_error({"render", scene, "-o", out}, {out}, dir.path());
    }
    for (const std::string& out : {dir.file("no/such/folder/out.trace"), dir.path().string()}) {
        CAPTURE(out);
        expect_error({"trace", scene, "-o", out}, {out}, dir.path());
        expect_error({"render", scene, "-o", dir.file("ok.exr"), "--trace", out}, {out},
                     dir.path());
    }
}

TEST_CASE("bad input: a row band outside the frame or malformed is refused, no output") {
    TempDir dir;
    const std::string scene = dir.write("s.json", kScene);
    const std::string out = dir.file("band.trace");
    const auto bad = [&](const std::vector<std::string>& band, const std::string& what) {
        std::vector<std::string> args{"trace", scene, "-o", out, "--resolution", "16x12"};
        args.insert(args.end(), band.begin(), band.end());
        expect_error(args, {band[0], "'" + band[1] + "'", what}, dir.path());
    };
    bad({"--rows", "5:3"}, "A is after B");
    bad({"--rows", "0:13"}, "beyond the frame's 12 rows");
    bad({"--rows", "x:3"}, "expected A:B");
    bad({"--band", "3/3"}, "expected K/N");
    bad({"--band", "0/0"}, "expected K/N");
}

TEST_CASE("bad input: a full disk (/dev/full) while writing the trace is exit 2") {
    TempDir dir;
    const std::string scene = dir.write("s.json", kScene);
    // The trace writer streams to the device and sees ENOSPC.
    expect_error({"trace", scene, "-o", "/dev/full"}, {"/dev/full"}, dir.path());
    // With an EXR beside it: the EXR's temporary is removed when the frame fails.
    expect_error({"render", scene, "-o", dir.file("out.exr"), "--trace", "/dev/full"},
                 {"/dev/full"}, dir.path());
    // A regression scene, larger than the writer's buffer.
    expect_error({"trace", source_path("scenes/regress/plane_contour.json"), "-o", "/dev/full"},
                 {"/dev/full"}, dir.path());
    // Every output of the run is published only when all are complete: the VCD and the
    // statistics (finished before the frame) and the EXR are not left behind either.
    expect_error({"render", scene, "-o", dir.file("out.exr"), "--trace", "/dev/full", "--vcd",
                  dir.file("out.vcd"), "--stats", dir.file("out.json")},
                 {"/dev/full"}, dir.path());
}

TEST_CASE("outputs: the same run with a writable trace publishes all four") {
    TempDir dir;
    const std::string scene = dir.write("s.json", kScene);
    const auto r =
        run_cli({"render", scene, "-o", dir.file("out.exr"), "--trace", dir.file("out.trace"),
                 "--vcd", dir.file("out.vcd"), "--stats", dir.file("out.json"), "--quiet"});
    INFO("stderr: " << r.err);
    REQUIRE(r.code == 0);
    CHECK(listing(dir.path()) ==
          std::set<std::string>{"s.json", "out.exr", "out.trace", "out.vcd", "out.json"});
}

TEST_CASE("bad input: the scene file itself missing, a folder, or empty") {
    TempDir dir;
    expect_both(dir, dir.file("missing.json"), {"missing.json", "cannot open"});
    fs::create_directory(dir.file("folder.json"));
    expect_both(dir, dir.file("folder.json"), {"folder.json"});
    const std::string empty = dir.write("empty.json", "");
    expect_both(dir, empty, {"empty.json", "invalid JSON"});
}
