// Rendering on N threads gives the 1-thread output (SPEC §7 regression and threads rows): the
// trace byte for byte, the EXR's every channel of every pixel and its metadata (except the
// write time OpenImageIO stamps into DateTime), for 1, 2 and 3 threads.
#include <doctest/doctest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include <OpenImageIO/imageio.h>

#include "test_util.hpp"
#include "testbench/testbench.hpp"

using texsim::testing::read_all;
using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;

namespace {

struct Exr {
    OIIO::ImageSpec spec;
    std::vector<float> pixels;
};

Exr read_exr(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    Exr e;
    e.spec = in->spec();
    e.pixels.resize(std::size_t(e.spec.width) * std::size_t(e.spec.height) *
                    std::size_t(e.spec.nchannels));
    REQUIRE(in->read_image(0, 0, 0, e.spec.nchannels, OIIO::TypeDesc::FLOAT, e.pixels.data()));
    return e;
}

// Every attribute but DateTime, as text.
std::string metadata(const OIIO::ImageSpec& s) {
    std::string m;
    for (const auto& p : s.extra_attribs) {
        if (p.name() == "DateTime") continue;
        m += p.name().string() + "=" + p.get_string() + "\n";
    }
    return m;
}

} // namespace

TEST_CASE("trace and EXR are identical for 1, 2 and 3 threads") {
    const TempDir dir;
    // Every regression scene: the planar ones and the free forms (Embree from several threads).
    for (const std::string& rel : texsim::testing::regression_scenes()) {
        INFO(rel);
        std::vector<std::string> traces;
        std::vector<Exr> exrs;
        for (const char* threads : {"1", "2", "3"}) {
            const std::string base = dir.file(std::string("t") + threads);
            const auto r = run_cli({"render", source_path(rel), "-o", base + ".exr", "--trace",
                                    base + ".trace", "--threads", threads, "--quiet"});
            REQUIRE(r.code == 0);
            traces.push_back(read_all(base + ".trace"));
            exrs.push_back(read_exr(base + ".exr"));
        }
        REQUIRE(traces[0].size() > 1000);
        REQUIRE(exrs[0].spec.nchannels > 20);
        for (std::size_t k = 1; k < traces.size(); ++k) {
            CHECK(traces[k] == traces[0]);
            CHECK(exrs[k].spec.channelnames == exrs[0].spec.channelnames);
            CHECK(exrs[k].spec.channelformats == exrs[0].spec.channelformats);
            CHECK(metadata(exrs[k].spec) == metadata(exrs[0].spec));
            // Bitwise, NaN-safe: the float buffers as bytes.
            CHECK(std::memcmp(exrs[k].pixels.data(), exrs[0].pixels.data(),
                              exrs[0].pixels.size() * sizeof(float)) == 0);
        }
    }
}

TEST_CASE("run_frame feeds the sinks in scanline order on any thread count") {
    const texsim::Scene scene = texsim::load_scene(source_path("scenes/regress/plane_mips.json"));
    const texsim::Pipeline p(scene);
    struct Order : texsim::FrameSink {
        std::vector<std::pair<int, int>> seen;
        std::vector<int> rows;
        void pixel(const texsim::PixelResult& px) override { seen.emplace_back(px.x, px.y); }
        void end_row(int y) override { rows.push_back(y); }
    };
    for (int threads : {1, 2, 3, 5}) {
        Order o;
        texsim::StatsSink stats(p);
        texsim::run_frame(p, {&o, &stats}, nullptr, threads);
        const int w = scene.camera.width, h = scene.camera.height;
        REQUIRE(o.seen.size() == std::size_t(w) * std::size_t(h));
        bool ordered = true;
        for (std::size_t i = 0; i < o.seen.size(); ++i)
            ordered = ordered && o.seen[i] == std::pair<int, int>(int(i % std::size_t(w)),
                                                                  int(i / std::size_t(w)));
        CHECK(ordered);
        REQUIRE(o.rows.size() == std::size_t(h));
        for (int y = 0; y < h; ++y) CHECK(o.rows[std::size_t(y)] == y);
        CHECK(stats.stats.passed());
    }
}
