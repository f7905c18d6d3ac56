// `texsim sweep` (docs/accuracy.md): the Pareto front, PSNR and the cartesian product on
// hand-made inputs, and a tiny real sweep: its CSV's shape, its default point against the
// testbench's own ErrorStats and timing run, and bad --vary values.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <doctest/doctest.h>

#include "sweep/sweep.hpp"
#include "sweep/sweep_math.hpp"
#include "test_util.hpp"
#include "testbench/testbench.hpp"
#include "texsim/config.hpp"
#include "texsim/scene.hpp"
#include "timing/frame_timing.hpp"

using namespace texsim;
using namespace texsim::sweep;
using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;

namespace {

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> out;
    std::string field;
    std::istringstream s(line);
    while (std::getline(s, field, sep)) out.push_back(field);
    if (!line.empty() && line.back() == sep) out.push_back("");
    return out;
}

struct Csv {
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    std::vector<std::size_t> row_sizes;
};

Csv read_csv(const std::string& path) {
    std::ifstream in(path);
    Csv c;
    std::string line;
    REQUIRE(std::getline(in, line));
    c.header = split(line, ',');
    while (std::getline(in, line)) {
        const auto f = split(line, ',');
        c.row_sizes.push_back(f.size());
        std::map<std::string, std::string> row;
        for (std::size_t k = 0; k < f.size() && k < c.header.size(); ++k) row[c.header[k]] = f[k];
        c.rows.push_back(row);
    }
    return c;
}

std::string column(const std::string& stat_name) {
    std::string s = stat_name;
    for (char& ch : s)
        if (ch == ' ') ch = '_';
    return s;
}

} // namespace

TEST_CASE("Pareto front of hand-made points") {
    // (error, cost). By hand: A(4,1) is the cheapest; B(2,2) is better than A in error;
    // C(3,3) is dominated by B (worse in both); D(1,5) is the most accurate; E(1,6) is
    // dominated by D (same error, dearer); F(2,2) equals B, so neither dominates the other;
    // G(5,1) is dominated by A (same cost, worse error). Front by cost: A, B, F, D.
    const std::vector<ParetoPoint> pts = {{4, 1}, {2, 2}, {3, 3}, {1, 5}, {1, 6}, {2, 2}, {5, 1}};
    CHECK(pareto_front(pts) == std::vector<std::size_t>{0, 1, 5, 3});
    CHECK(pareto_front({}).empty());
    CHECK(pareto_front({{7, 7}}) == std::vector<std::size_t>{0});
    // A NaN error (a stage no pixel reached) is never on the front and dominates nothing.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK(pareto_front({{nan, 0}, {3, 2}}) == std::vector<std::size_t>{1});
}

TEST_CASE("Pareto front on three axes, by hand") {
    // (error, latency, area). By hand: G is the most accurate, A and B (equal) the next, C the
    // fastest at error 2, E the smallest, I the fastest of all; D is C with more area, F is E
    // slower, H is A less accurate: each dominated by the point named. A NaN is never on the
    // front. Sorted by error, then latency, then area, then index: G, A, B, C, E, I.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<std::vector<double>> pts = {
        {1, 10, 100},   // A
        {1, 10, 100},   // B = A: neither dominates the other
        {2, 5, 100},    // C
        {2, 5, 120},    // D: dominated by C (same error and latency, more area)
        {3, 5, 50},     // E
        {3, 6, 50},     // F: dominated by E (slower)
        {0.5, 20, 200}, // G
        {2, 10, 100},   // H: dominated by A (less accurate)
        {4, 4, 300},    // I
        {nan, 1, 1}};   // J
    CHECK(pareto_front_axes(pts) == std::vector<std::size_t>{6, 0, 1, 2, 4, 8});
    // Without the area axis: E is dominated by C (2 < 3 at latency 5), D ties C and stays.
    std::vector<std::vector<double>> two;
    for (const auto& p : pts) two.push_back({p[0], p[1]});
    CHECK(pareto_front_axes(two) == std::vector<std::size_t>{6, 0, 1, 2, 3, 8});
    // One axis: the minima, all of them.
    CHECK(pareto_front_axes({{3}, {1}, {1}, {2}}) == std::vector<std::size_t>{1, 2});
    CHECK(pareto_front_axes({}).empty());
    CHECK_THROWS_AS(pareto_front_axes({{1, 2}, {1, 2, 3}}), std::invalid_argument);
}

