// The timing model on whole frames: what leaves it is exactly the functional model's output
// (every trace field of every pixel, every regression scene, both raster orders), the CLI
// options, and the VCD waveform (parsed here; checked with gtkwave's vcd2fst when installed).
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/scene.hpp"
#include "timing/frame_timing.hpp"
#include "timing/vcd_writer.hpp"

using namespace texsim;
using texsim::testing::read_all;
using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;

namespace {

// Replays stored PixelResults (in scanline order) into sinks, like run_frame.
void replay(const std::vector<PixelResult>& px, FrameSink& sink, int width) {
    for (const PixelResult& p : px) {
        sink.pixel(p);
        if (p.x == width - 1) sink.end_row(p.y);
    }
    sink.seal();
    sink.publish();
}

} // namespace

TEST_CASE("timing: raster orders visit every pixel once - tiles are tile_size squares") {
    using timing::RasterOrder;
    const auto scan = timing::raster_order(5, 3, RasterOrder::Scanline, 2);
    REQUIRE(scan.size() == 15);
    CHECK(scan[5] == std::array<int, 2>{0, 1});
    const auto tiled = timing::raster_order(5, 3, RasterOrder::Tiled, 2);
    REQUIRE(tiled.size() == 15);
    // First tile (0..1, 0..1), then (2..3, 0..1), then the clipped (4, 0..1).
    CHECK(tiled[0] == std::array<int, 2>{0, 0});
    CHECK(tiled[1] == std::array<int, 2>{1, 0});
    CHECK(tiled[2] == std::array<int, 2>{0, 1});
    CHECK(tiled[4] == std::array<int, 2>{2, 0});
    CHECK(tiled[8] == std::array<int, 2>{4, 0});
    std::set<std::array<int, 2>> seen(tiled.begin(), tiled.end());
    CHECK(seen.size() == 15);
}

TEST_CASE("timing: pixels leaving the timing model are the functional model's, bit for bit") {
    TempDir dir;
    for (const std::string& rel : texsim::testing::regression_scenes()) {
        for (int raster : {0, 1}) {
            for (int layout : {0, 1, 2}) {
                if (raster == 0 && layout != 1) continue; // layouts only move addresses
                INFO(rel << " raster " << raster << " layout " << layout);
                Scene scene = load_scene(source_path(rel));
                scene.hardware.timing_raster = raster;
                scene.hardware.address_layout = layout;
                scene.hardware.timing_tile_size = 8;
                const Pipeline p(scene);
                const int w = scene.camera.width, h = scene.camera.height;
                std::vector<PixelResult> retired;
                std::vector<std::array<int, 2>> order;
                std::uint64_t last_retire = 0;
                bool in_order = true;
                const timing::FrameTiming ft =
                    timing::run_frame_timing(p, nullptr, [&](const timing::Transaction& x) {
                        in_order = in_order && x.retire >= last_retire && x.retire > x.issue;
                        last_retire = x.retire;
                        retired.push_back(x.result);
                        order.push_back({x.result.x, x.result.y});
                    });
                REQUIRE(retired.size() == std::size_t(w) * std::size_t(h));
                CHECK(in_order);
                CHECK(order == timing::raster_order(w, h, timing::RasterOrder(raster), 8));
                CHECK(ft.stats.pixels == retired.size());
                CHECK(ft.stats.cycles == last_retire + 1);
                std::sort(retired.begin(), retired.end(), [](const auto& a, const auto& b) {
                    return a.y != b.y ? a.y < b.y : a.x < b.x;
                });
                // Both through the trace writer: every traced field of every pixel.
                const std::string a = dir.file("functional.trace"), b = dir.file("timed.trace");
                {
                    TraceSink sink(p, a);
                    run_frame(p, {&sink}, nullptr);
                }
                {
                    TraceSink sink(p, b);
                    replay(retired, sink, w);
                }
                const std::string ta = read_all(a), tb = read_all(b);
                CHECK(!ta.empty());
                CHECK(ta == tb);
                // The colours (and golden values not in the trace) too.
                int same = 0;
                const texsim::View& view = p.view();
                (void)view;
                for (int y = 0; y < h; ++y) {
                    auto rows = p.start_row(0, y);
                    for (int x = 0; x < w; ++x) {
                        const PixelResult f = p.evaluate(x, y, rows);
                        const PixelResult& t = retired[std::size_t(y) * std::size_t(w) + x];
                        same += f.color == t.color && f.color_e2e == t.color_e2e &&
                                f.object == t.object;
                        p.step_row(rows);
                    }
                }
                CHECK(same == w * h);
            }
        }
    }
}

