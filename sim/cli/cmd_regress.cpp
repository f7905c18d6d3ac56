// `texsim regress MANIFEST --out DIR [--jobs N | --slurm]`: a manifest's items traced and
// diffed as tasks, locally or as one Slurm job array, retried by policy (sim/regress).
#include "cli/commands.hpp"
#include "cli/option_ranges.hpp"
#include "regress/regress.hpp"

namespace texsim::cli {

void add_regress_command(CLI::App& app, std::vector<Command>& commands) {
    auto* sub = app.add_subcommand(
        "regress", "Run a regression manifest (scenes × trace options × expected traces, "
                   "docs/regression.md): every item traced and diffed as a task of its own, "
                   "locally or as one Slurm job array; tasks that are killed or fail are run "
                   "again (the manifest's retries). Writes DIR/summary.txt, DIR/junit.xml, "
                   "DIR/results/, DIR/traces/ (.zst), DIR/diffs/. Exit 0 all passed, 1 not, "
                   "2 error");
    auto o = std::make_shared<regress::Options>();
    auto manifest = std::make_shared<std::string>();
    auto task = std::make_shared<std::size_t>(0);
    auto attempt = std::make_shared<int>(1);
    sub->add_option("MANIFEST", *manifest, "Manifest file (JSON)")->required();
    sub->add_option("--out", o->out_dir, "Folder for the results (created)")->required();
    sub->add_option("--jobs", o->jobs, "Local tasks at once")
        ->capture_default_str()
        ->check(within(kJobs));
    sub->add_flag("--slurm", o->slurm, "Run the tasks as one Slurm job array (sbatch --wait)");
    sub->add_option("--sbatch-args", o->sbatch_args,
                    "Extra sbatch options for every task, e.g. \"--cpus-per-task=2 --mem=2G\"");
    sub->add_flag("--rerun-failed", o->rerun_failed,
                  "Keep the items that passed in DIR's previous run; run only the others");
    auto* task_opt = sub->add_option(
        "--task", *task, "(internal) run task I (an item, or a band of a sharded item)");
    sub->add_option("--attempt", *attempt, "(internal) the task's attempt number")
        ->check(within(kRegressAttempt));
    commands.push_back({sub, [=](std::ostream& out, std::ostream& err) {
                            const regress::Manifest m = regress::load_manifest(*manifest);
                            if (task_opt->count() > 0)
                                return regress::run_task(m, *task, *attempt, o->out_dir, err);
                            return regress::run(m, *o, out, err);
                        }});
}

} // namespace texsim::cli
