// What a timing run measured: cycles, throughput, per-stage busy / stall / starve cycles, FIFO
// fullness, cache and memory traffic, pixel latency percentiles. Printed by `texsim render
// --timing` and written as JSON by `--stats FILE.json` (docs/timing.md lists the keys).
#pragma once

#include "testbench/pending_file.hpp"

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace texsim::timing {

// Per cycle a stage is exactly one of: busy (holds or takes a transaction and moves it),
// stall (has work but cannot move it: output FIFO full, no free miss slot, fragment FIFO full,
// texels not yet arrived), starve (nothing to do). busy + stall + starve = cycles.
struct StageStats {
    std::string name;
    std::uint64_t busy = 0, stall = 0, starve = 0;
    std::uint64_t transactions = 0; // accepted
    std::uint64_t issue_cycles = 0; // Σ initiation intervals of the accepted transactions
};

struct FifoStats {
    std::string name; // "lod->address"
    int depth = 0;
    std::uint64_t full_cycles = 0; // cycles at whose start it was full
};

// Pixel latencies (retire − issue) as a histogram; percentiles by nearest rank.
class LatencyHistogram {
public:
    void add(std::uint64_t latency);
    std::uint64_t count() const { return count_; }
    // The smallest latency L with at least ⌈p·count⌉ pixels ≤ L (p in (0, 1]); 0 if empty.
    std::uint64_t percentile(double p) const;
    std::uint64_t max() const;
    double mean() const { return count_ ? double(sum_) / double(count_) : 0.0; }

private:
    std::vector<std::uint64_t> bins_;
    std::uint64_t count_ = 0, sum_ = 0;
};

struct TimingStats {
    std::uint64_t cycles = 0; // last retire cycle + 1 (the run starts at cycle 0)
    std::uint64_t pixels = 0;
    std::vector<StageStats> stages;
    std::vector<FifoStats> fifos;
    std::uint64_t cache_hits = 0, cache_misses = 0;
    std::uint64_t memory_requests = 0, bytes_read = 0;
    std::uint64_t filter_passes = 0;
    LatencyHistogram latency;

    double pixels_per_cycle() const { return cycles ? double(pixels) / double(cycles) : 0.0; }
    double hit_rate() const;
    double bytes_per_pixel() const { return pixels ? double(bytes_read) / double(pixels) : 0.0; }
    const StageStats* stage(const std::string& name) const;
    const FifoStats* fifo(const std::string& name) const;
};

void print_timing_stats(const TimingStats& s, std::ostream& out);
nlohmann::json to_json(const TimingStats& s);
// Writes the JSON into the file's temporary (the caller publishes it); InputError on failure.
void write_timing_json(const TimingStats& s, PendingFile& file);

} // namespace texsim::timing
