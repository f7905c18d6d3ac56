// `texsim config`: the hardware configuration's knobs and their defaults.
#include <ostream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "texsim/config.hpp"
#include "texsim/scene.hpp"

namespace texsim::cli {

void add_config_command(CLI::App& app, std::vector<Command>& commands) {
    auto* sub = app.add_subcommand("config", "Show the hardware configuration: every knob with "
                                             "its unit, default and range");
    auto dump = std::make_shared<bool>(false);
    auto scene = std::make_shared<std::string>();
    auto file = std::make_shared<std::string>();
    auto markdown = std::make_shared<bool>(false);
    sub->add_flag("--markdown", *markdown,
                  "Print the knob table as Markdown (the table of docs/configuration.md)");
    sub->add_flag("--dump", *dump,
                  "Print the configuration as JSON (the defaults, or the --scene's/--file's), "
                  "usable as a configuration file");
    sub->add_option("--scene", *scene, "Take the configuration of this scene file");
    sub->add_option("--file", *file, "Take this configuration file");
    commands.push_back({sub, [=](std::ostream& out, std::ostream&) {
                            HardwareConfig c;
                            if (!scene->empty()) c = load_scene(*scene).hardware;
                            if (!file->empty()) c = load_config_file(*file);
                            if (*markdown) {
                                print_knob_markdown(out);
                            } else if (*dump) {
                                out << to_json(c).dump(2) << "\n";
                            } else {
                                print_knob_table(out);
                                out << "config hash " << hash_hex(config_hash(c)) << "\n";
                            }
                            return 0;
                        }});
}

} // namespace texsim::cli
