// A bounded FIFO between two clocked stages, with registered flags: at cycle t the producer may
// push only if the FIFO held fewer than `depth` entries at the start of the cycle, and the
// consumer may pop only entries whose `visible` cycle is ≤ t (a push at cycle t is visible at
// t + 1; the fragment FIFO sets it later, to the cycle the entry's texels arrive). So a depth-1
// FIFO passes one entry every two cycles; depth ≥ 2 sustains one per cycle.
//
// A fixed ring of `depth` entries (registered flags keep it from ever holding more); at most
// one push per cycle.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace texsim::timing {

struct FifoEntry {
    std::uint64_t seq = 0;     // the transaction
    std::uint64_t visible = 0; // first cycle the consumer may pop it
};

class TimedFifo {
public:
    explicit TimedFifo(int depth) : depth_(depth) {
        std::size_t n = 1;
        while (n < std::size_t(depth)) n *= 2;
        ring_.resize(n);
        mask_ = n - 1;
    }

    // Called once at the start of every cycle, before any stage steps (or with `cycles` > 1
    // for a run of cycles in which the FIFO does not change).
    void begin_cycle(std::uint64_t cycles = 1) {
        start_size_ = size_;
        pushed_ = false;
        if (full()) full_cycles_ += cycles;
    }
    bool full() const { return start_size_ >= std::size_t(depth_); }
    bool can_push() const { return !full() && !pushed_; }
    // can_push() at the start of the next cycle if nothing pops before it.
    bool can_push_next() const { return size_ < std::size_t(depth_); }
    void push(const FifoEntry& e) {
        if (size_ > mask_) throw std::logic_error("timing: push into a full FIFO");
        ring_[(head_ + size_) & mask_] = e;
        ++size_;
        pushed_ = true;
    }

    bool has_entry() const { return size_ != 0; }
    bool can_pop(std::uint64_t t) const { return has_entry() && front().visible <= t; }
    const FifoEntry& front() const { return ring_[head_]; }
    FifoEntry pop() {
        const FifoEntry e = ring_[head_];
        head_ = (head_ + 1) & mask_;
        --size_;
        return e;
    }

    int depth() const { return depth_; }
    std::size_t size() const { return size_; }
    // Cycles at whose start the FIFO was full (the producer could not push).
    std::uint64_t full_cycles() const { return full_cycles_; }

private:
    int depth_;
    std::vector<FifoEntry> ring_; // size a power of two ≥ depth
    std::size_t mask_ = 0;
    std::size_t head_ = 0, size_ = 0;
    std::size_t start_size_ = 0;
    bool pushed_ = false;
    std::uint64_t full_cycles_ = 0;
};

} // namespace texsim::timing
