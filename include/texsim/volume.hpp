// Object-to-texture coordinate transforms M → T of free forms and volumes (SPEC §4.6), the
// paper's three, in fixed point:
//   linear       U = (1+X)/2,             V = (1+Y)/2,                  W = (1+Z)/2
//   cylindrical  U = 1/2 + atan2(Y, X)/2π, V = (1+Z)/2,                  W = 2·√(X²+Y²)
//   spherical    U = 1/2 + atan2(Y, X)/2π, V = atan2(2·√(X²+Y²), Z)/2π,  W = 2·√(X²+Y²+Z²)
// The paper prints cylindrical V = (1+Y)/2 (a misprint: Y already sets U; the axis is Z) and
// spherical U = Arctan(Y/X)/2π, V = Arctan(2√(X²+Y²)/Z)/2π, read here with the quadrant-correct
// atan2 (docs/stage_volume.md). Angles are in turns; U is taken modulo 1 into [0, 1) with its
// seam on atan2's branch cut (the −X half axis, where atan2 jumps from +π to −π).
//
// Angles by CORDIC (vectoring mode, volume.cordic_iterations micro-rotations), square roots by
// digit recurrence (one result bit per step). Integer arithmetic only; the CORDIC's arctangent
// ROM is filled once at construction (setup).
#pragma once

#include <cstdint>
#include <vector>

#include "texsim/config.hpp"
#include "texsim/fixed.hpp"

namespace texsim {

// Object coordinates X, Y, Z: s2.24 container, −2 … 2 − 2^−24; volume.coord_frac_bits (8 … 24)
// of the fraction bits are used (values should lie on that grid, as quantise_object_coord makes
// them; the unit rounds others half up with keep_frac and then floors a saturated top value).
using ObjectCoord = SFixed<26, 2, Quant::RoundHalfUp, Overflow::Saturate>;
// Mapped texture coordinates U, V, W: s4.24 container, −8 … 8 − 2^−24. Ranges: linear
// −0.5 … 1.5; angular U 0 … 1 − 2^−A, angular V 0 … 0.5 (turns); radial W 0 … 4√3 ≈ 6.93.
// Fraction bits used: A = volume.angle_frac_bits for angles, C = volume.coord_frac_bits for
// linear and radial values (low bits below them are zero).
using MappedCoord = SFixed<28, 4, Quant::RoundHalfUp, Overflow::Saturate>;

enum class VolumeMapping : std::uint8_t {
    Linear,
    Cylindrical,
    Spherical,           // V = atan2(2·√(X²+Y²), Z)/2π: the paper's formula, factor 2 kept
    SphericalColatitude, // V = atan2(√(X²+Y²), Z)/2π: the colatitude θ/2π (no factor 2)
};
const char* to_string(VolumeMapping m);

enum VolumeFlags : std::uint8_t {
    kVolumePole = 1,   // angular mappings, X = Y = 0: U undefined, returned as 1/2 (the +X way)
    kVolumeSeam = 2,   // angular mappings, Y = 0 and X < 0: on the branch cut, U = 0 exactly
    kVolumeOrigin = 4, // spherical, X = Y = Z = 0: V undefined, returned as 0
};

struct MappingIn {
    ObjectCoord x, y, z;
};

struct MappingOut {
    MappedCoord u, v, w;
    std::uint8_t flags = 0; // VolumeFlags
};

// CORDIC internals, in units of the raw integers.
constexpr int kCordicGuardBits = 8;      // extra bits of the angle accumulator and x, y registers
constexpr int kNormalisedCoordBits = 28; // spherical V: max(|X|,|Y|,|Z|) normalised to 2^27…2^28

// An angle from the CORDIC before its final rounding: turns with A + kCordicGuardBits fraction
// bits, in −1/2 − ε … 1/2 + ε (ε = the residual of the last micro-rotation).
struct CordicAngle {
    std::int64_t turns = 0;
    bool pole = false; // x = y = 0: angle 0 by definition
};

class CordicAtan2 {
public:
    CordicAtan2(int iterations, int angle_frac_bits);
    // atan2(y, x)/2π of any integers with |x|, |y| < 2^40. The axes are exact (zero detect),
    // (0, 0) gives 0 and the pole flag. Other inputs: normalised so max(|x|, |y|) has its
    // leading one at bit A + guard − 1, rotated into the right half plane (±1/2 turn), then
    // `iterations` micro-rotations by atan(2^−i), i = 0 … n−1.
    CordicAngle atan2_turns(std::int64_t y, std::int64_t x) const;
    int iterations() const { return int(table_.size()); }
    int accumulator_frac_bits() const { return accum_frac_; }
    // atan(2^−i)/2π in units of 2^−(A + guard), rounded to nearest: the ROM.
    const std::vector<std::int64_t>& table() const { return table_; }

private:
    int accum_frac_;
    std::vector<std::int64_t> table_;
};

// Digits (steps) of each square root of the mapping unit: its radicands are below 4^30
// (src/volume/mapping.cpp); the timing model charges them (sim/timing/stage_timing.hpp).
constexpr int kMappingSqrtSteps = 30;

// Square root by digit recurrence (restoring, one result bit per step, two radicand bits in):
// floor(√n) for n < 4^steps, and the remainder n − root². `steps` ≤ 32.
struct SqrtResult {
    std::uint64_t root = 0, remainder = 0;
};
SqrtResult sqrt_digit_recurrence(std::uint64_t n, int steps);
// √n rounded to nearest (remainder > root ⇔ √n > root + 1/2; never a tie for integer n).
std::uint64_t sqrt_rounded(std::uint64_t n, int steps);

class VolumeMappingUnit {
public:
    explicit VolumeMappingUnit(const HardwareConfig& cfg);
    MappingOut map(VolumeMapping m, const MappingIn& in) const;
    const CordicAtan2& cordic() const { return cordic_; }
    int coord_frac_bits() const { return coord_frac_; }
    int angle_frac_bits() const { return angle_frac_; }

private:
    MappingOut linear(std::int64_t x, std::int64_t y, std::int64_t z) const;
    MappingOut angular(VolumeMapping m, std::int64_t x, std::int64_t y, std::int64_t z) const;
    std::int64_t round_angle(std::int64_t accumulator_turns) const; // to A fraction bits

    int coord_frac_, angle_frac_;
    CordicAtan2 cordic_;
};

// An object coordinate from a double (setup, testbench): rounded half up to
// volume.coord_frac_bits fraction bits, saturated to −2 … 2 − 2^−C (on the grid).
ObjectCoord quantise_object_coord(double x, int coord_frac_bits);

// (a − b) modulo one turn, in −1/2 … 1/2 − 2^−24: the difference of two U values across the
// seam (a derivative of U for the LOD must use this, never a − b).
MappedCoord wrapped_turn_difference(MappedCoord a, MappedCoord b);

// Golden: the same formulas in double (std::atan2, std::sqrt), exact U modulo 1.
struct MappingGolden {
    double u = 0, v = 0, w = 0;
};
MappingGolden mapping_golden(VolumeMapping m, double x, double y, double z);

} // namespace texsim
