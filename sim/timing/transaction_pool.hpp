// The pixels in flight, in issue order. Every stage and FIFO holds sequence numbers; the pool
// holds the pixels once. Retirement is in order, so the pool is a window [front_seq,
// front_seq + size) of a ring whose capacity the model sizes once: the most pixels its FIFOs
// and stages can hold, plus the one the raster has not issued yet.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "timing/transaction.hpp"

namespace texsim::timing {

class TransactionPool {
public:
    // Room for `capacity` pixels in the window plus the next slot.
    explicit TransactionPool(std::size_t capacity) {
        std::size_t n = 2;
        while (n < capacity + 1) n *= 2;
        ring_.resize(n);
        mask_ = n - 1;
    }

    // The slot after the window, reset (x, y −1, no work): a source fills it in place,
    // commit_next() then adds it. Valid until commit_next().
    TimedPixel& fresh_next() {
        TimedPixel& x = next();
        x.x = x.y = -1;
        x.work.clear();
        x.seq = x.issue = x.retire = 0;
        x.all_hits = true;
        return x;
    }
    TimedPixel& next() { return ring_[(head_ + size_) & mask_]; }
    // The next slot joins the window as the newest pixel.
    TimedPixel& commit_next() {
        if (size_ == mask_) throw std::logic_error("timing: more pixels in flight than slots");
        TimedPixel& x = next();
        x.seq = front_seq_ + size_;
        ++size_;
        return x;
    }
    TimedPixel& at(std::uint64_t seq) { return ring_[index(seq)]; }
    const TimedPixel& at(std::uint64_t seq) const { return ring_[index(seq)]; }
    // The oldest pixel, which must be `seq` (in-order retirement); pop_front() drops it.
    TimedPixel& front(std::uint64_t seq) {
        if (size_ == 0 || seq != front_seq_)
            throw std::logic_error("timing: out-of-order retirement");
        return ring_[head_];
    }
    void pop_front() {
        head_ = (head_ + 1) & mask_;
        --size_;
        ++front_seq_;
    }
    bool empty() const { return size_ == 0; }
    std::size_t size() const { return size_; }

private:
    std::size_t index(std::uint64_t seq) const {
        return (head_ + std::size_t(seq - front_seq_)) & mask_;
    }

    std::vector<TimedPixel> ring_; // size a power of two, > size_ (the next slot is free)
    std::size_t mask_ = 0;
    std::size_t head_ = 0, size_ = 0;
    std::uint64_t front_seq_ = 0;
};

} // namespace texsim::timing
