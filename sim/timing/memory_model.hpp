// Texture memory behind the cache: a miss requested at cycle t leaves the tag stage at t + 1,
// its first byte comes back memory.latency cycles later, and its line takes
// ⌈line_bytes / bytes_per_cycle⌉ cycles on the return bus, which carries one line at a time:
//   start = max(t + 1 + latency, bus_free),  arrival = start + transfer,  bus_free = arrival.
// The line is usable from cycle `arrival`. At most memory.max_outstanding misses are in flight
// (requested, not yet arrived); a slot frees at the arrival cycle.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>

namespace texsim::timing {

class MemoryModel {
public:
    MemoryModel(int latency, int line_transfer, int max_outstanding, int line_bytes)
        : latency_(latency), transfer_(line_transfer), max_outstanding_(max_outstanding),
          line_bytes_(line_bytes) {}

    // Misses in flight at cycle t.
    int outstanding(std::uint64_t t) {
        while (!in_flight_.empty() && in_flight_.front() <= t) in_flight_.pop_front();
        return int(in_flight_.size());
    }
    bool can_request(std::uint64_t t) { return outstanding(t) < max_outstanding_; }
    // A miss requested at cycle t; returns its arrival cycle.
    std::uint64_t request(std::uint64_t t) {
        const std::uint64_t start = std::max(t + 1 + std::uint64_t(latency_), bus_free_);
        bus_free_ = start + std::uint64_t(transfer_);
        in_flight_.push_back(bus_free_); // arrivals are increasing: the bus is in order
        ++requests_;
        return bus_free_;
    }

    std::uint64_t requests() const { return requests_; }
    std::uint64_t bytes_read() const { return requests_ * std::uint64_t(line_bytes_); }

private:
    int latency_, transfer_, max_outstanding_, line_bytes_;
    std::uint64_t bus_free_ = 0;
    std::deque<std::uint64_t> in_flight_;
    std::uint64_t requests_ = 0;
};

} // namespace texsim::timing