TEST_CASE("texsim pareto: a CSV's front on three columns, and bad input") {
    TempDir tmp;
    const std::string csv = tmp.file("points.csv");
    // The rows of the test above, A … E, with a label column and an empty (unreached) cell.
    std::ofstream(csv) << "name,error,latency,area\nA,1,10,100\nB,1,10,100\nC,2,5,100\n"
                          "D,2,5,120\nE,3,5,50\nK,,1,1\nL,inf,1,1\n";
    auto r = run_cli({"pareto", csv, "--axis", "error", "--axis", "latency", "--axis", "area",
                      "--column", "front3"});
    INFO(r.err);
    REQUIRE(r.code == 0);
    // L (infinite error) is the fastest and smallest: on the front; K (empty error) never.
    CHECK(r.out == "name,error,latency,area,front3\nA,1,10,100,1\nB,1,10,100,1\n"
                   "C,2,5,100,1\nD,2,5,120,0\nE,3,5,50,1\nK,,1,1,0\nL,inf,1,1,1\n");

    r = run_cli({"pareto", csv, "--axis", "cells"});
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find(csv + ": no column 'cells'") != std::string::npos);
    std::ofstream(csv) << "error,area\n1,2\n1,x\n";
    r = run_cli({"pareto", csv, "--axis", "error", "--axis", "area"});
    CHECK(r.code == 2);
    CHECK(r.err.find(csv + ":3: column area: 'x' is not a number") != std::string::npos);
    std::ofstream(csv) << "error,area\n1,2,3\n";
    r = run_cli({"pareto", csv, "--axis", "error"});
    CHECK(r.code == 2);
    CHECK(r.err.find(csv + ":2: 3 cells, the header has 2") != std::string::npos);
}

TEST_CASE("cartesian product: first axis slowest") {
    using V = std::vector<std::vector<std::size_t>>;
    CHECK(cartesian_product({2, 3}) == V{{0, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 1}, {1, 2}});
    CHECK(cartesian_product({1}) == V{{0}});
    CHECK(cartesian_product({2, 0}).empty());
    CHECK(cartesian_product({}) == V{{}});
}

TEST_CASE("PSNR of known images") {
    // One LSB off in every R, G, B of every pixel: MSE = 1, PSNR = 20·log10(255) exactly.
    Psnr one;
    for (int i = 0; i < 100; ++i) one.add({10, 20, 30, 40}, {11, 19, 31, 200}); // alpha ignored
    CHECK(one.samples() == 300);
    CHECK(one.mse() == 1.0);
    CHECK(one.db() == 20.0 * std::log10(255.0));

    // Equal images: infinite PSNR.
    Psnr same;
    same.add({1, 2, 3, 4}, {1, 2, 3, 99});
    CHECK(std::isinf(same.db()));
    CHECK(std::isinf(Psnr{}.db()));

    // Two pixels, only one R off by 3: MSE = 9 / 6 = 1.5, PSNR = 10·log10(255² / 1.5).
    Psnr mixed;
    mixed.add({100, 100, 100, 255}, {103, 100, 100, 255});
    mixed.add({0, 0, 0, 0}, {0, 0, 0, 0});
    CHECK(mixed.mse() == 1.5);
    CHECK(mixed.db() == doctest::Approx(10.0 * std::log10(65025.0 / 1.5)).epsilon(1e-12));
}

TEST_CASE("look-up table bits") {
    HardwareConfig c; // defaults: seeds 2^7 × 10, log2 table (2^6 + 1) × 12
    CHECK(table_bits(c) == 128 * 10 + 65 * 12);
}

