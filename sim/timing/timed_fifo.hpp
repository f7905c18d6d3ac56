// A bounded FIFO between two clocked stages, with registered flags: at cycle t the producer may
// push only if the FIFO held fewer than `depth` entries at the start of the cycle, and the
// consumer may pop only entries whose `visible` cycle is ≤ t (a push at cycle t is visible at
// t + 1; the fragment FIFO sets it later, to the cycle the entry's texels arrive). So a depth-1
// FIFO passes one entry every two cycles; depth ≥ 2 sustains one per cycle.
//
// A fixed ring of `depth` entries (registered flags keep it from ever holding more); at most
// one push and one pop per cycle, at non-decreasing cycles. Nothing is done per cycle: the
// size at the start of cycle t is the size now, less this cycle's push, plus this cycle's pop,
// and the cycles at whose start it was full are counted when a push or pop changes the size.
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
    explicit TimedFifo(int depth) : depth_(std::size_t(depth)) {
        std::size_t n = 1;
        while (n < depth_) n *= 2;
        ring_.resize(n);
        mask_ = n - 1;
    }

    // Entries at the start of cycle t (t ≥ the cycle of every push and pop so far).
    std::size_t start_size(std::uint64_t t) const {
        return size_ + (popped_at_ == t ? 1 : 0) - (pushed_at_ == t ? 1 : 0);
    }
    bool full(std::uint64_t t) const { return start_size(t) >= depth_; }
    bool can_push(std::uint64_t t) const { return !full(t) && pushed_at_ != t; }
    // can_push() at the start of a cycle after every push and pop so far.
    bool can_push_next() const { return size_ < depth_; }
    void push(const FifoEntry& e, std::uint64_t t) {
        if (size_ > mask_) throw std::logic_error("timing: push into a full FIFO");
        count_full(t);
        ring_[(head_ + size_) & mask_] = e;
        ++size_;
        pushed_at_ = t;
    }

    bool has_entry() const { return size_ != 0; }
    bool can_pop(std::uint64_t t) const { return has_entry() && front().visible <= t; }
    const FifoEntry& front() const { return ring_[head_]; }
    FifoEntry pop(std::uint64_t t) {
        count_full(t);
        const FifoEntry e = ring_[head_];
        head_ = (head_ + 1) & mask_;
        --size_;
        popped_at_ = t;
        return e;
    }

    int depth() const { return int(depth_); }
    std::size_t size() const { return size_; }
    // Cycles 0 … cycles − 1 at whose start the FIFO was full (the producer could not push);
    // `cycles` is past every push and pop.
    std::uint64_t full_cycles(std::uint64_t cycles) const {
        return full_cycles_ + (size_ >= depth_ ? cycles - counted_ : 0);
    }

private:
    // Before the first push or pop of cycle t: cycles counted_ … t all started with size_
    // entries (nothing changed it since counted_ − 1).
    void count_full(std::uint64_t t) {
        if (counted_ > t) return;
        if (size_ >= depth_) full_cycles_ += t + 1 - counted_;
        counted_ = t + 1;
    }

    std::size_t depth_;
    std::vector<FifoEntry> ring_; // size a power of two ≥ depth
    std::size_t mask_ = 0;
    std::size_t head_ = 0, size_ = 0;
    std::uint64_t pushed_at_ = UINT64_MAX, popped_at_ = UINT64_MAX; // cycle of the last one
    std::uint64_t counted_ = 0; // cycles before this one are in full_cycles_
    std::uint64_t full_cycles_ = 0;
};

} // namespace texsim::timing
