// Bounded and strict input (issue 13, points 3, 4 and the configuration rules of 6): every JSON
// file is read from a regular file of bounded size, every image header is checked before its
// pixels are allocated and every read error is an error, JSON keys are given once and known,
// and what a message quotes from the input is escaped and cut. Each case runs the real texsim
// process (with a time limit, since the old failures were hangs and runaway memory) and checks
// the exit status, the message, an empty stdout and the folder listed afterwards.
#include <doctest/doctest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "process_util.hpp"
#include "test_util.hpp"

using texsim::testing::listing;
using texsim::testing::ProcessResult;
using texsim::testing::read_all;
using texsim::testing::replaced_once;
using texsim::testing::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string& kScene = texsim::testing::kSmallScene;

const std::string kChecker = R"({"type": "checker", "size": [32, 32], "squares": 4})";
const std::string kHardware = R"("hardware": {"persp": {"newton_steps": 2}})";

// Runs the texsim binary with `args`; kills it after `limit`.
ProcessResult run_texsim(const std::vector<std::string>& args,
                         std::chrono::seconds limit = std::chrono::seconds(60)) {
    return texsim::testing::run_texsim_within(args, limit);
}

// Well-formed UTF-8 with no control byte but the final newline: what a terminal can show.
bool is_plain_text(const std::string& s) {
    for (std::size_t i = 0; i < s.size();) {
        const auto b = static_cast<unsigned char>(s[i]);
        if (b < 0x80) {
            if ((b < 0x20 && b != '\n') || b == 0x7f) return false;
            ++i;
            continue;
        }
        const std::size_t len = b >= 0xf0 ? 4 : b >= 0xe0 ? 3 : b >= 0xc2 ? 2 : 0;
        if (len == 0 || i + len > s.size()) return false;
        for (std::size_t k = 1; k < len; ++k)
            if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return false;
        i += len;
    }
    return true;
}

// texsim `args` must fail: exit 2 in time, nothing on stdout, one readable message naming
// every needle and none of `absent`, and `dir` listed as before.
ProcessResult expect_refused(const std::vector<std::string>& args,
                             const std::vector<std::string>& needles, const fs::path& dir,
                             const std::vector<std::string>& absent = {}) {
    const std::set<std::string> before = listing(dir);
    const ProcessResult r = run_texsim(args);
    INFO("args: " << [&] {
        std::string s;
        for (const auto& a : args) s += a + " ";
        return s;
    }());
    INFO("stderr: " << r.err.substr(0, 2000));
    CHECK_FALSE(r.timed_out);
    CHECK(r.status == 2);
    CHECK(r.out.empty());
    CHECK(is_plain_text(r.err));
    CHECK(r.err.find("internal error") == std::string::npos);
    for (const auto& n : needles) CHECK_MESSAGE(r.err.find(n) != std::string::npos, n);
    for (const auto& n : absent) CHECK_MESSAGE(r.err.find(n) == std::string::npos, n);
    CHECK(listing(dir) == before);
    return r;
}

// The scene refused alike by info, trace and render (EXR + trace).
void expect_scene_refused(const TempDir& dir, const std::string& scene,
                          const std::vector<std::string>& needles,
                          const std::vector<std::string>& absent = {}) {
    expect_refused({"info", scene}, needles, dir.path(), absent);
    expect_refused({"trace", scene, "-o", dir.file("out.trace")}, needles, dir.path(), absent);
    expect_refused(
        {"render", scene, "-o", dir.file("out.exr"), "--trace", dir.file("out.trace"), "-q"},
        needles, dir.path(), absent);
}

std::string image_scene(const std::string& file) {
    return replaced_once(kScene, kChecker, R"({"type": "image", "file": ")" + file + R"("})");
}

