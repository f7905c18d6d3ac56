// `texsim regress MANIFEST` (docs/regression.md "Manifests, --jobs and Slurm"): every item of a
// manifest (a scene, the trace arguments, the expected trace) traced and diffed as a task of its
// own, locally (--jobs N processes) or on Slurm (one job array, a task per item), with retries
// of tasks that are killed or fail, and one summary and JUnit XML of the results.
//
// A task is `texsim regress MANIFEST --out DIR --task I --attempt K`: it traces task I's item
// to DIR/traces/NAME.trace.zst, diffs it against the expected trace (DIR/diffs/NAME.txt) and
// publishes DIR/results/NAME.json under the output rules (written whole, renamed into place);
// a band K of a sharded item traces its rows (`trace --band K/N`) to NAME.band-K.trace.zst and
// publishes NAME.band-K.json, and the collector joins the bands and diffs them. The collector
// counts a task done only when its file exists with its attempt number, so a task killed at
// any point is run again and no result is counted twice.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace texsim::regress {

struct Item {
    std::string name;              // [A-Za-z0-9_.-]+, unique in the manifest
    std::string scene;             // absolute (the manifest's relative paths are from its folder)
    std::string expected;          // the expected trace, plain or .zst; absolute
    std::vector<std::string> args; // `texsim trace` options, e.g. --timing
    std::string simd;              // --simd for the task ("" the default target)
    int shards = 1; // the frame split into this many row bands, a task each (`trace --band`)
};

// A task of the regression: an item, or one row band of a sharded item.
struct Task {
    std::size_t item = 0;
    int band = -1; // −1: the whole item
};

struct Manifest {
    std::string file;
    int retries = 2; // runs of a task after its first that was killed or failed
    // The items listed, then those of each product (scenes × configurations × knob values).
    std::vector<Item> items;
    std::vector<Task> tasks; // the items' tasks in order, a band each of a sharded item
};

// InputError naming the file, the JSON path and the bad value.
Manifest load_manifest(const std::string& path);

struct Options {
    std::string out_dir;
    int jobs = 1;            // local tasks at once
    bool slurm = false;      // one sbatch job array instead of local processes
    std::string sbatch_args; // extra sbatch options, split at spaces (resources per task)
    bool rerun_failed = false;
};

// Runs the regression; 0 every item passed, 1 some item differs or failed for good.
int run(const Manifest& m, const Options& o, std::ostream& out, std::ostream& err);

// One task: task `index` of m.tasks, attempt `attempt`. 0 once its result is published.
int run_task(const Manifest& m, std::size_t index, int attempt, const std::string& out_dir,
             std::ostream& err);

} // namespace texsim::regress
