// The transactions in flight, in issue order. Every stage and FIFO holds sequence numbers;
// the pool holds the (large) transactions once. Retirement is in order, so the pool is a
// window [front_seq, front_seq + size).
#pragma once

#include <cstdint>
#include <deque>
#include <stdexcept>

#include "timing/transaction.hpp"

namespace texsim::timing {

class TransactionPool {
public:
    Transaction& add(Transaction t) {
        t.seq = front_seq_ + items_.size();
        items_.push_back(std::move(t));
        return items_.back();
    }
    Transaction& at(std::uint64_t seq) { return items_[std::size_t(seq - front_seq_)]; }
    const Transaction& at(std::uint64_t seq) const { return items_[std::size_t(seq - front_seq_)]; }
    // The oldest transaction leaves; it must be `seq` (in-order retirement).
    Transaction take_front(std::uint64_t seq) {
        if (items_.empty() || seq != front_seq_)
            throw std::logic_error("timing: out-of-order retirement");
        Transaction t = std::move(items_.front());
        items_.pop_front();
        ++front_seq_;
        return t;
    }
    bool empty() const { return items_.empty(); }
    std::size_t size() const { return items_.size(); }

private:
    std::deque<Transaction> items_;
    std::uint64_t front_seq_ = 0;
};

} // namespace texsim::timing
