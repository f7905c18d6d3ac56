// A frame through the timing model: the functional Pipeline evaluated in the raster order the
// configuration selects (timing.raster: scanline, or tiles of timing.tile_size² pixels, each
// tile row started with start_row(x0, y) and advanced with step_row, so forward differencing
// stays exact), each PixelResult described for the hardware (TextureMemory, address.layout)
// and moved through a TimingModel.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "testbench/testbench.hpp"
#include "timing/cycle_signals.hpp"
#include "timing/timing_stats.hpp"
#include "timing/transaction.hpp"
#include "unit/pipeline.hpp"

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
// Without `retired` no PixelResult outlives its pixel's description.
FrameTiming run_frame_timing(const Pipeline& p, CycleObserver* observer = nullptr,
                             const std::function<void(const Transaction&)>& retired = {});

// A frame's pixels in the raster order, described for the hardware once (x, y and PixelWork,
// compactly), so that the timing model can run on them again without the functional model:
// the bench's "cycle loop alone" row, and a check that the model needs nothing else.
class FrameWork {
public:
    explicit FrameWork(const Pipeline& p);
    std::size_t pixels() const { return xy_.size(); }
    // Runs a fresh TimingModel of the pipeline's configuration over the pixels (with
    // TimingModel::set_skip_idle(skip_idle)); run_frame_timing(p).stats gives the same.
    TimingStats run(const std::function<void(const TimedPixel&)>& retired = {},
                    bool skip_idle = true) const;

private:
    HardwareConfig cfg_;
    bool contour_stage_ = false;
    bool freeform_ = false; // the pipeline has free forms: freeform_work_ per pixel
    int max_phong_ = 0;
    std::vector<FreeformWork> freeform_work_;
    std::vector<std::array<std::int32_t, 2>> xy_;
    std::vector<std::array<std::int32_t, 2>> passes_level_;
    std::vector<std::uint32_t> first_line_; // pixel k's lines: lines_[first_line_[k] …
                                            // first_line_[k + 1])
    std::vector<std::uint64_t> lines_;
};

} // namespace texsim::timing
