#include "timing/timing_stats.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "texsim/error.hpp"

namespace texsim::timing {

void LatencyHistogram::add(std::uint64_t latency) {
    if (latency >= bins_.size()) bins_.resize(std::size_t(latency) + 1, 0);
    ++bins_[std::size_t(latency)];
    ++count_;
    sum_ += latency;
}

std::uint64_t LatencyHistogram::percentile(double p) const {
    if (count_ == 0) return 0;
    const auto rank = std::uint64_t(std::ceil(p * double(count_)));
    std::uint64_t seen = 0;
    for (std::size_t l = 0; l < bins_.size(); ++l) {
        seen += bins_[l];
        if (seen >= rank && seen > 0) return l;
    }
    return max();
}

std::uint64_t LatencyHistogram::max() const {
    for (std::size_t l = bins_.size(); l-- > 0;)
        if (bins_[l]) return l;
    return 0;
}

double TimingStats::hit_rate() const {
    const std::uint64_t n = cache_hits + cache_misses;
    return n ? double(cache_hits) / double(n) : 1.0;
}

const StageStats* TimingStats::stage(const std::string& name) const {
    for (const StageStats& s : stages)
        if (s.name == name) return &s;
    return nullptr;
}

const FifoStats* TimingStats::fifo(const std::string& name) const {
    for (const FifoStats& f : fifos)
        if (f.name == name) return &f;
    return nullptr;
}

void print_timing_stats(const TimingStats& s, std::ostream& out) {
    out << "timing: " << s.cycles << " cycles for " << s.pixels << " pixels (" << std::fixed
        << std::setprecision(4) << s.pixels_per_cycle() << " pixels/cycle)\n";
    out << "  stage            busy       stall      starve   transactions  issue_cycles\n";
    for (const StageStats& st : s.stages)
        out << "  " << std::left << std::setw(12) << st.name << std::right << std::setw(10)
            << st.busy << std::setw(12) << st.stall << std::setw(12) << st.starve << std::setw(15)
            << st.transactions << std::setw(14) << st.issue_cycles << "\n";
    for (const FifoStats& f : s.fifos)
        out << "  fifo " << std::left << std::setw(20) << f.name << std::right << " depth "
            << f.depth << ", full " << f.full_cycles << " cycles\n";
    out << "  cache: " << s.cache_hits << " hits, " << s.cache_misses << " misses (hit rate "
        << std::setprecision(4) << s.hit_rate() << ")\n";
    out << "  memory: " << s.memory_requests << " line requests, " << s.bytes_read
        << " bytes read (" << std::setprecision(3) << s.bytes_per_pixel() << " bytes/pixel)\n";
    out << "  pixel latency: p50 " << s.latency.percentile(0.5) << ", p90 "
        << s.latency.percentile(0.9) << ", p99 " << s.latency.percentile(0.99) << ", max "
        << s.latency.max() << " cycles (mean " << std::setprecision(2) << s.latency.mean() << ")\n";
    out << std::defaultfloat;
}

nlohmann::json to_json(const TimingStats& s) {
    nlohmann::json j;
    j["cycles"] = s.cycles;
    j["pixels"] = s.pixels;
    j["pixels_per_cycle"] = s.pixels_per_cycle();
    nlohmann::json stages = nlohmann::json::object();
    for (const StageStats& st : s.stages)
        stages[st.name] = {{"busy", st.busy},
                           {"stall", st.stall},
                           {"starve", st.starve},
                           {"transactions", st.transactions},
                           {"issue_cycles", st.issue_cycles}};
    j["stages"] = stages;
    nlohmann::json fifos = nlohmann::json::object();
    for (const FifoStats& f : s.fifos)
        fifos[f.name] = {{"depth", f.depth}, {"full_cycles", f.full_cycles}};
    j["fifos"] = fifos;
    j["cache"] = {{"hits", s.cache_hits}, {"misses", s.cache_misses}, {"hit_rate", s.hit_rate()}};
    j["memory"] = {{"requests", s.memory_requests},
                   {"bytes_read", s.bytes_read},
                   {"bytes_per_pixel", s.bytes_per_pixel()}};
    j["filter_passes"] = s.filter_passes;
    j["latency"] = {{"p50", s.latency.percentile(0.5)},
                    {"p90", s.latency.percentile(0.9)},
                    {"p99", s.latency.percentile(0.99)},
                    {"max", s.latency.max()},
                    {"mean", s.latency.mean()}};
    return j;
}

void write_timing_json(const TimingStats& s, PendingFile& file) {
    std::ofstream out(file.tmp(), std::ios::binary);
    if (!out) throw InputError(file.path(), "cannot create the statistics file");
    out << to_json(s).dump(2) << "\n";
    out.close();
    if (!out) throw InputError(file.path(), "cannot write the statistics file");
}

} // namespace texsim::timing
