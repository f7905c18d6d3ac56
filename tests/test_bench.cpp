// `texsim bench` prints every row with its rate and ratio, and the OpenImageIO line (issue 7).
// Rates are not asserted (speed is measured by the benchmark, never by a timed test); this
// checks the rows are there, measured (non-zero), and that OpenImageIO really ran.
#include <doctest/doctest.h>

#include <sstream>

#include "test_util.hpp"

using texsim::testing::run_cli;
using texsim::testing::source_path;

namespace {

// The rate (M lookups/s, per thread) in the line starting with `row`; −1 if absent.
double rate_of(const std::string& out, const std::string& row) {
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind(row, 0) != 0) continue;
        std::istringstream f(line.substr(40));
        double r = -1;
        f >> r;
        return r;
    }
    return -1;
}

} // namespace

TEST_CASE("texsim bench prints every row, each ratio and the OpenImageIO line") {
    const auto r = run_cli({"bench", source_path("scenes/regress/plane_contour.json"), "--seconds",
                            "0.5", "--rounds", "1", "--threads", "2", "--resolution", "64x48"});
    INFO(r.out << r.err);
    REQUIRE(r.code == 0);
    for (const char* row :
         {"functional, colour only (shade)", "functional, all stage outputs",
          "functional + golden comparison", "timing model (cycle-accurate)",
          "OpenImageIO TextureSystem trilinear", "functional, colour only, 2 threads",
          "functional, colour only, mipmap off"}) {
        INFO(row);
        CHECK(rate_of(r.out, row) > 0);
    }
    // With the contour effect off, plane_contour's colour is the untextured inside colour: no
    // lookups, so the row's figure is its frame time.
    const std::size_t off = r.out.find("functional, colour only, contour off");
    REQUIRE(off != std::string::npos);
    const std::string line = r.out.substr(off, r.out.find('\n', off) - off);
    CHECK(line.find("frame time ") != std::string::npos);
    CHECK(line.find("nan") == std::string::npos);
    CHECK(r.out.find("simulated cycles/s") != std::string::npos);
    CHECK(r.out.find("wall-time scaling") != std::string::npos);
    CHECK(r.out.find("\nOpenImageIO 2.") != std::string::npos);
    CHECK(r.out.find("of it per thread (SPEC §7 target 20x)") != std::string::npos);
}

TEST_CASE("texsim bench rejects a bad resolution with exit 2") {
    const auto r = run_cli(
        {"bench", source_path("scenes/regress/plane_checker.json"), "--resolution", "64by48"});
    CHECK(r.code == 2);
    CHECK(r.err.find("--resolution") != std::string::npos);
}
