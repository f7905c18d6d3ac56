// The transaction the timing model moves through its stages: one screen pixel. The values come
// from the functional model (the PixelResult, carried unchanged); the timing model only reads
// the PixelWork, what the pixel asks of the hardware.
#pragma once

#include <cstdint>
#include <vector>

#include "testbench/pipeline.hpp"

namespace texsim::timing {

// What one pixel asks of the clocked stages.
struct PixelWork {
    std::vector<std::uint64_t> lines; // distinct cache-line numbers (byte address / line size)
    int filter_passes = 0;            // bilinear passes: 1 per level per texture lookup
    int level = 0;                    // fine level of the first lookup (for waveforms)
};

struct Transaction {
    PixelResult result;
    PixelWork work;
    std::uint64_t seq = 0;    // order of issue, from 0
    std::uint64_t issue = 0;  // cycle the raster pushed it into the unit
    std::uint64_t retire = 0; // cycle it left the last stage
    bool all_hits = true;     // every line hit in the tag check (in-flight lines count as hits)
};

} // namespace texsim::timing
