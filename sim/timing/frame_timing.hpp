// A frame through the timing model: the functional Pipeline evaluated in the raster order the
// configuration selects (timing.raster: scanline, or tiles of timing.tile_size² pixels, each
// tile row started with start_row(x0, y) and advanced with step_row, so forward differencing
// stays exact), each PixelResult described for the hardware (TextureMemory, timing.layout)
// and moved through a TimingModel.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "testbench/pipeline.hpp"
#include "testbench/testbench.hpp"
#include "timing/cycle_signals.hpp"
#include "timing/timing_stats.hpp"
#include "timing/transaction.hpp"

namespace texsim::timing {

enum class RasterOrder { Scanline = 0, Tiled = 1 };

// Pixels (x, y) of a w × h frame in the raster order: scanline, or tile by tile (tiles
// row-major, pixels row-major inside a tile; edge tiles clipped).
std::vector<std::array<int, 2>> raster_order(int w, int h, RasterOrder order, int tile);

struct FrameTiming {
    TimingStats stats;
    std::vector<PixelCycles> cycles; // w·h entries (testbench.hpp), for the trace
};

// Runs the frame; `retired` (optional) sees every transaction as it leaves, in raster order.
FrameTiming run_frame_timing(const Pipeline& p, CycleObserver* observer = nullptr,
                             const std::function<void(const Transaction&)>& retired = {});

} // namespace texsim::timing