// A TIFF of the given size: written 1 × 1 (uncompressed) by OpenImageIO, then its header's
// width, height and rows per strip patched, so the file claims what no test could write.
void write_tiff_claiming(const std::string& path, int w, int h, int channels,
                         OIIO::TypeDesc format) {
    {
        auto out = OIIO::ImageOutput::create(path);
        REQUIRE(out);
        OIIO::ImageSpec spec(1, 1, channels, format);
        spec.attribute("compression", "none");
        REQUIRE(out->open(path, spec));
        std::vector<float> px(std::size_t(channels), 0.5f);
        REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
        REQUIRE(out->close());
    }
    std::string b = read_all(path);
    REQUIRE(b.substr(0, 2) == "II");
    const auto u16 = [&](std::size_t p) {
        return unsigned(static_cast<unsigned char>(b[p])) |
               unsigned(static_cast<unsigned char>(b[p + 1])) << 8;
    };
    const std::size_t ifd = u16(4) | std::size_t(u16(6)) << 16;
    int patched = 0;
    for (unsigned e = 0; e < u16(ifd); ++e) {
        const std::size_t p = ifd + 2 + 12 * e;
        const unsigned tag = u16(p), type = u16(p + 2);
        if (tag != 256 && tag != 257 && tag != 278) continue; // width, length, rows per strip
        const std::uint32_t v = tag == 256 ? std::uint32_t(w) : std::uint32_t(h);
        const int bytes = type == 3 ? 2 : 4; // SHORT or LONG
        for (int k = 0; k < bytes; ++k) b[p + 8 + k] = char((v >> (8 * k)) & 0xff);
        ++patched;
    }
    REQUIRE(patched == 3);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << b;
}

// A 64 × 64 RGBA8 TIFF, uncompressed, 4 rows a strip, cut to half its bytes.
std::string write_truncated_tiff(const TempDir& dir, const std::string& name) {
    const std::string full = dir.file("full-" + name);
    {
        auto out = OIIO::ImageOutput::create(full);
        REQUIRE(out);
        OIIO::ImageSpec spec(64, 64, 4, OIIO::TypeDesc::UINT8);
        spec.attribute("compression", "none");
        spec.attribute("tiff:RowsPerStrip", 4);
        REQUIRE(out->open(full, spec));
        std::vector<unsigned char> px(64 * 64 * 4);
        for (std::size_t i = 0; i < px.size(); ++i) px[i] = (unsigned char)(i * 7 % 251 + 1);
        REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
        REQUIRE(out->close());
    }
    const std::string bytes = read_all(full);
    fs::remove(full);
    return dir.write(name, bytes.substr(0, bytes.size() / 2));
}

} // namespace

TEST_CASE("limits: the valid scene renders, so each failure below is the edit's") {
    TempDir dir;
    const std::string scene = dir.write("scene.json", kScene);
    const ProcessResult r = run_texsim(
        {"render", scene, "-o", dir.file("out.exr"), "--trace", dir.file("out.trace"), "-q"});
    CHECK(r.status == 0);
    CHECK(listing(dir.path()) == std::set<std::string>{"out.exr", "out.trace", "scene.json"});
}

TEST_CASE("limits: a scene file that is /dev/zero, a FIFO or a folder is refused, not read") {
    TempDir dir;
    // /dev/zero never ends (the old loader grew its buffer until memory ran out).
    expect_scene_refused(dir, "/dev/zero", {"/dev/zero", "not a regular file"});
    // A FIFO with no writer (the old loader waited forever for one).
    const std::string fifo = dir.file("fifo.json");
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    expect_scene_refused(dir, fifo, {fifo, "not a regular file"});
    fs::create_directory(dir.file("folder.json"));
    expect_scene_refused(dir, dir.file("folder.json"), {"folder.json", "folder, not a file"});
    // `texsim config` reads configuration files with the same reader.
    expect_refused({"config", "--file", "/dev/zero"}, {"/dev/zero", "not a regular file"},
                   dir.path());
    expect_refused({"config", "--file", fifo}, {fifo, "not a regular file"}, dir.path());
    expect_refused({"config", "--scene", fifo}, {fifo, "not a regular file"}, dir.path());
}

TEST_CASE("limits: a hardware file that is /dev/zero, a FIFO or a folder names the scene key") {
    TempDir dir;
    const std::string fifo = dir.file("hw-fifo.json");
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    fs::create_directory(dir.file("hw-folder.json"));
    for (const std::string& hw : {std::string("/dev/zero"), fifo, dir.file("hw-folder.json")}) {
        CAPTURE(hw);
        const std::string scene = dir.write(
            "scene.json", replaced_once(kScene, kHardware, "\"hardware\": \"" + hw + "\""));
        expect_scene_refused(dir, scene, {scene, "hardware", hw});
    }
}