TEST_CASE("a tiny real sweep: CSV shape, the default point equals the testbench's") {
    TempDir tmp;
    const std::string scene = source_path("scenes/regress/plane_checker.json");
    const std::string dir = tmp.file("out/nested");
    const auto r = run_cli({"sweep", scene, "--vary", "persp.newton_steps=1,2", "--vary",
                            "trilinear.guard_bits=4,0", "-o", dir, "--jobs", "2"});
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK(std::filesystem::exists(dir + "/sweep.svg"));
    for (const auto& e : std::filesystem::directory_iterator(dir))
        CHECK(e.path().filename().string().find(".tmp") == std::string::npos);

    const Csv csv = read_csv(dir + "/sweep.csv");
    REQUIRE(csv.rows.size() == 4);
    REQUIRE(csv.header.size() > 2);
    CHECK(csv.header[0] == "persp.newton_steps");
    CHECK(csv.header[1] == "trilinear.guard_bits");
    for (std::size_t n : csv.row_sizes) CHECK(n == csv.header.size());
    // First knob slowest, each knob's values in the order given.
    const std::vector<std::pair<std::string, std::string>> order = {
        {"1", "4"}, {"1", "0"}, {"2", "4"}, {"2", "0"}};
    for (std::size_t i = 0; i < 4; ++i) {
        CHECK(csv.rows[i].at("persp.newton_steps") == order[i].first);
        CHECK(csv.rows[i].at("trilinear.guard_bits") == order[i].second);
        CHECK(csv.rows[i].at("default") == (i == 2 ? "1" : "0"));
    }
    for (const char* name : {"psnr_db", "cycles_per_pixel", "latency_cycles", "trilinear_e2e_max",
                             "trilinear_e2e_mean", "pareto"})
        CHECK(csv.rows[0].count(name) == 1);
    CHECK(csv.rows[0].count("sim_seconds") == 0); // the wall clock only with --wall-clock

    // The default point against `texsim render`'s path: run_frame with a StatsSink, and the
    // timing model's own run of the same scene.
    const Scene s = load_scene(scene);
    const Pipeline p(s);
    StatsSink stats(p);
    run_frame(p, {&stats}, nullptr);
    const auto& def = csv.rows[2];
    for (const ErrorStat& e : stats.stats.stats()) {
        INFO(e.name);
        CHECK(def.at(column(e.name) + "_count") == std::to_string(e.count));
        if (e.count == 0) {
            CHECK(def.at(column(e.name) + "_max").empty());
            continue;
        }
        CHECK(std::strtod(def.at(column(e.name) + "_max").c_str(), nullptr) == e.max);
        CHECK(std::strtod(def.at(column(e.name) + "_mean").c_str(), nullptr) == e.mean());
    }
    CHECK(stats.stats.find("trilinear e2e")->count > 0);
    const timing::FrameTiming t = timing::run_frame_timing(p);
    CHECK(def.at("cycles") == std::to_string(t.stats.cycles));
    CHECK(def.at("pixels") == std::to_string(s.camera.width * s.camera.height));

    // A non-empty sweep has a non-empty front.
    std::size_t on_front = 0;
    for (const auto& row : csv.rows) on_front += row.at("pareto") == "1";
    CHECK(on_front >= 1);
}

TEST_CASE("bad --vary values: exit 2, the knob named, no output") {
    TempDir tmp;
    const std::string scene = source_path("scenes/regress/plane_checker.json");
    struct Bad {
        std::string vary, expect;
    };
    for (const Bad& b :
         {Bad{"persp.newton_steps=1,9", "persp.newton_steps"},
          Bad{"persp.newton_steps=1,-1", "out of range"}, Bad{"lod.distance=z,far", "far"},
          Bad{"lod.bogus=1", "lod.bogus"}, Bad{"trilinear.guard_bits=", "trilinear.guard_bits"},
          Bad{"trilinear.guard_bits=2,2", "listed twice"}}) {
        const std::string dir = tmp.file("bad");
        const auto r = run_cli({"sweep", scene, "--vary", b.vary, "-o", dir});
        INFO(b.vary, " → ", r.err);
        CHECK(r.code == 2);
        CHECK(r.err.find(b.expect) != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir + "/sweep.csv"));
        CHECK_FALSE(std::filesystem::exists(dir));
    }
    // A knob both fixed and varied, and a knob varied twice.
    auto r = run_cli({"sweep", scene, "--vary", "persp.seed_bits=8,9", "--set",
                      "persp.seed_bits=10", "-o", tmp.file("bad")});
    CHECK(r.code == 2);
    CHECK(r.err.find("persp.seed_bits") != std::string::npos);
    r = run_cli({"sweep", scene, "--vary", "persp.seed_bits=8", "--vary", "persp.seed_bits=9", "-o",
                 tmp.file("bad")});
    CHECK(r.code == 2);
    CHECK(r.err.find("varied twice") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(tmp.file("bad")));
}

TEST_CASE("sweep --help lists every knob with its unit, default and range") {
    const auto r = run_cli({"sweep", "--help"});
    CHECK(r.code == 0);
    const std::size_t table = r.out.find("Knobs (");
    REQUIRE(table != std::string::npos);
    for (const KnobInfo& k : knobs()) {
        INFO(k.name());
        const std::size_t at = r.out.find(k.name() + " ", table);
        REQUIRE(at != std::string::npos);
        const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
        const std::string range = k.choices.empty()
                                      ? std::to_string(k.min) + ".." + std::to_string(k.max)
                                      : std::string(k.choices);
        CHECK(line.find(" " + k.value_name(k.def) + " ") != std::string::npos);
        CHECK(line.find(range) != std::string::npos);
        CHECK(line.find(std::string(k.unit)) != std::string::npos);
        CHECK(line.find(std::string(k.doc)) != std::string::npos);
    }
}
