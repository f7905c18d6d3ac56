// Latency and initiation interval of every clocked stage of the texture unit, derived from the
// hardware configuration (SPEC §5). One place holds the formulas; docs/timing.md states them.
//
// Convention: a stage of latency L accepts a transaction at cycle t and pushes it into its
// output FIFO at the end of cycle t + L − 1, so the next stage can accept it at cycle t + L.
// The initiation interval II is the number of cycles before the stage accepts the next one.
#pragma once

#include <cstdint>

#include "texsim/config.hpp"
#include "texsim/volume.hpp"

namespace texsim::timing {

// What a free-form pixel asks of the unit beyond a planar one (TextureMemory::describe fills it
// from the PixelResult): the mapping unit, the curved-surface LOD, the 3D lookups (a chain's
// and the ray march's samples) and Phong.
struct FreeformWork {
    bool present = false; // the pixel is a free form's: mapping unit instead of perspective
    VolumeMapping mapping = VolumeMapping::Linear;
    bool surface_lod = false; // textured: the curved-surface LOD instead of the planar one
    int volume_lookups = 0;   // 3D texture lookups: a chain's, and one per ray-march sample
                              // (describe() adds their filter passes to PixelWork's)
    int phong_lights = 0;     // Phong shaded (lit): the scene's lights, else 0
    int shininess = 0;        // the material's exponent (lit pixels)
};

// A pixel's cycles in the stages whose work depends on it, from its PixelWork.
struct PixelCharges {
    int front_ii = 1, front_latency = 1; // perspective, or the mapping unit
    int lod_latency = 1;                 // planar or curved-surface LOD (II 1)
    int filter_passes = 0;               // PixelWork::filter_passes (3D lookups included)
    int filter_extra_latency = 0;        // Phong after the filter
    int phong_ii = 1;                    // one light per cycle
};

struct StageTiming {
    // Perspective: 1 cycle forward-difference accumulate, 1 cycle leading-zero count and seed
    // table look-up, 2 dependent multiplies per Newton–Raphson step x' = x·(2 − w·x), and one
    // multiply u = U·(1/W) (v in parallel): 2 + (2·newton_steps + 1)·mul_latency. II 1.
    int perspective = 0;
    // LOD: leading-zero count, mantissa table look-up, the interpolation multiply (if
    // lod.log2_interpolate), then K − 2·log2 W with bias and clamps: 3 + interp·mul_latency.
    int lod = 0;
    int address = 0;        // timing.address_latency (both levels in parallel). II 1.
    int filter_pass = 0;    // timing.filter_latency: one bilinear pass (lerps + γ blend)
    int bilinear_units = 1; // timing.bilinear_units
    int contour = 0;        // shift-add sharpening: the γ'·x multiply and an add: mul_latency+1
    // Free forms (docs/timing.md "Free forms"). CORDICs and square roots are iterative units:
    // a CORDIC is busy C = ⌈volume.cordic_iterations / timing.cordic_per_cycle⌉ cycles, a
    // square root S = ⌈30 digits / timing.sqrt_per_cycle⌉.
    int mul = 1;    // timing.mul_latency
    int cordic = 1; // cycles of one CORDIC atan2
    int sqrt = 1;   // cycles of one digit-recurrence square root
    bool log2_interp = true;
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

    // The mapping unit (in the perspective stage's place for a free-form pixel; the ray's hit
    // comes from the testbench). linear: one adder and shift, L 1, II 1. cylindrical: U's
    // CORDIC beside W's square root: L = 1 + max(C, S) + 1 (normalise, iterate, round), II =
    // max(C, S). spherical, spherical_colatitude: W's root and U's CORDIC beside ρ's root
    // feeding V's CORDIC (each its own unit): L = 1 + S + C + 1, II = max(C, S).
    int mapping_latency(VolumeMapping m) const;
    int mapping_interval(VolumeMapping m) const;
    // The curved-surface LOD (in the LOD stage's place): the squares X², Y², Z² (one multiply;
    // angular mappings only), the log2 units side by side (3 + interpolation multiply, as the
    // planar LOD), then the sums, the max and the selection (1): II 1.
    int surface_lod_latency(VolumeMapping m) const;
    // Phong after the filter, per light one per cycle (II = lights): N·L (one multiply, two
    // adds), R = 2(N·L)N − L (a multiply, an add), R·V (a multiply, two adds), (R·V)^n by
    // squaring (bit_width(n) − 1 squares and popcount(n) − 1 multiplies), kd·(N·L)·C and
    // ks·spec (two multiplies, an add): (5 + P)·mul + 6 with P the power's multiplies, + one
    // cycle per further light.
    int phong_latency(int shininess, int lights) const;
    // Each 3D lookup (8 voxels) is two bilinear passes through the filter.
    static constexpr int kPassesPer3dLookup = 2;
    PixelCharges charges(const FreeformWork& f, int passes) const;
};

StageTiming stage_timing(const HardwareConfig& cfg);

} // namespace texsim::timing
