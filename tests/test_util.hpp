// Helpers shared by the tests: temporary folders and in-process runs of the CLI.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include <OpenImageIO/imageio.h>

#include "cli/cli.hpp"
#include "texsim/scene.hpp"

namespace texsim::testing {

// A small scene for the process tests: 16 × 12 pixels, one checkered plane, an inline hardware
// configuration.
inline const std::string kSmallScene = R"({
  "camera": {"position": [0, 1, 0], "look_at": [0, 0.5, 10], "fov_y_deg": 60,
             "resolution": [16, 12]},
  "textures": {"t": {"type": "checker", "size": [32, 32], "squares": 4}},
  "objects": [{"type": "plane", "origin": [-2, 0, 0], "u_axis": [4, 0, 0], "v_axis": [0, 0, 4],
               "texture": {"ref": "t", "wrap": "repeat", "filter": "trilinear"}}],
  "hardware": {"persp": {"newton_steps": 2}}
})";

class TempDir {
public:
    TempDir() {
        std::random_device rd;
        path_ = std::filesystem::temp_directory_path() /
                ("texsim-test-" + std::to_string(rd()) + std::to_string(rd()));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(file(name), std::ios::binary) << text;
        return file(name);
    }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

// Writes w × h RGBA8 texels (row-major, `px` of 4·w·h bytes) to `path` through OpenImageIO.
inline void write_rgba8_image(const std::string& path, int w, int h,
                              const std::vector<unsigned char>& px) {
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    OIIO::ImageSpec spec(w, h, 4, OIIO::TypeDesc::UINT8);
    REQUIRE(out->open(path, spec));
    REQUIRE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
    REQUIRE(out->close());
}

struct CliResult {
    int code;
    std::string out, err;
};

inline CliResult run_cli(std::vector<std::string> args) {
    args.insert(args.begin(), "texsim");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = cli::run(int(argv.size()), argv.data(), out, err);
    return {code, out.str(), err.str()};
}

// `text` with `from` replaced by `to`, exactly once (the test fails if `from` is missing).
inline std::string replaced_once(std::string text, const std::string& from, const std::string& to) {
    const auto p = text.find(from);
    REQUIRE_MESSAGE(p != std::string::npos, from);
    text.replace(p, from.size(), to);
    return text;
}

// Runs `texsim info` on the scene text; expects exit 2, nothing on stdout, and the file and
// every needle named on stderr.
inline void expect_info_error(const std::string& scene,
                              std::initializer_list<std::string> needles) {
    TempDir dir;
    const std::string path = dir.write("scene.json", scene);
    const auto r = run_cli({"info", path});
    INFO("stderr: " << r.err);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(path) != std::string::npos);
    for (const auto& n : needles) CHECK(r.err.find(n) != std::string::npos);
}

inline std::string source_path(const std::string& rel) {
    return std::string(TEXSIM_SOURCE_DIR) + "/" + rel;
}

// A whole file as bytes ("" when it cannot be read: the comparison that follows fails).
inline std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The regression scenes of the planar pipeline (SPEC §7's accuracy rows apply to them).
inline const std::vector<std::string>& planar_regression_scenes() {
    static const std::vector<std::string> scenes{
        "scenes/regress/plane_checker.json", "scenes/regress/plane_mips.json",
        "scenes/regress/plane_contour.json", "scenes/regress/plane_bc1.json"};
    return scenes;
}

// Every scene of scenes/regress/ (what CI traces), relative to the source folder, sorted.
inline std::vector<std::string> regression_scenes() {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(source_path("scenes/regress")))
        if (e.path().extension() == ".json")
            out.push_back("scenes/regress/" + e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

// Independent expectations for the address unit: integer division rounded toward −∞, and
// each wrap mode as modular arithmetic on texel index i of a level n texels wide (−1: the
// border).
inline std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && (a < 0) != (b < 0)) ? q - 1 : q;
}
inline std::int64_t expect_wrap(Wrap w, std::int64_t i, std::int64_t n) {
    switch (w) {
    case Wrap::Repeat:
        return ((i % n) + n) % n;
    case Wrap::MirroredRepeat: {
        const std::int64_t m = ((i % (2 * n)) + 2 * n) % (2 * n); // position in a 2n period
        return m < n ? m : 2 * n - 1 - m;
    }
    case Wrap::ClampToEdge:
        return std::clamp<std::int64_t>(i, 0, n - 1);
    case Wrap::ClampToBorder:
        return i < 0 || i >= n ? -1 : i;
    }
    return -2;
}

// Deterministic random inputs for the datapath tests (mt19937_64's output is specified by the
// standard, so every platform draws the same cases).
struct TestRng {
    std::mt19937_64 gen{0x7e78f2d87be9482aULL};
    int byte() { return int(gen() & 255); }
    int below(int n) { return int(gen() % std::uint64_t(n)); }
    double unit() { return std::ldexp(double(gen() >> 11), -53); } // [0, 1)
    // A blend weight with the edge values 0 and 255 over-represented.
    int weight() {
        const int k = below(16);
        return k == 0 ? 0 : k == 1 ? 255 : byte();
    }
    // N texels (a bilinear quad, a trilinear or 3D group), per channel fully random (5/8),
    // narrow ±3 around a base (2/8) or constant (1/8).
    template <std::size_t N>
    std::array<Rgba8, N> texels() {
        std::array<Rgba8, N> q{};
        const int kind = below(8);
        Rgba8 base{};
        for (auto& c : base) c = std::uint8_t(byte());
        for (auto& t : q)
            for (std::size_t c = 0; c < 4; ++c) {
                if (kind == 0)
                    t[c] = base[c];
                else if (kind <= 2)
                    t[c] = std::uint8_t(std::clamp(base[c] + below(7) - 3, 0, 255));
                else
                    t[c] = std::uint8_t(byte());
            }
        return q;
    }
};

} // namespace texsim::testing