TEST_CASE("limits: a JSON file larger than 64 MiB is refused before it is read") {
    TempDir dir;
    // Sparse, so the test writes nothing: the size alone decides. The old reader read it all
    // and then reported the zero bytes as invalid JSON.
    const std::string big = dir.file("big.json");
    std::ofstream(big).close();
    fs::resize_file(big, (std::uintmax_t(64) << 20) + 1);
    expect_scene_refused(dir, big, {big, "larger than 64 MiB"}, {"invalid JSON"});
    const std::string scene =
        dir.write("scene.json", replaced_once(kScene, kHardware, R"("hardware": "big.json")"));
    expect_scene_refused(dir, scene, {big, "larger than 64 MiB"}, {"invalid JSON"});
    // Exactly at the limit it is read (and is then not JSON).
    fs::resize_file(big, std::uintmax_t(64) << 20);
    expect_refused({"info", big}, {big, "invalid JSON"}, dir.path(), {"larger than"});
}

TEST_CASE("limits: an image header beyond 1 GiB of pixels is refused before any allocation") {
    TempDir dir;
    // 16384 × 16384 × 64 channels × 1 byte = 16 GiB (the old loader: std::bad_alloc, "internal
    // error"); 16384 × 16384 × 4 channels × 2 bytes = 2 GiB (within 16384 a side, over the cap).
    const std::string wide = dir.file("channels64.tif");
    write_tiff_claiming(wide, 16384, 16384, 64, OIIO::TypeDesc::UINT8);
    const std::string deep16 = dir.file("rgba16.tif");
    write_tiff_claiming(deep16, 16384, 16384, 4, OIIO::TypeDesc::UINT16);
    for (const auto& c : {std::pair{wide, std::string("64 channels, 64 bytes")},
                          std::pair{deep16, std::string("4 channels, 8 bytes")}}) {
        const std::string& file = c.first;
        const std::string& pixel = c.second;
        CAPTURE(file);
        const std::string scene = dir.write("scene.json", image_scene(file));
        expect_scene_refused(dir, scene,
                             {scene, "textures.t.file", file, "16384x16384", pixel,
                              "more than the limit of 1073741824 (1 GiB)"},
                             {"bad_alloc"});
    }
    // At the cap exactly (16384 × 16384 RGBA8, 1 GiB) the header passes, and reading the
    // pixels the file does not hold is the error.
    const std::string at_cap = dir.file("at-cap.tif");
    write_tiff_claiming(at_cap, 16384, 16384, 4, OIIO::TypeDesc::UINT8);
    expect_refused({"info", dir.write("scene.json", image_scene(at_cap))},
                   {"textures.t.file", at_cap, "cannot decode"}, dir.path(),
                   {"more than the limit"});
}

TEST_CASE("limits: a truncated TIFF is an error naming the scene, the JSON path and the image") {
    TempDir dir;
    const std::string cut = write_truncated_tiff(dir, "cut.tif");
    const std::string scene = dir.write("scene.json", image_scene(cut));
    // The header is whole, so info (headers only) accepts it; building the texture reads the
    // pixels, and the old loader took the missing strips for black texels and exited 0.
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"trace", scene, "-o", dir.file("out.trace")},
          std::vector<std::string>{"render", scene, "-o", dir.file("out.exr"), "--trace",
                                   dir.file("out.trace"), "-q"}}) {
        const ProcessResult r =
            expect_refused(args, {scene, "textures.t.file", cut, "cannot decode"}, dir.path());
        CHECK(r.err.find("Read error") != std::string::npos); // OpenImageIO's own words
    }
}

TEST_CASE("limits: a truncated or oversized height image names the scene and the image") {
    TempDir dir;
    const std::string cut = write_truncated_tiff(dir, "heights.tif");
    std::string scene_text = read_all(texsim::testing::source_path("scenes/heightnet.json"));
    const auto p = scene_text.find("\"heights.png\"");
    REQUIRE(p != std::string::npos);
    scene_text.replace(p, 13, "\"heights.tif\"");
    const std::string scene = dir.write("scene.json", scene_text);
    const ProcessResult r = expect_refused({"info", scene}, {scene, "heights", cut}, dir.path());
    CHECK(r.err.find("Read error") != std::string::npos);
    // Within 4096 samples a side but 2 GiB of pixels (128 channels): refused by the header.
    write_tiff_claiming(cut, 4096, 4096, 128, OIIO::TypeDesc::UINT8);
    expect_refused({"info", scene}, {scene, "heights", cut, "more than the limit"}, dir.path());
}