TEST_CASE("timing: the model needs only x, y and the work - idle cycles skipped or stepped") {
    // The frame's PixelWork described once (FrameWork, no PixelResult in the model) gives the
    // cycles and statistics of run_frame_timing, with idle cycles jumped over or stepped one
    // by one, on every regression scene, with knobs that make long memory waits.
    for (const std::string& rel : texsim::testing::regression_scenes()) {
        for (int variant = 0; variant < 3; ++variant) {
            INFO(rel << " variant " << variant);
            Scene scene = load_scene(source_path(rel));
            if (variant == 1) {
                scene.hardware.memory_max_outstanding = 1;
                scene.hardware.timing_fragment_fifo = 3;
                scene.hardware.timing_raster = 1;
            } else if (variant == 2) {
                scene.hardware.memory_latency = 3000;
                scene.hardware.timing_fifo_depth = 1;
                scene.hardware.cache_ports = 1;
                scene.hardware.address_layout = 2;
            }
            const Pipeline p(scene);
            const int w = scene.camera.width;
            const timing::FrameTiming ft = timing::run_frame_timing(p);
            const timing::FrameWork work(p);
            REQUIRE(work.pixels() == ft.cycles.size());
            for (bool skip : {true, false}) {
                std::size_t same = 0, n = 0;
                const timing::TimingStats s = work.run(
                    [&](const timing::TimedPixel& x) {
                        const PixelCycles& c =
                            ft.cycles[std::size_t(x.y) * std::size_t(w) + std::size_t(x.x)];
                        same += c.issue == x.issue && c.retire == x.retire;
                        ++n;
                    },
                    skip);
                CHECK(n == ft.cycles.size());
                CHECK(same == n);
                CHECK(timing::to_json(s).dump() == timing::to_json(ft.stats).dump());
            }
        }
    }
}

