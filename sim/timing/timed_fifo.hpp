// A bounded FIFO between two clocked stages, with registered flags: at cycle t the producer may
// push only if the FIFO held fewer than `depth` entries at the start of the cycle, and the
// consumer may pop only entries whose `visible` cycle is ≤ t (a push at cycle t is visible at
// t + 1; the fragment FIFO sets it later, to the cycle the entry's texels arrive). So a depth-1
// FIFO passes one entry every two cycles; depth ≥ 2 sustains one per cycle.
#pragma once

#include <cstdint>
#include <deque>

namespace texsim::timing {

struct FifoEntry {
    std::uint64_t seq = 0;     // the transaction
    std::uint64_t visible = 0; // first cycle the consumer may pop it
};

class TimedFifo {
public:
    explicit TimedFifo(int depth) : depth_(depth) {}

    // Called once at the start of every cycle, before any stage steps.
    void begin_cycle() {
        start_size_ = entries_.size();
        if (full()) ++full_cycles_;
    }
    bool full() const { return start_size_ >= std::size_t(depth_); }
    bool can_push() const { return !full() && !pushed_; }
    void push(const FifoEntry& e) {
        entries_.push_back(e);
        pushed_ = true;
    }
    void end_cycle() { pushed_ = false; }

    bool has_entry() const { return !entries_.empty(); }
    bool can_pop(std::uint64_t t) const { return has_entry() && entries_.front().visible <= t; }
    const FifoEntry& front() const { return entries_.front(); }
    FifoEntry pop() {
        FifoEntry e = entries_.front();
        entries_.pop_front();
        return e;
    }

    int depth() const { return depth_; }
    std::size_t size() const { return entries_.size(); }
    // Cycles at whose start the FIFO was full (the producer could not push).
    std::uint64_t full_cycles() const { return full_cycles_; }

private:
    int depth_;
    std::deque<FifoEntry> entries_;
    std::size_t start_size_ = 0;
    bool pushed_ = false;
    std::uint64_t full_cycles_ = 0;
};

} // namespace texsim::timing