TEST_CASE("strict JSON: a key given twice is an error naming its path") {
    TempDir dir;
    // The old loader kept the last value silently, so the bad first value went unreported.
    const std::vector<std::pair<std::string, std::string>> edits = {
        {R"("camera": {)", R"("camera": 7, "camera": {)"},
        {R"("squares": 4)", R"("squares": -1, "squares": 4)"},
        {R"("newton_steps": 2)", R"("newton_steps": 99, "newton_steps": 2)"},
        {R"("persp": {)", R"("persp": {}, "persp": {)"},
        {R"("filter": "trilinear")", R"("filter": "trilinear", "filter": "trilinear")"},
    };
    const std::vector<std::string> paths = {"camera", "textures.t.squares",
                                            "hardware.persp.newton_steps", "hardware.persp",
                                            "objects[0].texture.filter"};
    for (std::size_t i = 0; i < edits.size(); ++i) {
        const std::string scene =
            dir.write("dup.json", replaced_once(kScene, edits[i].first, edits[i].second));
        expect_scene_refused(dir, scene, {scene + ": " + paths[i] + ": duplicate key"});
    }
    // In a configuration file too.
    const std::string hw = dir.write("hw.json", R"({"cache": {"ways": 2, "ways": 4}})");
    expect_refused({"config", "--file", hw}, {hw + ": cache.ways: duplicate key"}, dir.path());
}

TEST_CASE("strict JSON: an unknown key comes before the missing key it hides, with a suggestion") {
    TempDir dir;
    struct Case {
        std::string from, to, message;
    };
    const std::vector<Case> cases = {
        // Misspelt required keys: reported as unknown, not as the required key missing.
        {R"("camera": {)", R"("camra": {)", "camra: unknown key (did you mean 'camera'?)"},
        {R"("objects": [)", R"("object": [)", "object: unknown key (did you mean 'objects'?)"},
        {R"("position": [0, 1, 0])", R"("positon": [0, 1, 0])",
         "camera.positon: unknown key (did you mean 'position'?)"},
        {R"("type": "checker")", R"("tpye": "checker")",
         "textures.t.tpye: unknown key (did you mean 'type'?)"},
        {R"("ref": "t")", R"("Ref": "t")",
         "objects[0].texture.Ref: unknown key (did you mean 'ref'?)"},
        // Optional keys and configuration names.
        {R"("fov_y_deg": 60)", R"("fov_ydeg": 60)",
         "camera.fov_ydeg: unknown key (did you mean 'fov_y_deg'?)"},
        {R"("newton_steps": 2)", R"("newton_stpes": 2)",
         "hardware.persp.newton_stpes: unknown key (did you mean 'newton_steps'?)"},
        {R"("persp": {)", R"("perspective": {)",
         "hardware.perspective: unknown configuration group (did you mean 'persp'?)"},
        // Nothing near: the keys that are allowed.
        {R"("fov_y_deg": 60)", R"("zoom": 60)",
         "camera.zoom: unknown key (expected one of: position, look_at, up, fov_y_deg, "
         "resolution, pixel_aspect)"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.to);
        const std::string scene = dir.write("unknown.json", replaced_once(kScene, c.from, c.to));
        expect_scene_refused(dir, scene, {scene + ": " + c.message}, {"missing"});
    }
    // A key another variant uses: unknown here, without a suggestion of itself.
    const std::string scene = dir.write(
        "variant.json", replaced_once(kScene, R"("squares": 4)", R"("squares": 4, "text": "A")"));
    expect_scene_refused(dir, scene, {scene + ": textures.t.text: unknown key here"},
                         {"did you mean"});
}

