// Texel fetch, first half: the tag check ahead of the data (Igehy, Eldridge, Proudfoot 1998).
// It takes a pixel from the address stage only when the fragment FIFO has a free entry, looks
// up cache.ports of its lines per cycle in the TexelCache, sends each miss to the memory (a
// miss needs a free outstanding slot, else the check waits), and pushes the pixel into the
// fragment FIFO with the cycle its last line arrives. The fragment FIFO (timing.fragment_fifo
// entries, in order) is the reorder buffer that hides the memory latency: the texel read stage
// takes its head once the head's texels are in.
//   latency = II = max(1, ⌈lines / ports⌉) when no miss waits for a slot.
#pragma once

#include <algorithm>
#include <cstdint>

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

    static constexpr int kPopped = 1, kPushed = 2;
    // One cycle; with kObserve, `sig` and `cycle` receive the handshake and the cache signals.
    // Returns kPopped | kPushed as they happened.
    template <bool kObserve>
    int step(std::uint64_t t, TransactionPool& pool, StageSignals* sig, CycleSignals* cycle);
    // As PipeStage::next_move / count_skipped.
    std::uint64_t next_move(std::uint64_t tau, const TransactionPool& pool);
    void count_skipped(std::uint64_t t) { *skipped_count_ += t - skipped_from_; }

    bool empty() const { return !checking_; }
    const StageStats& stats() const { return stats_; }

private:
    const StageTiming& timing_;
    TimedFifo* in_;
    TimedFifo* fragments_;
    TexelCache* cache_;
    MemoryModel* memory_;
    // The pixel being checked, if checking_.
    bool checking_ = false;
    std::uint64_t seq_ = 0;
    int next_line_ = 0, line_count_ = 0;
    std::uint64_t ready_ = 0; // the pixel's texels are all in the cache from this cycle
    bool all_hits_ = true;
    StageStats stats_;
    std::uint64_t skipped_from_ = 0;
    std::uint64_t* skipped_count_ = &stats_.starve;
};

template <bool kObserve>
[[gnu::always_inline]] inline int TagCheck::step(std::uint64_t t, TransactionPool& pool,
                                                 StageSignals* sig, CycleSignals* cycle) {
    const bool valid = in_->can_pop(t);
    const bool ready = !checking_ && fragments_->can_push(t);
    if constexpr (kObserve) record_input(*sig, valid, ready, *in_, pool);
    bool accepted = false;
    if (valid && ready) {
        seq_ = in_->pop(t).seq;
        next_line_ = 0;
        line_count_ = pool.at(seq_).work.lines.size();
        ready_ = t + 1;
        all_hits_ = true;
        checking_ = true;
        ++stats_.transactions;
        stats_.issue_cycles += std::uint64_t(pool.at(seq_).lines_ii);
        accepted = true;
    }
    bool waiting = false; // a miss waits for a slot
    if (!checking_) {
        // Input waiting while the fragment FIFO is full is a stall; no input is starvation.
        ++(valid ? stats_.stall : stats_.starve);
        return 0;
    }
    TimedPixel& x = pool.at(seq_);
    const LineList& lines = x.work.lines;
    for (int port = 0; port < timing_.cache_ports && next_line_ < lines.size(); ++port) {
        const std::uint64_t line = lines[next_line_];
        std::uint64_t line_ready = 0;
        if (cache_->access_if_hit(line, line_ready)) {
            ready_ = std::max(ready_, line_ready);
        } else {
            if (!memory_->can_request(t)) {
                waiting = true;
                break;
            }
            const std::uint64_t arrival = memory_->request(t);
            cache_->access(line, arrival);
            ready_ = std::max(ready_, arrival);
            all_hits_ = false;
            if constexpr (kObserve) ++cycle->misses;
        }
        ++next_line_;
    }
    if (next_line_ == lines.size() && fragments_->can_push(t)) {
        fragments_->push({seq_, ready_}, t);
        x.all_hits = all_hits_;
        if constexpr (kObserve) {
            cycle->tag_done = true;
            cycle->tag_hit = all_hits_;
        }
        checking_ = false;
        ++stats_.busy;
        return (accepted ? kPopped : 0) | kPushed;
    }
    ++((waiting && !accepted) ? stats_.stall : stats_.busy);
    return accepted ? kPopped : 0;
}

} // namespace texsim::timing
