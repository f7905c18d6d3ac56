#include "timing/stage_timing.hpp"

#include <algorithm>

namespace texsim::timing {

namespace {
int ceil_div(std::int64_t a, std::int64_t b) {
    return int((a + b - 1) / b);
}
} // namespace

int StageTiming::lines_interval(int lines) const {
    return std::max(1, ceil_div(lines, cache_ports));
}

int StageTiming::filter_interval(int passes) const {
    return std::max(1, ceil_div(passes, bilinear_units));
}

StageTiming stage_timing(const HardwareConfig& cfg) {
    StageTiming s;
    const int mul = int(cfg.timing_mul_latency);
    s.perspective = 2 + (2 * int(cfg.persp_newton_steps) + 1) * mul;
    s.lod = 3 + (cfg.lod_log2_interpolate ? mul : 0);
    s.address = int(cfg.timing_address_latency);
    s.filter_pass = int(cfg.timing_filter_latency);
    s.bilinear_units = int(cfg.timing_bilinear_units);
    s.contour = mul + 1;
    s.cache_ports = int(cfg.cache_ports);
    s.fifo_depth = int(cfg.timing_fifo_depth);
    s.fragment_fifo = int(cfg.timing_fragment_fifo);
    s.memory_latency = int(cfg.memory_latency);
    s.line_transfer = ceil_div(cfg.cache_line_bytes, cfg.memory_bytes_per_cycle);
    s.max_outstanding = int(cfg.memory_max_outstanding);
    return s;
}

} // namespace texsim::timing
