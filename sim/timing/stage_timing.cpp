#include "timing/stage_timing.hpp"

#include <algorithm>
#include <bit>

namespace texsim::timing {

namespace {
int ceil_div(std::int64_t a, std::int64_t b) {
    return int((a + b - 1) / b);
}
} // namespace

int StageTiming::mapping_latency(VolumeMapping m) const {
    switch (m) {
    case VolumeMapping::Linear:
        return 1;
    case VolumeMapping::Cylindrical:
        return 2 + std::max(cordic, sqrt);
    case VolumeMapping::Spherical:
    case VolumeMapping::SphericalColatitude:
        return 2 + sqrt + cordic;
    }
    return 1;
}

int StageTiming::mapping_interval(VolumeMapping m) const {
    return m == VolumeMapping::Linear ? 1 : std::max(cordic, sqrt);
}

int StageTiming::surface_lod_latency(VolumeMapping m) const {
    return (m == VolumeMapping::Linear ? 0 : mul) + 3 + (log2_interp ? mul : 0) + 1;
}

int StageTiming::phong_latency(int shininess, int lights) const {
    const unsigned n = unsigned(std::max(1, shininess));
    const int power = int(std::bit_width(n)) - 1 + std::popcount(n) - 1;
    return (5 + power) * mul + 6 + std::max(0, lights - 1);
}

PixelCharges StageTiming::charges(const FreeformWork& f, int passes) const {
    PixelCharges c;
    c.front_ii = 1;
    c.front_latency = perspective;
    c.lod_latency = lod;
    c.filter_passes = passes;
    if (!f.present) return c;
    c.front_ii = mapping_interval(f.mapping);
    c.front_latency = mapping_latency(f.mapping);
    if (f.surface_lod) c.lod_latency = surface_lod_latency(f.mapping);
    if (f.phong_lights > 0) {
        c.filter_extra_latency = phong_latency(f.shininess, f.phong_lights);
        c.phong_ii = f.phong_lights;
    }
    return c;
}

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
    s.mul = mul;
    s.cordic = ceil_div(cfg.volume_cordic_iterations, cfg.timing_cordic_per_cycle);
    s.sqrt = ceil_div(kMappingSqrtSteps, cfg.timing_sqrt_per_cycle);
    s.log2_interp = cfg.lod_log2_interpolate != 0;
    s.cache_ports = int(cfg.cache_ports);
    s.fifo_depth = int(cfg.timing_fifo_depth);
    s.fragment_fifo = int(cfg.timing_fragment_fifo);
    s.memory_latency = int(cfg.memory_latency);
    s.line_transfer = ceil_div(cfg.cache_line_bytes, cfg.memory_bytes_per_cycle);
    s.max_outstanding = int(cfg.memory_max_outstanding);
    return s;
}

} // namespace texsim::timing
