#include "cli/cli.hpp"

#include <exception>
#include <new>
#include <ostream>

#include "cli/commands.hpp"
#include "texsim/error.hpp"
#include "texsim/simd.hpp"

namespace texsim::cli {

int run(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
    CLI::App app{"texsim: cycle-accurate, bit-exact simulator of a texture-mapping unit, with a "
                 "double-precision golden model of every stage",
                 "texsim"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("texsim ") + TEXSIM_VERSION);
    std::string simd;
    app.add_option("--simd", simd,
                   "Run the stages' lane code on this SIMD target (AVX3 or avx512, AVX2, SSE4, "
                   "EMU128; `texsim info` lists this CPU's); default: the best the CPU has, or "
                   "the environment's TEXSIM_SIMD. The outputs are the same bits on every "
                   "target");
    std::vector<Command> commands;
    add_render_commands(app, commands);
    add_info_command(app, commands);
    add_config_command(app, commands);
    add_diff_command(app, commands);
    add_sweep_command(app, commands);
    add_pareto_command(app, commands);
    add_bench_command(app, commands);
    add_verify_command(app, commands);
    add_regress_command(app, commands);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        out << app.help();
        return 0;
    } catch (const CLI::CallForAllHelp&) {
        out << app.help("", CLI::AppFormatMode::All);
        return 0;
    } catch (const CLI::CallForVersion&) {
        out << app.version() << "\n";
        return 0;
    } catch (const CLI::ParseError& e) {
        err << "texsim: " << e.what() << "\n";
        err << "Run with --help for more information.\n";
        return 2;
    }
    try {
        apply_simd_environment();
        if (!simd.empty()) force_simd_target(simd);
    } catch (const InputError& e) {
        err << "texsim: error: " << e.what() << "\n";
        return 2;
    }
    for (const Command& c : commands) {
        if (!c.app->parsed()) continue;
        try {
            return c.action(out, err);
        } catch (const InputError& e) {
            err << "texsim " << c.app->get_name() << ": error: " << e.what() << "\n";
            return 2;
        } catch (const std::bad_alloc&) {
            // Resource exhaustion, not a bug in texsim: said plainly.
            err << "texsim " << c.app->get_name()
                << ": error: out of memory (the run needs more than this machine has)\n";
            return 2;
        } catch (const std::exception& e) {
            err << "texsim " << c.app->get_name() << ": internal error: " << e.what() << "\n";
            return 2;
        }
    }
    return 2;
}

} // namespace texsim::cli
