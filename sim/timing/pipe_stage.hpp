// A clocked, pipelined stage: latency L and initiation interval II per transaction (from
// StageTiming), in-order, between an input and an output TimedFifo (or retirement).
//
// At cycle t: it accepts the head of its input FIFO if that entry is visible, t has reached the
// end of the previous transaction's II, and its pipeline registers have room (counting the
// head that leaves this cycle); a transaction accepted at t may leave at t + L − 1 and leaves
// when the output FIFO can take it (one per cycle).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "timing/cycle_signals.hpp"
#include "timing/stage_timing.hpp"
#include "timing/timed_fifo.hpp"
#include "timing/timing_stats.hpp"
#include "timing/transaction_pool.hpp"

namespace texsim::timing {

enum class StageKind { Perspective, Lod, Address, TexelRead, Filter, Contour };

class PipeStage {
public:
    // `freeform`: free-form pixels pass too (the pipeline has free forms): the perspective and
    // LOD stages get as many registers as the mapping unit's and the curved-surface LOD's
    // longest latency, the filter as many as a pass and Phong of `max_phong` cycles.
    PipeStage(std::string name, StageKind kind, const StageTiming& timing, TimedFifo* in,
              TimedFifo* out, bool freeform = false, int max_phong = 0);

    // What a step did: took its input FIFO's head, pushed into its output FIFO (or retired).
    static constexpr int kPopped = 1, kPushed = 2;

    // How a step finds a pixel's II and latency: fixed (address, contour), charged per pixel
    // at issue (perspective: the mapping unit for a free form; lod: the curved-surface LOD),
    // from its lines (read) or its filter passes and Phong (filter). A template argument of
    // step(), so that each stage's step is compiled (and its branches predicted) on its own.
    enum class Work { Fixed, Charged, Lines, Passes };
    Work work() const { return work_; }
    bool last() const { return out_ == nullptr; }

    // One cycle; kWork = work(), kLast = last(). `retire(seq, t)` is called instead of pushing
    // when the stage has no output FIFO. With kObserve, `sig` and `cycle` receive the
    // handshake (else they are unused and may be null). Returns kPopped | kPushed as they
    // happened.
    template <bool kObserve, Work kWork, bool kLast, class Retire>
    int step(std::uint64_t t, TransactionPool& pool, Retire&& retire, StageSignals* sig,
             CycleSignals* cycle);
    // At the start of cycle τ (before any stage steps): the first cycle ≥ τ at which a step
    // could do more than count, given that its FIFOs do not change (UINT64_MAX: only a
    // neighbour can unblock it). A step in the cycles before that counts what cycle τ's
    // would; count_skipped(t) adds those counts for cycles τ … t − 1 (none are stepped).
    std::uint64_t next_move(std::uint64_t tau);
    void count_skipped(std::uint64_t t) { *skipped_count_ += t - skipped_from_; }

    bool empty() const { return size_ == 0; }
    std::size_t capacity() const { return capacity_; }
    const StageStats& stats() const { return stats_; }

    int interval(const PixelWork& w) const;
    int latency(const PixelWork& w) const;

private:
    struct InFlight {
        std::uint64_t seq;
        std::uint64_t eligible; // first cycle it may leave
    };
    const InFlight& front() const { return pipe_[head_]; }
    void pop_pipe() {
        head_ = (head_ + 1) & mask_;
        --size_;
    }

    StageKind kind_;
    Work work_;
    int fixed_latency_ = 1; // the latency of Work::Fixed kinds
    const StageTiming& timing_;
    TimedFifo* in_;
    TimedFifo* out_;
    std::size_t capacity_;
    std::vector<InFlight> pipe_; // ring, size a power of two > capacity_
    std::size_t mask_ = 0, head_ = 0, size_ = 0;
    std::uint64_t next_accept_ = 0;
    StageStats stats_;
    std::uint64_t skipped_from_ = 0;
    std::uint64_t* skipped_count_ = &stats_.starve;
};

template <bool kObserve, PipeStage::Work kWork, bool kLast, class Retire>
[[gnu::always_inline]] inline int PipeStage::step(std::uint64_t t, TransactionPool& pool,
                                                  Retire&& retire, StageSignals* sig,
                                                  CycleSignals* cycle) {
    const bool out_free = kLast || out_->can_push(t);
    const bool head_leaves = size_ != 0 && front().eligible <= t && out_free;
    const bool room = size_ - (head_leaves ? 1 : 0) < capacity_;
    const bool ready = room && t >= next_accept_;
    const bool valid = in_->can_pop(t);
    if constexpr (kObserve) record_input(*sig, valid, ready, *in_, pool);
    bool accepted = false;
    if (valid && ready) {
        const std::uint64_t seq = in_->pop(t).seq;
        int ii = 1, l = fixed_latency_;
        if constexpr (kWork == Work::Charged) {
            const TimedPixel& x = pool.at(seq);
            if (kind_ == StageKind::Perspective) {
                ii = x.front_ii;
                l = x.front_latency;
            } else {
                l = x.lod_latency;
            }
        } else if constexpr (kWork == Work::Lines) {
            ii = l = pool.at(seq).lines_ii;
        } else if constexpr (kWork == Work::Passes) {
            const TimedPixel& x = pool.at(seq);
            ii = x.filter_ii;
            l = timing_.filter_pass + ii - 1 + x.filter_extra_latency;
            if constexpr (kObserve) cycle->filter_level = x.work.level;
        }
        pipe_[(head_ + size_) & mask_] = {seq, t + std::uint64_t(l) - 1};
        ++size_;
        next_accept_ = t + std::uint64_t(ii);
        ++stats_.transactions;
        stats_.issue_cycles += std::uint64_t(ii);
        accepted = true;
    }
    bool blocked = false, pushed = false;
    if (size_ != 0 && front().eligible <= t) {
        if constexpr (kLast) {
            retire(front().seq, t);
            pop_pipe();
            pushed = true;
        } else if (out_->can_push(t)) {
            out_->push({front().seq, t + 1}, t);
            pop_pipe();
            pushed = true;
        } else {
            blocked = true; // output FIFO full
        }
    }
    // Busy; stall when blocked, or when its input is there but not yet usable (texels in
    // flight); starve. Chosen without branches (the pattern is data-dependent).
    const bool busy = accepted || pushed || size_ != 0;
    std::uint64_t* count = in_->has_entry() ? &stats_.stall : &stats_.starve;
    count = busy ? &stats_.busy : count;
    count = blocked ? &stats_.stall : count;
    ++*count;
    return (accepted ? kPopped : 0) | (pushed ? kPushed : 0);
}

} // namespace texsim::timing
