// `texsim render` and `texsim trace`: run a scene through the testbench.
#include <optional>
#include <ostream>

#include "cli/commands.hpp"
#include "testbench/testbench.hpp"
#include "texsim/scene.hpp"

namespace texsim::cli {

namespace {

struct RenderArgs {
    std::string scene, exr, trace;
    bool check = false, quiet = false;
};

int render(const RenderArgs& a, std::ostream& out, std::ostream& err) {
    // Outputs are checked before any work starts.
    if (!a.exr.empty()) check_writable(a.exr, true);
    if (!a.trace.empty()) check_writable(a.trace, false);
    const Scene scene = load_scene(a.scene);
    const Pipeline pipeline(scene);
    std::vector<FrameSink*> sinks;
    StatsSink stats(pipeline);
    sinks.push_back(&stats);
    std::optional<ExrSink> exr;
    std::optional<TraceSink> trace;
    if (!a.exr.empty()) sinks.push_back(&exr.emplace(pipeline, a.exr));
    if (!a.trace.empty()) sinks.push_back(&trace.emplace(pipeline, a.trace));
    run_frame(pipeline, sinks, a.quiet ? nullptr : &err);
    if (!a.quiet) stats.stats.print(out);
    const bool ok = stats.stats.passed();
    out << (ok ? "accuracy: all targets met\n" : "accuracy: targets MISSED\n");
    if (!a.exr.empty()) out << "wrote " << a.exr << "\n";
    if (!a.trace.empty()) out << "wrote " << a.trace << "\n";
    return (a.check && !ok) ? 1 : 0;
}

} // namespace

void add_render_commands(CLI::App& app, std::vector<Command>& commands) {
    {
        auto* sub = app.add_subcommand(
            "render", "Render a scene through the bit-exact model and its golden model; write an "
                      "EXR with RGBA plus one channel per stage value and per-stage error, and "
                      "print the per-stage error table");
        auto a = std::make_shared<RenderArgs>();
        sub->add_option("SCENE", a->scene, "Scene file (JSON)")->required();
        sub->add_option("-o,--output", a->exr, "EXR file to write")->required();
        sub->add_option("--trace", a->trace, "Also write the stage trace to this file");
        sub->add_flag("--check", a->check, "Exit 1 if an accuracy target of SPEC §7 is missed");
        sub->add_flag("-q,--quiet", a->quiet, "No progress and no error table");
        commands.push_back(
            {sub, [a](std::ostream& out, std::ostream& err) { return render(*a, out, err); }});
    }
    {
        auto* sub = app.add_subcommand(
            "trace", "Write the stage trace of a scene: one record per pixel per stage, every "
                     "fixed-point field in hex (docs/trace_format.md)");
        auto a = std::make_shared<RenderArgs>();
        sub->add_option("SCENE", a->scene, "Scene file (JSON)")->required();
        sub->add_option("-o,--output", a->trace, "Trace file to write")->required();
        sub->add_flag("--check", a->check, "Exit 1 if an accuracy target of SPEC §7 is missed");
        sub->add_flag("-q,--quiet", a->quiet, "No progress and no error table");
        commands.push_back(
            {sub, [a](std::ostream& out, std::ostream& err) { return render(*a, out, err); }});
    }
}

} // namespace texsim::cli
