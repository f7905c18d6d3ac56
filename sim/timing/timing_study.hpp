// The timing study of docs/timing_study.md (`texsim timing-study`): latency hiding by the
// fragment FIFO depth at a 200-cycle memory, and texel-cache hit rate and bytes per pixel for
// every layout × raster order × cache size, on the given scenes; Markdown tables and SVG plots.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace texsim::timing {

struct StudyOptions {
    std::vector<std::string> scenes; // scene files
    std::string markdown;            // e.g. docs/timing_study.md
    std::string image_dir;           // e.g. docs/img (SVGs)
    std::string image_link = "img";  // how the Markdown refers to image_dir
    int divide = 1;                  // resolution divided by this (1 = full)
    int memory_latency = 200;
    std::vector<int> fifo_depths = {1, 2, 4, 8, 16, 32, 64, 128, 256};
    std::vector<int> cache_kib = {2, 4, 8, 16, 32};
};

// Runs the study (progress on `progress`) and writes the Markdown and the SVGs.
void run_timing_study(const StudyOptions& o, std::ostream& progress);

} // namespace texsim::timing
