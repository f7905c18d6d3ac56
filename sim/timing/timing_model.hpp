// The clocked model of the texture unit (SPEC §5): pixels move through
//   raster → perspective → lod → address → tag → [fragment FIFO] → read → filter [→ contour]
// with a TimedFifo of timing.fifo_depth between consecutive stages (the fragment FIFO has
// timing.fragment_fifo entries), a TexelCache and a MemoryModel behind the tag check. Pixels
// retire in issue order.
//
// The model sees only what a pixel asks of the hardware: its screen position and its PixelWork
// (cache lines, filter passes, level). Values are never computed here: the caller keeps them
// (run_frame_timing pairs each retired pixel with its PixelResult), so what leaves is exactly
// what the functional model produced.
//
// Interface for a source of pixels (the functional Pipeline through run_frame_timing, a fast
// functional path, a test's hand-made work):
//   TimingModel m(cfg, contour_stage);
//   m.run([&](TimedPixel& p) {         // called once per pixel, in raster (issue) order
//             if (done) return false;  // no more pixels: not called again
//             p.x = …; p.y = …;        // p arrives reset: x = y = −1, p.work empty
//             p.work.lines.add_distinct(line); p.work.filter_passes = …; p.work.level = …;
//             return true;
//         },
//         [&](const TimedPixel& p) { … p.issue, p.retire, p.all_hits … });  // or {} for none
// The source is called at most once per cycle, one pixel ahead of the raster's issue; the
// pixel it fills is the next to enter the unit. Both are std::function: one call per pixel.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "texsim/config.hpp"
#include "timing/cycle_signals.hpp"
#include "timing/memory_model.hpp"
#include "timing/pipe_stage.hpp"
#include "timing/stage_timing.hpp"
#include "timing/tag_check.hpp"
#include "timing/texel_cache.hpp"
#include "timing/timing_stats.hpp"

namespace texsim::timing {

class TimingModel {
public:
    // Fills the next pixel's x, y and work; false when there are no more pixels.
    using Source = std::function<bool(TimedPixel&)>;
    // Receives each retired pixel (issue and retire cycles set), in issue order; the
    // reference is valid during the call. May be empty.
    using Sink = std::function<void(const TimedPixel&)>;

    // `contour_stage`: the pipeline has a contour stage (Pipeline::has_contour()).
    // `freeform`: free-form pixels may come (PixelWork::freeform, docs/timing.md "Free
    // forms"); `max_phong` is the longest Phong latency one of them may have.
    TimingModel(const HardwareConfig& cfg, bool contour_stage, bool freeform = false,
                int max_phong = 0);
    TimingModel(const TimingModel&) = delete;
    TimingModel& operator=(const TimingModel&) = delete;

    TexelCache& cache() { return cache_; }
    const StageTiming& timing() const { return timing_; }
    // Per-cycle signals go to the observer (a VCD writer); without one none are built.
    void set_observer(CycleObserver* o) { observer_ = o; }
    // With no observer, a run of cycles in which no stage can move (all blocked or waiting:
    // for an input, a memory arrival, the end of a latency) is jumped over, each stage's
    // statistics counting the skipped cycles as its steps would have. The results are the
    // same either way (tests/test_timing.cpp and test_timing_frame.cpp compare them). On by
    // default.
    void set_skip_idle(bool on) { skip_idle_ = on; }
    // Stage names in pipeline order: raster, perspective, lod, address, tag, read, filter[,
    // contour].
    std::vector<std::string> stage_names() const;
    // Σ of the stage latencies of a pixel when nothing stalls (tag and read with their II):
    // the cycles from its issue to its retirement.
    std::uint64_t unloaded_latency(const PixelWork& w) const;
    std::uint64_t unloaded_latency(const Transaction& x) const { return unloaded_latency(x.work); }
    // The most pixels the unit holds at once: its FIFOs' depths, its stages' registers and the
    // tag check's pixel.
    std::size_t max_in_flight() const;

    // Runs until the source is exhausted and every pixel retired; can run once.
    TimingStats run(const Source& source, const Sink& sink);

private:
    template <bool kObserve, bool kSkipIdle>
    TimingStats run_cycles(const Source& source, const Sink& sink);

    StageTiming timing_;
    TexelCache cache_;
    MemoryModel memory_;
    bool contour_stage_;
    std::vector<TimedFifo> fifos_; // fifos_[k] feeds stage k+1 (raster = 0)
    std::vector<std::string> fifo_names_;
    // perspective, lod, address, then read, filter[, contour]; the tag check sits between.
    std::vector<PipeStage> pipes_;
    std::size_t n_front_ = 3;
    TagCheck tag_;
    CycleObserver* observer_ = nullptr;
    bool skip_idle_ = true;
    // StageTiming::lines_interval and filter_interval of 0 … LineList::kCapacity lines or
    // passes (a pixel makes at most 8 passes: 4 lookups × 2 levels), looked up at issue.
    std::array<int, LineList::kCapacity + 1> lines_ii_{}, filter_ii_{};
};

} // namespace texsim::timing
