// Each subcommand registers its options and the action that runs once parsing succeeded.
#pragma once

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace texsim {
struct Scene;
}

namespace texsim::cli {

using Action = std::function<int(std::ostream& out, std::ostream& err)>;

struct Command {
    CLI::App* app;
    Action action;
};

void add_info_command(CLI::App& app, std::vector<Command>& commands);
void add_config_command(CLI::App& app, std::vector<Command>& commands);
void add_diff_command(CLI::App& app, std::vector<Command>& commands);
void add_render_commands(CLI::App& app, std::vector<Command>& commands);
void add_sweep_command(CLI::App& app, std::vector<Command>& commands);
void add_pareto_command(CLI::App& app, std::vector<Command>& commands);
void add_bench_command(CLI::App& app, std::vector<Command>& commands);
void add_verify_command(CLI::App& app, std::vector<Command>& commands);
void add_regress_command(CLI::App& app, std::vector<Command>& commands);

// --resolution WxH: overrides the scene camera's resolution (InputError on a bad value).
// --set KNOB=VALUE (knobs of `texsim config`) onto the scene's hardware, then the rules between
// knobs; InputError naming the option otherwise.
void apply_sets(Scene& scene, const std::vector<std::string>& sets);
void apply_resolution(Scene& scene, const std::string& value);

} // namespace texsim::cli
