// `texsim sweep SCENE --vary KNOB=V1,V2,… -o DIR`: accuracy against cost over a cartesian
// product of knob values (sim/sweep, docs/accuracy.md).
#include <ostream>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/option_ranges.hpp"
#include "sweep/sweep.hpp"
#include "texsim/config.hpp"

namespace texsim::cli {

void add_sweep_command(CLI::App& app, std::vector<Command>& commands) {
    auto* sub = app.add_subcommand(
        "sweep", "Render a scene at every point of a cartesian product of knob values; per point "
                 "the per-stage max and mean error (LSB), the PSNR of the final image, cycles "
                 "per pixel, pipeline latency and simulation time. Writes DIR/sweep.csv and "
                 "DIR/sweep.svg (error against cost, Pareto front marked; docs/accuracy.md)");
    auto o = std::make_shared<sweep::SweepOptions>();
    sub->add_option("SCENE", o->scene, "Scene file (JSON)")->required();
    sub->add_option("--vary", o->vary,
                    "KNOB=V1,V2,...: a knob and the values it takes (integers, or the knob's "
                    "choice names); repeatable, the points are the cartesian product")
        ->required();
    sub->add_option("-o,--output", o->out_dir, "Folder for sweep.csv and sweep.svg (created)")
        ->required();
    sub->add_option("--set", o->sets,
                    "Fix a knob for every point, KNOB=VALUE (e.g. memory.latency=0); repeatable");
    sub->add_option("--divide", o->divide, "Divide the scene's resolution by this")
        ->capture_default_str()
        ->check(within(kDivide));
    sub->add_option("--jobs", o->jobs, "Points simulated at once (threads)")
        ->capture_default_str()
        ->check(within(kJobs));
    sub->add_flag("--wall-clock", o->wall_clock,
                  "Add the sim_seconds column (each point's wall clock) to sweep.csv; without it "
                  "the same command writes the same bytes");
    sub->add_option("--error", o->error,
                    "The plot's error axis and the front's: a CSV column STAGE_max or "
                    "STAGE_mean, or inv_psnr (1/PSNR)")
        ->capture_default_str();
    sub->add_option("--cost", o->cost,
                    "The plot's cost axis and the front's: cycles_per_pixel or latency")
        ->capture_default_str();
    sub->add_flag("--slurm", o->slurm,
                  "Run the points as one Slurm job array (sbatch --wait), a task per point; the "
                  "outputs are the bytes of a local sweep (DIR must be on a shared file system)");
    sub->add_option("--sbatch-args", o->sbatch_args,
                    "Extra sbatch options for every task, e.g. \"--cpus-per-task=1 --mem=2G\"");
    sub->add_option("--retries", o->retries,
                    "With --slurm: how many more rounds the points without a result get")
        ->capture_default_str()
        ->check(within(kSweepRetries));
    sub->add_option("--point", o->point, "(internal) run point I alone, a task of --slurm")
        ->check(within(kSweepPoint));
    sub->add_option("--attempt", o->attempt, "(internal) the task's attempt number")
        ->check(within(kRegressAttempt));
    // The knob list comes from TEXSIM_KNOBS (config.hpp), like `texsim config`.
    std::ostringstream knobs;
    knobs << "\nKnobs (KNOB for --vary and --set; `texsim config` prints the same table):\n";
    print_knob_table(knobs);
    sub->footer(knobs.str());
    commands.push_back({sub, [o](std::ostream& out, std::ostream& err) {
                            const auto points = sweep::run_sweep(*o, err);
                            if (o->point >= 0) return 0; // a task: its point file alone
                            out << "wrote " << o->out_dir << "/sweep.csv and " << o->out_dir
                                << "/sweep.svg (" << points.size() << " points)\n";
                            return 0;
                        }});
}

} // namespace texsim::cli
