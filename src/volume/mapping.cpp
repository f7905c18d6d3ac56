// The paper's object-to-texture transforms M → T (SPEC §4.6): linear, cylindrical, spherical.
// Fixed point on the raw integers of the formats in volume.hpp; goldens in double.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "texsim/volume.hpp"

namespace texsim {
namespace {

constexpr int kMappedFrac = MappedCoord::frac_bits; // 24
constexpr int kObjectFrac = ObjectCoord::frac_bits; // 24
static_assert(kMappedFrac == 24 && kObjectFrac == 24, "containers hold 24 fraction bits");
// Radicands: 4·(X² + Y² + Z²) < 4·3·2^50 (|raw| ≤ 2^25 at 24 bits), and the normalised
// 4·(Xn² + Yn²) < 2^59: both below 4^30.
constexpr int kSqrtSteps = kMappingSqrtSteps;
static_assert(kSqrtSteps == 30, "the radicands above need 30 digits");

MappedCoord mapped(std::int64_t raw, int frac_bits) {
    return MappedCoord::from_raw(raw * (std::int64_t(1) << (kMappedFrac - frac_bits)));
}

std::uint64_t square(std::int64_t v) {
    return std::uint64_t(v) * std::uint64_t(v); // |v| < 2^32: no overflow, sign irrelevant
}

std::uint64_t magnitude(std::int64_t v) {
    return v < 0 ? std::uint64_t(0) - std::uint64_t(v) : std::uint64_t(v);
}

} // namespace

const char* to_string(VolumeMapping m) {
    switch (m) {
    case VolumeMapping::Linear:
        return "linear";
    case VolumeMapping::Cylindrical:
        return "cylindrical";
    case VolumeMapping::Spherical:
        return "spherical";
    case VolumeMapping::SphericalColatitude:
        return "spherical_colatitude";
    }
    return "?";
}

VolumeMappingUnit::VolumeMappingUnit(const HardwareConfig& cfg)
    : coord_frac_(int(cfg.volume_coord_frac_bits)), angle_frac_(int(cfg.volume_angle_frac_bits)),
      cordic_(int(cfg.volume_cordic_iterations), int(cfg.volume_angle_frac_bits)) {
    if (coord_frac_ < 1 || coord_frac_ > kObjectFrac || angle_frac_ < 1 ||
        angle_frac_ > kMappedFrac)
        throw std::invalid_argument("volume: coord and angle fraction bits must be 1…24");
}

MappingOut VolumeMappingUnit::map(VolumeMapping m, const MappingIn& in) const {
    // Raw integers on the C-bit grid: X = x·2^−C, |x| ≤ 2^(C+1).
    const int drop = kObjectFrac - coord_frac_;
    const std::int64_t x = std::int64_t(in.x.keep_frac(coord_frac_).raw()) >> drop;
    const std::int64_t y = std::int64_t(in.y.keep_frac(coord_frac_).raw()) >> drop;
    const std::int64_t z = std::int64_t(in.z.keep_frac(coord_frac_).raw()) >> drop;
    return m == VolumeMapping::Linear ? linear(x, y, z) : angular(m, x, y, z);
}

MappingOut VolumeMappingUnit::linear(std::int64_t x, std::int64_t y, std::int64_t z) const {
    // (1 + X)/2 = (2^C + x)/2 LSBs, rounded half up: one adder and a shift.
    const std::int64_t one = std::int64_t(1) << coord_frac_;
    MappingOut out;
    out.u = mapped((one + x + 1) >> 1, coord_frac_);
    out.v = mapped((one + y + 1) >> 1, coord_frac_);
    out.w = mapped((one + z + 1) >> 1, coord_frac_);
    return out;
}

std::int64_t VolumeMappingUnit::round_angle(std::int64_t accumulator_turns) const {
    // Half up from A + guard to A fraction bits (arithmetic shift: a floor).
    return (accumulator_turns + (std::int64_t(1) << (kCordicGuardBits - 1))) >> kCordicGuardBits;
}

MappingOut VolumeMappingUnit::angular(VolumeMapping m, std::int64_t x, std::int64_t y,
                                      std::int64_t z) const {
    MappingOut out;
    const std::int64_t half = std::int64_t(1) << (angle_frac_ - 1); // 1/2 turn, A bits
    const std::int64_t turn_mask = (std::int64_t(1) << angle_frac_) - 1;

    // U = 1/2 + atan2(Y, X)/2π modulo 1: the seam (U jumping from 1 − ε to 0) lies on atan2's
    // branch cut, Y = 0, X < 0, where U = 0 exactly.
    const CordicAngle azimuth = cordic_.atan2_turns(y, x);
    if (azimuth.pole) out.flags |= kVolumePole;
    if (y == 0 && x < 0) out.flags |= kVolumeSeam;
    out.u = mapped((round_angle(azimuth.turns) + half) & turn_mask, angle_frac_);

    const std::uint64_t rho2 = square(x) + square(y);
    if (m == VolumeMapping::Cylindrical) {
        const std::int64_t one = std::int64_t(1) << coord_frac_;
        out.v = mapped((one + z + 1) >> 1, coord_frac_);
        // W = 2·√(X² + Y²) = √(4·(x² + y²)) LSBs, correctly rounded.
        out.w = mapped(std::int64_t(sqrt_rounded(4 * rho2, kSqrtSteps)), coord_frac_);
        return out;
    }

    out.w = mapped(std::int64_t(sqrt_rounded(4 * (rho2 + square(z)), kSqrtSteps)), coord_frac_);
    if (x == 0 && y == 0 && z == 0) {
        out.flags |= kVolumeOrigin;
        out.v = mapped(0, angle_frac_);
        return out;
    }
    // V = atan2(k·√(X² + Y²), Z)/2π, k = 2 (paper) or 1 (colatitude). The root feeds the
    // CORDIC, so X, Y, Z are first normalised together (the angle is scale invariant): the
    // largest magnitude's leading one at bit 27, so the rounded root carries ≥ 27 significant
    // bits even for coordinates a few LSBs from the origin.
    const int lead = std::bit_width(std::max({magnitude(x), magnitude(y), magnitude(z)}));
    const std::int64_t scale = std::int64_t(1) << (kNormalisedCoordBits - lead); // lead ≤ 26
    const std::int64_t xn = x * scale, yn = y * scale, zn = z * scale;
    const std::uint64_t k2 = m == VolumeMapping::Spherical ? 4 : 1;
    const auto rho = std::int64_t(sqrt_rounded(k2 * (square(xn) + square(yn)), kSqrtSteps));
    const CordicAngle polar = cordic_.atan2_turns(rho, zn);
    // rho ≥ 0: the angle lies in [0, 1/2]; the CORDIC's residual may overshoot by < 1 LSB.
    out.v = mapped(std::clamp<std::int64_t>(round_angle(polar.turns), 0, half), angle_frac_);
    return out;
}

ObjectCoord quantise_object_coord(double x, int coord_frac_bits) {
    // Saturate onto the C-bit grid's own range first: rounding 2 − 2^−24 half up to C bits
    // would carry past the top and saturate off the grid.
    const double top = 2 - std::ldexp(1.0, -coord_frac_bits);
    if (!std::isfinite(x)) throw std::domain_error("non-finite object coordinate");
    // One rounding, half up, straight onto the C-bit grid (|x|·2^C < 2^25: the sum is exact).
    // Rounding to 24 bits first and then to C would round twice: a value just below a C-grid
    // half can reach the half on the 24-bit grid and then round up.
    const double scaled = std::ldexp(std::clamp(x, -2.0, top), coord_frac_bits);
    const std::int64_t q = std::int64_t(std::floor(scaled + 0.5));
    return ObjectCoord::from_raw(q *
                                 (std::int64_t(1) << (ObjectCoord::frac_bits - coord_frac_bits)));
}

MappedCoord wrapped_turn_difference(MappedCoord a, MappedCoord b) {
    constexpr std::int64_t half = std::int64_t(1) << (kMappedFrac - 1);
    constexpr std::int64_t mask = (std::int64_t(1) << kMappedFrac) - 1;
    const std::int64_t d = std::int64_t(a.raw()) - std::int64_t(b.raw());
    return MappedCoord::from_raw(((d + half) & mask) - half);
}

MappingGolden mapping_golden(VolumeMapping m, double x, double y, double z) {
    MappingGolden g;
    if (m == VolumeMapping::Linear) {
        g.u = (1 + x) / 2;
        g.v = (1 + y) / 2;
        g.w = (1 + z) / 2;
        return g;
    }
    constexpr double two_pi = 2 * std::numbers::pi;
    g.u = 0.5 + std::atan2(y, x) / two_pi; // atan2 ∈ [−π, π]: u ∈ [0, 1]
    if (g.u >= 1) g.u -= 1;
    const double rho = std::sqrt(x * x + y * y);
    if (m == VolumeMapping::Cylindrical) {
        g.v = (1 + z) / 2;
        g.w = 2 * rho;
        return g;
    }
    const double k = m == VolumeMapping::Spherical ? 2.0 : 1.0;
    g.v = std::atan2(k * rho, z) / two_pi;
    g.w = 2 * std::sqrt(x * x + y * y + z * z);
    return g;
}

} // namespace texsim