TEST_CASE(
    "timing: texsim render --timing prints cycles - --stats writes JSON - bad options exit 2") {
    TempDir dir;
    const std::string scene = source_path("scenes/regress/plane_mips.json");
    const std::string exr = dir.file("out.exr"), json = dir.file("stats.json");
    const auto r = run_cli({"render", scene, "-o", exr, "-q", "--timing", "--stats", json});
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    CHECK(r.out.find(" cycles for 3072 pixels") != std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(read_all(json));
    CHECK(j["pixels"] == 3072);
    CHECK(j["cycles"].get<std::uint64_t>() > 3072);
    for (const char* k : {"busy", "stall", "starve"}) CHECK(j["stages"]["filter"].contains(k));
    CHECK(j["cache"]["hits"].get<std::uint64_t>() + j["cache"]["misses"].get<std::uint64_t>() > 0);
    for (const char* k : {"p50", "p90", "p99", "max"}) CHECK(j["latency"].contains(k));

    for (const char* bad : {"5:2", "abc", "1:", "-1:4", "3"}) {
        const auto e = run_cli(
            {"render", scene, "-o", exr, "-q", "--vcd", dir.file("w.vcd"), "--vcd-window", bad});
        INFO(bad << ": " << e.err);
        CHECK(e.code == 2);
        CHECK(e.err.find("--vcd-window") != std::string::npos);
        CHECK(e.err.find(bad) != std::string::npos);
    }
    const auto s = run_cli({"render", scene, "-o", exr, "-q", "--set", "memory.latency=x"});
    CHECK(s.code == 2);
    CHECK(s.err.find("memory.latency=x") != std::string::npos);
    // --set changes the timing: a zero-latency memory is faster.
    const auto fast =
        run_cli({"render", scene, "-o", exr, "-q", "--set", "memory.latency=0", "--stats", json});
    REQUIRE(fast.code == 0);
    CHECK(nlohmann::json::parse(read_all(json))["cycles"] < j["cycles"]);
}

TEST_CASE("timing: texsim trace --timing adds a timing record per pixel") {
    TempDir dir;
    const std::string out = dir.file("t.trace");
    const auto r = run_cli(
        {"trace", source_path("scenes/regress/plane_checker.json"), "-o", out, "-q", "--timing"});
    REQUIRE(r.code == 0);
    const std::string t = read_all(out);
    CHECK(t.find("stage timing issue:u32.0 retire:u32.0\n") != std::string::npos);
    CHECK(t.find("\n0 0 timing issue=00000000 retire=") != std::string::npos);
}

namespace {

// A small VCD reader: checks the structure the IEEE 1364 grammar asks for and returns the
// times and identifiers it saw.
struct VcdParse {
    std::map<std::string, int> widths; // identifier → width
    std::vector<std::uint64_t> times;
    std::size_t changes = 0;
    std::set<std::string> names;
    int scopes_open = 0, max_depth = 0;
    bool timescale = false, enddefinitions = false, dumpvars = false;
};

VcdParse parse_vcd(const std::string& text) {
    VcdParse p;
    std::istringstream in(text);
    std::string tok;
    bool defs = true;
    std::vector<std::string> scope;
    while (in >> tok) {
        if (defs) {
            if (tok == "$timescale" || tok == "$date" || tok == "$version" || tok == "$comment") {
                p.timescale = p.timescale || tok == "$timescale";
                while (in >> tok && tok != "$end") {
                }
            } else if (tok == "$scope") {
                std::string kind, name, end;
                in >> kind >> name >> end;
                REQUIRE(end == "$end");
                scope.push_back(name);
                ++p.scopes_open;
                p.max_depth = std::max(p.max_depth, int(scope.size()));
            } else if (tok == "$upscope") {
                in >> tok;
                REQUIRE(tok == "$end");
                REQUIRE(!scope.empty());
                scope.pop_back();
            } else if (tok == "$var") {
                std::string type, id, name, t;
                int width = 0;
                in >> type >> width >> id >> name;
                while (in >> t && t != "$end") {
                } // optional [msb:lsb]
                REQUIRE(type == "wire");
                REQUIRE(width >= 1);
                for (char c : id) REQUIRE((c >= 33 && c <= 126));
                REQUIRE(p.widths.count(id) == 0); // declared once
                p.widths[id] = width;
                std::string full;
                for (const auto& s : scope) full += s + ".";
                REQUIRE(p.names.insert(full + name).second);
            } else if (tok == "$enddefinitions") {
                in >> tok;
                REQUIRE(tok == "$end");
                REQUIRE(scope.empty());
                p.enddefinitions = true;
                defs = false;
            } else {
                FAIL("unexpected token in the header: " << tok);
            }
            continue;
        }
        if (tok == "$dumpvars") {
            p.dumpvars = true;
        } else if (tok == "$end") {
        } else if (tok[0] == '#') {
            const std::uint64_t t = std::stoull(tok.substr(1));
            if (!p.times.empty()) REQUIRE(t > p.times.back()); // times increase
            p.times.push_back(t);
        } else if (tok[0] == 'b') {
            for (char c : tok.substr(1)) REQUIRE((c == '0' || c == '1'));
            std::string id;
            in >> id;
            REQUIRE(p.widths.count(id) == 1);
            REQUIRE(int(tok.size()) - 1 <= p.widths[id]);
            ++p.changes;
        } else if (tok[0] == '0' || tok[0] == '1') {
            const std::string id = tok.substr(1);
            REQUIRE(p.widths.count(id) == 1);
            REQUIRE(p.widths[id] == 1);
            ++p.changes;
        } else {
            FAIL("unexpected token in the value changes: " << tok);
        }
    }
    return p;
}

} // namespace

TEST_CASE("timing: --vcd writes a well-formed VCD of the requested window") {
    CHECK(timing::VcdWriter::identifier(0) == "!");
    CHECK(timing::VcdWriter::identifier(93) == "~");
    CHECK(timing::VcdWriter::identifier(94) == "!\"");
    TempDir dir;
    const std::string vcd = dir.file("w.vcd");
    const auto r = run_cli({"render", source_path("scenes/regress/plane_contour.json"), "-o",
                            dir.file("o.exr"), "-q", "--vcd", vcd, "--vcd-window", "100:299"});
    INFO(r.err);
    REQUIRE(r.code == 0);
    const VcdParse p = parse_vcd(read_all(vcd));
    CHECK(p.timescale);
    CHECK(p.enddefinitions);
    CHECK(p.dumpvars);
    CHECK(p.max_depth == 2);
    for (const char* n :
         {"texsim.clk", "texsim.tag.valid", "texsim.tag.ready", "texsim.read.x", "texsim.filter.y",
          "texsim.cache.hit", "texsim.filter_level", "texsim.contour.valid"})
        CHECK(p.names.count(n) == 1);
    // Two VCD times per cycle (clock high at 2t, low at 2t + 1), cycles 100 … 299, and the
    // closing time stamp.
    REQUIRE(!p.times.empty());
    CHECK(p.times.front() == 200);
    CHECK(p.times.back() == 2 * 299 + 2);
    CHECK(p.times.size() == 2 * 200 + 1);
    CHECK(p.changes > 400);

    // gtkwave's converter must read it too, when installed (scripts/setup.sh installs it).
    if (std::system("command -v vcd2fst > /dev/null 2>&1") == 0) {
        const std::string cmd = "vcd2fst '" + vcd + "' '" + dir.file("w.fst") + "' > '" +
                                dir.file("vcd2fst.log") + "' 2>&1";
        CHECK(std::system(cmd.c_str()) == 0);
        CHECK(std::filesystem::file_size(dir.file("w.fst")) > 0);
        // … and its FST, converted back, declares the same variables.
        const std::string back =
            "fst2vcd '" + dir.file("w.fst") + "' > '" + dir.file("back.vcd") + "' 2> /dev/null";
        CHECK(std::system(back.c_str()) == 0);
        const std::string text = read_all(dir.file("back.vcd"));
        std::size_t vars = 0;
        for (std::size_t at = text.find("$var"); at != std::string::npos;
             at = text.find("$var", at + 1))
            ++vars;
        CHECK(vars == p.widths.size());
    } else {
        MESSAGE("vcd2fst (gtkwave) not installed: VCD checked by the parser only");
    }
}

TEST_CASE("timing: two_ellipsoids takes more cycles at volume.cordic_iterations = 24 than at 8") {
    // The ellipsoids are mapped spherically: the mapping unit's CORDICs are busy ⌈24/2⌉ = 12
    // cycles a pixel at 24 iterations (II 12, latency 2 + 8 + 12 = 22) and ⌈8/2⌉ = 4 at 8
    // (II max(4, 8) = 8, the square root's; latency 14): docs/timing.md "Free forms".
    TempDir dir;
    const std::string scene = source_path("scenes/regress/two_ellipsoids.json");
    const std::string exr = dir.file("out.exr"), json = dir.file("stats.json");
    std::uint64_t cycles[2] = {};
    const char* sets[2] = {"volume.cordic_iterations=8", "volume.cordic_iterations=24"};
    for (int k = 0; k < 2; ++k) {
        const auto r = run_cli(
            {"render", scene, "-o", exr, "-q", "--timing", "--stats", json, "--set", sets[k]});
        INFO(sets[k] << ": " << r.out << r.err);
        REQUIRE(r.code == 0);
        cycles[k] = nlohmann::json::parse(read_all(json))["cycles"].get<std::uint64_t>();
    }
    MESSAGE("two_ellipsoids: " << cycles[0] << " cycles at 8 CORDIC iterations, " << cycles[1]
                               << " at 24");
    CHECK(cycles[1] > cycles[0]);
}