TEST_CASE("strict JSON: names and values quoted in messages are escaped and cut") {
    TempDir dir;
    // An embedded NUL used to end the message there; now the NUL shows as \x00 and the rest
    // of the message follows.
    std::string scene =
        dir.write("nul.json", replaced_once(kScene, R"("fov_y_deg": 60)", R"("fov\u0000deg": 60)"));
    expect_scene_refused(dir, scene, {scene + ": camera.fov\\x00deg: unknown key"});
    // Terminal escape sequences and C1 controls in a key.
    scene = dir.write("esc.json",
                      replaced_once(kScene, R"("fov_y_deg": 60)", R"("\u001b[31mred\u009b": 60)"));
    expect_scene_refused(dir, scene, {"camera.\\x1b[31mred\\u009b: unknown key"});
    // A 10 MB key is cut to 60 characters and an ellipsis (the old message held all of it).
    const std::string huge(10'000'000, 'k');
    scene =
        dir.write("huge.json", replaced_once(kScene, R"("fov_y_deg": 60)", "\"" + huge + "\": 60"));
    ProcessResult r =
        expect_refused({"info", scene}, {"camera." + std::string(60, 'k') + "…"}, dir.path());
    CHECK(r.err.size() < 1000);
    // A 10 MB value, quoted in a message.
    scene = dir.write("value.json",
                      replaced_once(kScene, R"("ref": "t")", "\"ref\": \"" + huge + "\""));
    r = expect_refused({"info", scene}, {"objects[0].texture.ref", "no texture"}, dir.path());
    CHECK(r.err.size() < 1000);
    // Raw bytes the JSON parser refuses are quoted by its message: a control byte, bytes that
    // are not UTF-8, and an unterminated 10 MB string.
    for (const std::string& bad :
         {std::string("\"fov\x1b[2J\": 60"), std::string("\"fov\xff\xfe\": 60"),
          std::string("\"fov\": \"") + huge}) {
        scene = dir.write("raw.json", replaced_once(kScene, R"("fov_y_deg": 60)", bad));
        r = expect_refused({"info", scene}, {scene, "invalid JSON", "line "}, dir.path());
        CHECK(r.err.size() < 1000);
    }
}

TEST_CASE("textures: a glyph text with no glyph names the scene file and JSON path") {
    TempDir dir;
    // The old loader accepted it and building the texture failed with no file or path named.
    const std::string scene = dir.write(
        "glyphs.json",
        replaced_once(kScene, kChecker,
                      R"({"type": "contour_glyphs", "size": [64, 32], "text": "T\u001bq"})"));
    expect_scene_refused(dir, scene,
                         {scene + ": textures.t.text: no glyph for '\\x1b'", "(have \""});
}

TEST_CASE("config: a cache with more ways than lines is refused at load by every command") {
    TempDir dir;
    // 1 KiB of 1024-byte lines is one line, for four ways: render --timing alone refused it,
    // naming neither the file nor the key.
    const std::string bad_cache = R"({"cache": {"size_kib": 1, "line_bytes": 1024, "ways": 4}})";
    const std::string inline_scene =
        dir.write("inline.json", replaced_once(kScene, kHardware, "\"hardware\": " + bad_cache));
    const std::vector<std::string> needles = {inline_scene + ": hardware.cache.ways",
                                              "is 1 line(s), fewer than the 4 ways"};
    expect_scene_refused(dir, inline_scene, needles);
    expect_refused({"config", "--scene", inline_scene}, needles, dir.path());
    // By file.
    const std::string hw = dir.write("hw.json", bad_cache);
    const std::string file_scene =
        dir.write("file.json", replaced_once(kScene, kHardware, R"("hardware": "hw.json")"));
    expect_scene_refused(dir, file_scene, {hw + ": cache.ways", "fewer than the 4 ways"});
    expect_refused({"config", "--file", hw}, {hw + ": cache.ways", "fewer than"}, dir.path());
    // Made by --set on the command line, with or without the timing model.
    const std::string good = dir.write("good.json", kScene);
    for (const bool timing : {false, true}) {
        std::vector<std::string> args = {"render",
                                         good,
                                         "-o",
                                         dir.file("out.exr"),
                                         "-q",
                                         "--set",
                                         "cache.size_kib=1",
                                         "--set",
                                         "cache.line_bytes=1024"};
        if (timing) args.push_back("--timing");
        expect_refused(args, {"--set", "fewer than the 4 ways"}, dir.path());
    }
    // A sweep point that breaks the rule is refused before any point runs, naming its values
    // (the old sweep ran the good points first, then failed naming neither knob nor point).
    expect_refused({"sweep", good, "--set", "cache.size_kib=1", "--vary",
                    "cache.line_bytes=64,1024", "-o", dir.file("sweep")},
                   {"--vary (sweep point cache.line_bytes=1024)", "fewer than the 4 ways"},
                   dir.path());
}
