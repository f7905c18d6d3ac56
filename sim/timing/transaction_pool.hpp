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
    // A ring of slots reused from transaction to transaction (a deque of these large
    // transactions would allocate one block per pixel). References stay valid until the next
    // add(), which may grow the ring.
    Transaction& add(Transaction&& t) {
        if (size_ == ring_.size()) grow();
        Transaction& slot = ring_[(head_ + size_) & (ring_.size() - 1)];
        slot = std::move(t);
        slot.seq = front_seq_ + size_;
        ++size_;
        return slot;
    }
    Transaction& at(std::uint64_t seq) { return ring_[index(seq)]; }
    const Transaction& at(std::uint64_t seq) const { return ring_[index(seq)]; }
    // The oldest transaction leaves; it must be `seq` (in-order retirement).
    Transaction take_front(std::uint64_t seq) {
        if (size_ == 0 || seq != front_seq_)
            throw std::logic_error("timing: out-of-order retirement");
        Transaction t = std::move(ring_[head_]);
        head_ = (head_ + 1) & (ring_.size() - 1);
        --size_;
        ++front_seq_;
        return t;
    }
    bool empty() const { return size_ == 0; }
    std::size_t size() const { return size_; }

private:
    std::size_t index(std::uint64_t seq) const {
        return (head_ + std::size_t(seq - front_seq_)) & (ring_.size() - 1);
    }
    void grow() {
        std::vector<Transaction> bigger(std::max<std::size_t>(64, 2 * ring_.size()));
        for (std::size_t k = 0; k < size_; ++k)
            bigger[k] = std::move(ring_[(head_ + k) & (ring_.size() - 1)]);
        ring_ = std::move(bigger);
        head_ = 0;
    }

    std::vector<Transaction> ring_; // size a power of two
    std::size_t head_ = 0, size_ = 0;
    std::uint64_t front_seq_ = 0;
};

} // namespace texsim::timing
