// Latency and initiation interval of every clocked stage of the texture unit, derived from the
// hardware configuration (SPEC §5). One place holds the formulas; docs/timing.md states them.
//
// Convention: a stage of latency L accepts a transaction at cycle t and pushes it into its
// output FIFO at the end of cycle t + L − 1, so the next stage can accept it at cycle t + L.
// The initiation interval II is the number of cycles before the stage accepts the next one.
#pragma once

#include <cstdint>

#include "texsim/config.hpp"

namespace texsim::timing {

struct StageTiming {
    // Perspective: 1 cycle forward-difference accumulate, 1 cycle leading-zero count and seed
    // table look-up, 2 dependent multiplies per Newton–Raphson step x' = x·(2 − w·x), and one
    // multiply u = U·(1/W) (v in parallel): 2 + (2·newton_steps + 1)·mul_latency. II 1.
    int perspective = 0;
    // LOD: leading-zero count, mantissa table look-up, the interpolation multiply (if
    // lod.log2_interpolate), then K − 2·log2 W with bias and clamps: 3 + interp·mul_latency.
    int lod = 0;
    int address = 0;         // timing.address_latency (both levels in parallel). II 1.
    int filter_pass = 0;     // timing.filter_latency: one bilinear pass (lerps + γ blend)
    int bilinear_units = 1;  // timing.bilinear_units
    int contour = 0;         // shift-add sharpening: the γ'·x multiply and an add: mul_latency+1
    int cache_ports = 1;     // cache.ports: lines the tag (and data) arrays serve per cycle
    int fifo_depth = 1;      // timing.fifo_depth
    int fragment_fifo = 1;   // timing.fragment_fifo
    int memory_latency = 0;  // memory.latency
    int line_transfer = 1;   // ⌈cache.line_bytes / memory.bytes_per_cycle⌉
    int max_outstanding = 1; // memory.max_outstanding

    // Tag check and data read of a pixel that touches `lines` distinct cache lines: the
    // arrays serve cache.ports lines per cycle, at least one cycle: max(1, ⌈lines/ports⌉).
    int lines_interval(int lines) const;
    // Filter: `passes` bilinear passes on bilinear_units units: II = max(1, ⌈passes/units⌉),
    // latency = filter_latency + II − 1 (the passes enter one per cycle, ATTILA's loops).
    int filter_interval(int passes) const;
    int filter_latency(int passes) const { return filter_pass + filter_interval(passes) - 1; }
};

StageTiming stage_timing(const HardwareConfig& cfg);

} // namespace texsim::timing
