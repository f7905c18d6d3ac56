// The outputs of `texsim sweep`: DIR/sweep.csv and DIR/sweep.svg, written to temporaries and
// renamed into place together.
#pragma once

#include <string>
#include <vector>

#include "sweep/sweep_math.hpp"

namespace texsim::sweep {

// The plot: every point (error against cost), the Pareto front joined by cost, the default
// configuration ringed.
struct SweepPlot {
    std::string title, error_label, cost_label;
    std::vector<ParetoPoint> points;
    std::string label_key;           // what the labels list: "persp.newton_steps, …"
    std::vector<std::string> labels; // each point's knob values: "2, 7"
    std::vector<bool> on_front, is_default;
};

std::string to_svg(const SweepPlot& plot);

// Creates DIR if missing and writes DIR/sweep.csv and DIR/sweep.svg; on any failure neither
// file is replaced, no temporary is left, and a DIR this call created is removed again.
void write_outputs(const std::string& dir, const std::string& csv, const SweepPlot& plot);

} // namespace texsim::sweep
