// `texsim bench [SCENE]`: the simulator's speed against OpenImageIO (docs/performance.md).
#include <ostream>

#include "bench/bench.hpp"
#include "cli/commands.hpp"
#include "cli/option_ranges.hpp"

namespace texsim::cli {

void add_bench_command(CLI::App& app, std::vector<Command>& commands) {
    auto* sub = app.add_subcommand(
        "bench", "Measure lookups/s of the functional model (with and without golden "
                 "comparison), the timing model (and simulated cycles/s), OpenImageIO's "
                 "TextureSystem on the same lookups, threads, and the cost of each effect");
    auto o = std::make_shared<bench::BenchOptions>();
    sub->add_option("SCENE", o->scene, "Scene file (JSON); default scenes/plane_checker.json");
    sub->add_option("--seconds", o->seconds, "About how long the measurements take (default 10)")
        ->check(within(kBenchSeconds));
    sub->add_option("--rounds", o->rounds, "Rounds; each rate is the median (default 5)")
        ->check(within(kBenchRounds));
    sub->add_option("--threads", o->threads,
                    "Threads of the multi-thread row (default: the hardware's concurrency)")
        ->check(within(kThreads));
    sub->add_option("--resolution", o->resolution, "Override the camera's resolution, WxH");
    commands.push_back({sub, [o](std::ostream& out, std::ostream& err) {
                            return bench::run_bench(*o, out, err);
                        }});
}

} // namespace texsim::cli
