// The clocked model of the texture unit (SPEC §5): transactions from the functional model move
// through
//   raster → perspective → lod → address → tag → [fragment FIFO] → read → filter [→ contour]
// with a TimedFifo of timing.fifo_depth between consecutive stages (the fragment FIFO has
// timing.fragment_fifo entries), a TexelCache and a MemoryModel behind the tag check. Values
// are never recomputed: each Transaction carries its PixelResult from issue to retirement, so
// what leaves is exactly what the functional model produced. Pixels retire in issue order.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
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
    // Fills the next transaction's result and work; false when there are no more pixels.
    using Source = std::function<bool(Transaction&)>;
    // Receives each retired transaction (issue and retire cycles set), in issue order.
    using Sink = std::function<void(Transaction&&)>;

    // `contour_stage`: the pipeline has a contour stage (Pipeline::has_contour()).
    TimingModel(const HardwareConfig& cfg, bool contour_stage);
    TimingModel(const TimingModel&) = delete;
    TimingModel& operator=(const TimingModel&) = delete;

    TexelCache& cache() { return cache_; }
    const StageTiming& timing() const { return timing_; }
    void set_observer(CycleObserver* o) { observer_ = o; }
    // Stage names in pipeline order: raster, perspective, lod, address, tag, read, filter[,
    // contour].
    std::vector<std::string> stage_names() const;
    // Σ of the stage latencies of a transaction when nothing stalls (tag and read with their
    // II): the cycles from its issue to its retirement.
    std::uint64_t unloaded_latency(const Transaction& x) const;

    // Runs until the source is exhausted and every pixel retired; can run once.
    TimingStats run(const Source& source, const Sink& sink);

private:
    StageTiming timing_;
    TexelCache cache_;
    MemoryModel memory_;
    bool contour_stage_;
    std::vector<std::unique_ptr<TimedFifo>> fifos_; // fifos_[k] feeds stage k+1 (raster = 0)
    std::vector<std::string> fifo_names_;
    std::vector<std::unique_ptr<PipeStage>> pipes_; // perspective, lod, address
    std::unique_ptr<TagCheck> tag_;
    std::vector<std::unique_ptr<PipeStage>> back_; // read, filter[, contour]
    CycleObserver* observer_ = nullptr;
};

} // namespace texsim::timing
