// `texsim bench`: the speed of the simulator on one scene, every rate measured side by side in
// one process on the same pixel stream, and its ratio to OpenImageIO's TextureSystem doing the
// same lookups (docs/performance.md).
#pragma once

#include <iosfwd>
#include <string>

namespace texsim::bench {

struct BenchOptions {
    std::string scene = "scenes/plane_checker.json";
    std::string resolution; // "WxH" override, empty: the scene's
    double seconds = 10;    // about how long all rounds take together
    int rounds = 5;         // rates are medians over the rounds
    int threads = 0;        // the multi-thread row; 0: default_threads()
};

// Prints the table to `out`, progress to `progress`. Returns 0.
int run_bench(const BenchOptions& o, std::ostream& out, std::ostream& progress);

} // namespace texsim::bench
