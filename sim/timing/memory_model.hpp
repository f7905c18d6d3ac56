// Texture memory behind the cache: a miss requested at cycle t leaves the tag stage at t + 1,
// its first byte comes back memory.latency cycles later, and its line takes
// ⌈line_bytes / bytes_per_cycle⌉ cycles on the return bus, which carries one line at a time:
//   start = max(t + 1 + latency, bus_free),  arrival = start + transfer,  bus_free = arrival.
// The line is usable from cycle `arrival`. At most memory.max_outstanding misses are in flight
// (requested, not yet arrived); a slot frees at the arrival cycle.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace texsim::timing {

class MemoryModel {
public:
    MemoryModel(int latency, int line_transfer, int max_outstanding, int line_bytes)
        : latency_(latency), transfer_(line_transfer), max_outstanding_(max_outstanding),
          line_bytes_(line_bytes) {}

    // Misses in flight at cycle t (t non-decreasing from call to call).
    int outstanding(std::uint64_t t) {
        while (size_ != 0 && ring_[head_] <= t) {
            head_ = (head_ + 1) & (ring_.size() - 1);
            --size_;
        }
        return int(size_);
    }
    // The same without dropping the arrived misses.
    int outstanding_at(std::uint64_t t) const {
        std::size_t arrived = 0;
        while (arrived < size_ && ring_[(head_ + arrived) & (ring_.size() - 1)] <= t) ++arrived;
        return int(size_ - arrived);
    }
    bool can_request_at(std::uint64_t t) const { return outstanding_at(t) < max_outstanding_; }
    bool can_request(std::uint64_t t) { return outstanding(t) < max_outstanding_; }
    // The first arrival after cycle t (a slot frees); UINT64_MAX if none.
    std::uint64_t next_arrival_after(std::uint64_t t) const {
        for (std::size_t k = 0; k < size_; ++k) {
            const std::uint64_t a = ring_[(head_ + k) & (ring_.size() - 1)];
            if (a > t) return a;
        }
        return UINT64_MAX;
    }
    // A miss requested at cycle t; returns its arrival cycle.
    std::uint64_t request(std::uint64_t t) {
        const std::uint64_t start = std::max(t + 1 + std::uint64_t(latency_), bus_free_);
        bus_free_ = start + std::uint64_t(transfer_);
        if (size_ == ring_.size()) grow();
        // Arrivals are increasing (the bus is in order): a ring in arrival order.
        ring_[(head_ + size_) & (ring_.size() - 1)] = bus_free_;
        ++size_;
        ++requests_;
        return bus_free_;
    }

    std::uint64_t requests() const { return requests_; }
    std::uint64_t bytes_read() const { return requests_ * std::uint64_t(line_bytes_); }

private:
    int latency_, transfer_, max_outstanding_, line_bytes_;
    std::uint64_t bus_free_ = 0;
    void grow() {
        std::vector<std::uint64_t> bigger(2 * ring_.size());
        for (std::size_t k = 0; k < size_; ++k) bigger[k] = ring_[(head_ + k) & (ring_.size() - 1)];
        ring_ = std::move(bigger);
        head_ = 0;
    }
    // Arrival cycles of the misses in flight: a ring (size a power of two), oldest at head_.
    std::vector<std::uint64_t> ring_ = std::vector<std::uint64_t>(64);
    std::size_t head_ = 0, size_ = 0;
    std::uint64_t requests_ = 0;
};

} // namespace texsim::timing
