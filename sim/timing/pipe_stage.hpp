// A clocked, pipelined stage: latency L and initiation interval II per transaction (from
// StageTiming), in-order, between an input and an output TimedFifo (or retirement).
//
// At cycle t: it accepts the head of its input FIFO if that entry is visible, t has reached the
// end of the previous transaction's II, and its pipeline registers have room (counting the
// head that leaves this cycle); a transaction accepted at t may leave at t + L − 1 and leaves
// when the output FIFO can take it (one per cycle).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <string>

#include "timing/cycle_signals.hpp"
#include "timing/stage_timing.hpp"
#include "timing/timed_fifo.hpp"
#include "timing/timing_stats.hpp"
#include "timing/transaction_pool.hpp"

namespace texsim::timing {

enum class StageKind { Perspective, Lod, Address, TexelRead, Filter, Contour };

class PipeStage {
public:
    using Retire = std::function<void(std::uint64_t seq, std::uint64_t cycle)>;

    PipeStage(std::string name, StageKind kind, const StageTiming& timing, TimedFifo* in,
              TimedFifo* out);

    // `retire` is called instead of pushing when the stage has no output FIFO.
    void step(std::uint64_t t, TransactionPool& pool, const Retire& retire, StageSignals& sig,
              CycleSignals& cycle);
    bool empty() const { return pipe_.empty(); }
    const StageStats& stats() const { return stats_; }

    int interval(const Transaction& x) const;
    int latency(const Transaction& x) const;

private:
    struct InFlight {
        std::uint64_t seq;
        std::uint64_t eligible; // first cycle it may leave
    };
    StageKind kind_;
    const StageTiming& timing_;
    TimedFifo* in_;
    TimedFifo* out_;
    std::size_t capacity_;
    std::deque<InFlight> pipe_;
    std::uint64_t next_accept_ = 0;
    StageStats stats_;
};

} // namespace texsim::timing
