// The transactions in flight, in issue order. Every stage and FIFO holds sequence numbers;
// the pool holds the (large) transactions once. Retirement is in order, so the pool is a
// window [front_seq, front_seq + size).
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "timing/transaction.hpp"

namespace texsim::timing {

class TransactionPool {
public:
    TransactionPool() : ring_(64) {}

    // The slot after the window, reset to a default Transaction (its work.lines keeps its
    // capacity): a source fills it in place, commit_next() then adds it. Valid until
    // commit_next(). The ring always has a free slot.
    Transaction& fresh_next() {
        Transaction& x = next();
        x.result = PixelResult{};
        x.work.lines.clear();
        x.work.filter_passes = 0;
        x.work.level = 0;
        x.seq = x.issue = x.retire = 0;
        x.all_hits = true;
        return x;
    }
    Transaction& next() { return ring_[(head_ + size_) & (ring_.size() - 1)]; }
    // The next slot joins the window as the newest transaction. References stay valid until
    // the next commit_next(), which may grow the ring.
    Transaction& commit_next() {
        next().seq = front_seq_ + size_;
        ++size_;
        if (size_ == ring_.size()) grow();
        return at(front_seq_ + size_ - 1);
    }
    Transaction& at(std::uint64_t seq) { return ring_[index(seq)]; }
    const Transaction& at(std::uint64_t seq) const { return ring_[index(seq)]; }
    // The oldest transaction, which must be `seq` (in-order retirement); pop_front() drops it.
    Transaction& front(std::uint64_t seq) {
        if (size_ == 0 || seq != front_seq_)
            throw std::logic_error("timing: out-of-order retirement");
        return ring_[head_];
    }
    void pop_front() {
        head_ = (head_ + 1) & (ring_.size() - 1);
        --size_;
        ++front_seq_;
    }
    bool empty() const { return size_ == 0; }
    std::size_t size() const { return size_; }

private:
    std::size_t index(std::uint64_t seq) const {
        return (head_ + std::size_t(seq - front_seq_)) & (ring_.size() - 1);
    }
    void grow() {
        std::vector<Transaction> bigger(2 * ring_.size());
        for (std::size_t k = 0; k < size_; ++k)
            bigger[k] = std::move(ring_[(head_ + k) & (ring_.size() - 1)]);
        ring_ = std::move(bigger);
        head_ = 0;
    }

    std::vector<Transaction> ring_; // size a power of two, > size_
    std::size_t head_ = 0, size_ = 0;
    std::uint64_t front_seq_ = 0;
};

} // namespace texsim::timing
