// `texsim sweep` (docs/accuracy.md): a scene rendered once per point of the cartesian product
// of some knobs' values, each point through the functional model and the timing model in one
// pass; per point the per-stage error (ErrorStats), the PSNR of the final image, cycles per
// pixel, pipeline latency, look-up table storage and the wall-clock time. Writes
// DIR/sweep.csv and DIR/sweep.svg (error against cost, the Pareto front marked).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "testbench/error_stats.hpp"
#include "texsim/config.hpp"

namespace texsim::sweep {

// One --vary: a knob and the values it takes, in the order given.
struct VariedKnob {
    const KnobInfo* knob = nullptr;
    std::vector<std::int64_t> values;
};

// Parses "group.key=V1,V2,…" (each value checked against the knob's range or choices);
// InputError naming the option, the knob and the value.
VariedKnob parse_vary(const std::string& text);

struct SweepOptions {
    std::string scene;
    std::vector<std::string> vary; // "KNOB=V1,V2,…"
    std::vector<std::string> sets; // "KNOB=VALUE", applied to the scene's configuration
    std::string out_dir;
    int divide = 1;                          // the camera's resolution divided by this
    int jobs = 1;                            // points simulated at once
    std::string error = "trilinear_e2e_max"; // the plot's error axis: a CSV error column
    std::string cost = "cycles_per_pixel";   // the plot's cost axis: cycles_per_pixel, latency
    bool wall_clock = false; // the CSV's sim_seconds column (the one value that is not the same
                             // bytes from run to run)
    // On Slurm: one job array, a task per point (each `texsim sweep … --point I`, writing
    // DIR/points/I.json), the points without a result submitted again up to `retries` times;
    // the outputs are then made from the points as a local sweep makes them, the same bytes.
    bool slurm = false;
    std::string sbatch_args; // extra sbatch options, split at spaces
    int retries = 2;
    long point = -1; // ≥ 0: (a task) only this point, written to DIR/points/POINT.json
    int attempt = 1; // the task's attempt, recorded in its point file
};

// At most this many points (the product of the --vary lists) in one sweep; more is refused
// before anything runs (each point is a whole frame).
constexpr std::uint64_t kMaxSweepPoints = 100000;

struct StageError {
    std::string column; // "trilinear_e2e": the ErrorStat's name, spaces as '_'
    std::size_t count = 0;
    double max = 0, mean = 0; // LSB
};

struct PointResult {
    std::vector<std::int64_t> values; // of the varied knobs, in --vary order
    HardwareConfig config;
    std::vector<StageError> errors; // every ErrorStat, in ErrorStats order
    double psnr_db = 0;             // final colour vs the end-to-end golden (sweep_math.hpp)
    // Fraction of the checked pixels inside the precision rules of each profile (sim/verify,
    // docs/verifier.md): vulkan, d3d11.
    double vulkan_conform = 1, d3d11_conform = 1;
    std::uint64_t pixels = 0, cycles = 0;
    double cycles_per_pixel = 0;
    std::uint64_t latency = 0; // max over the pixels of TimingModel::unloaded_latency
    double latency_mean = 0;   // mean of retire − issue (with stalls and misses)
    std::uint64_t table_bits = 0;
    double seconds = 0; // wall clock of the point
    bool is_default = false, on_front = false;
};

// Bits of the two look-up ROMs: 2^persp.seed_index_bits × persp.seed_bits (reciprocal seeds)
// + (2^lod.log2_table_bits + 1) × lod.log2_frac_bits (log2 mantissa), fraction bits only.
std::uint64_t table_bits(const HardwareConfig& c);

// The columns the error axis (`--error`) may name: every stat's NAME_max and NAME_mean
// ("trilinear_e2e_max", …), and inv_psnr (1 / psnr_db).
std::vector<std::string> error_columns(const ErrorStats& stats);

// Runs the sweep (progress on `progress`) and writes DIR/sweep.csv and DIR/sweep.svg.
// Everything is checked before the first point runs; outputs go through temporaries renamed
// at the end, so an error leaves neither file (nor a new DIR) behind.
std::vector<PointResult> run_sweep(const SweepOptions& o, std::ostream& progress);

// The CSV: a header row, then one row per point: the varied knobs (value names), then every
// StageError's _count, _max and _mean, psnr_db, vulkan_conform, d3d11_conform, pixels, cycles,
// cycles_per_pixel, latency_cycles, latency_mean_cycles, table_bits, sim_seconds (only
// `with_seconds`), default, pareto.
std::string to_csv(const std::vector<VariedKnob>& axes, const std::vector<PointResult>& points,
                   bool with_seconds = false);

} // namespace texsim::sweep
