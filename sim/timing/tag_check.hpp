// Texel fetch, first half: the tag check ahead of the data (Igehy, Eldridge, Proudfoot 1998).
// It takes a pixel from the address stage only when the fragment FIFO has a free entry, looks
// up cache.ports of its lines per cycle in the TexelCache, sends each miss to the memory (a
// miss needs a free outstanding slot, else the check waits), and pushes the pixel into the
// fragment FIFO with the cycle its last line arrives. The fragment FIFO (timing.fragment_fifo
// entries, in order) is the reorder buffer that hides the memory latency: the texel read stage
// takes its head once the head's texels are in.
//   latency = II = max(1, ⌈lines / ports⌉) when no miss waits for a slot.
#pragma once

#include <cstdint>
#include <optional>

#include "timing/cycle_signals.hpp"
#include "timing/memory_model.hpp"
#include "timing/stage_timing.hpp"
#include "timing/texel_cache.hpp"
#include "timing/timed_fifo.hpp"
#include "timing/timing_stats.hpp"
#include "timing/transaction_pool.hpp"

namespace texsim::timing {

class TagCheck {
public:
    TagCheck(const StageTiming& timing, TimedFifo* in, TimedFifo* fragment_fifo, TexelCache* cache,
             MemoryModel* memory);

    void step(std::uint64_t t, TransactionPool& pool, StageSignals& sig, CycleSignals& cycle);
    bool empty() const { return !current_.has_value(); }
    const StageStats& stats() const { return stats_; }

private:
    struct Checking {
        std::uint64_t seq = 0;
        std::size_t next_line = 0;
        std::uint64_t ready = 0; // the pixel's texels are all in the cache from this cycle
        bool all_hits = true;
    };
    const StageTiming& timing_;
    TimedFifo* in_;
    TimedFifo* fragments_;
    TexelCache* cache_;
    MemoryModel* memory_;
    std::optional<Checking> current_;
    StageStats stats_;
};

} // namespace texsim::timing
