// Level of detail on curved surfaces (SPEC §4.2 applied to the free forms of §4.6).
//
// The paper's filter diameter Ø = 2·δ·D²/d, δ = max(δx, δy) = max(a, 1)/f (a = camera.pixel_aspect,
// view.hpp), with D the eye-to-hit distance and d the
// eye's distance to the surface's tangent plane at the hit, in object units (÷ σ_min, the
// smallest placement scale), times the mapping's local texel scale s = max(s_U, s_V), texels
// per object unit along U and V at the hit (docs/stage_volume.md derives them):
//   linear                s_U = w/2,          s_V = h/2
//   cylindrical           s_U = w/(2π·ρ),     s_V = h/2
//   spherical_colatitude  s_U = w/(2π·ρ),     s_V = h/(2π·R)
//   spherical (paper)     s_U = w/(2π·ρ),     s_V = (h/π)·R/(4ρ² + Z²)
// (w, h: level-0 texture size, ρ = √(X² + Y²), R = √(X² + Y² + Z²)). In the log domain, with
// Ø_obj = δ·D²/(d·σ_min) and F the footprint factor (lod.footprint):
//   λ = log2 F + log2 Ø_obj + max(log2 s_U, log2 s_V)
// Poles: U's scale grows as 1/ρ. A pixel's footprint cannot hold more than the whole turn of U
// (w texels), so ρ is taken as ρ_eff = max(ρ, Ø_obj/2) (and R as max(R, Ø_obj/2)): λ rises
// continuously towards the pole and stops at about log2(F·w/π), the coarse end of the chain;
// the pixels where the clamp acts carry kSurfacePole (kSurfaceOrigin). The seam needs nothing:
// the scales do not depend on U.
//
// Datapath: integers only. log2 of D² and d (mantissa·2^exp from the ray unit) and of the
// integers X² + Y², X² + Y² + Z², 4(X² + Y²) + Z² of the quantised object coordinates by the
// LOD stage's log2 unit (leading-zero count + mantissa table, LodUnit::log2_mantissa); a
// square root is half a log2. Then the binding's bias and clamps and the level selection of
// the planar LOD stage (lod.hpp).
#pragma once

#include <cstdint>

#include "texsim/config.hpp"
#include "texsim/fixed.hpp"
#include "texsim/lod.hpp"
#include "texsim/volume.hpp"

namespace texsim {

struct Object; // a free form of the scene (texsim/scene.hpp)

// A positive distance from the ray unit: mant·2^exp, mant ∈ [0.5, 1) (u0.40, rounded half up
// from the double), exp −1000 … 1000; mant = 0 means 0.
struct SurfaceDistance {
    WMantissa mant;
    std::int32_t exp = 0;
    double to_double() const;
};
SurfaceDistance quantise_distance(double v); // v ≥ 0, finite

// Per free-form binding, made once by setup (constants rounded to lod.log2_frac_bits).
struct SurfaceLodSetup {
    VolumeMapping mapping = VolumeMapping::Linear;
    Log2Value k_footprint; // log2(δ/σ_min): log2 Ø_obj = log2 D² − log2 d + k_footprint
    Log2Value k_u, k_v;    // log2 F + the constant part of log2 s_U, log2 s_V
    LodSetup select;       // bias, clamps, levels, filter (k_plane unused)
    // The same constants in double (the end-to-end golden uses these).
    double k_footprint_exact = 0, k_u_exact = 0, k_v_exact = 0;
};
SurfaceLodSetup make_surface_lod_setup(const View& view, const Object& object, int tex_width,
                                       int tex_height, int levels, const TextureBinding& binding,
                                       const HardwareConfig& cfg);

struct SurfaceLodIn {
    MappingIn coord;            // quantised object coordinates of the hit
    SurfaceDistance dist2;      // D², world units²
    SurfaceDistance plane_dist; // d, world units
};

enum SurfaceLodFlags : std::uint8_t {
    kSurfacePole = 1,    // ρ < Ø_obj/2: U's scale limited to the footprint (the pole rule)
    kSurfaceOrigin = 2,  // R < Ø_obj/2: the radial terms limited likewise
    kSurfaceGrazing = 4, // d = 0 (the ray grazes the surface): λ = max_lod
};

struct SurfaceLodOut {
    LodOut lod;
    Log2Value log2_footprint;   // log2 Ø_obj (object units), −128 … 127.99
    Log2Value log2_su, log2_sv; // log2 F·s_U, log2 F·s_V with the pole rule
    std::uint8_t flags = 0;     // SurfaceLodFlags
};

class SurfaceLodUnit {
public:
    explicit SurfaceLodUnit(const HardwareConfig& cfg);
    SurfaceLodOut compute(const SurfaceLodSetup& s, const SurfaceLodIn& in) const;

private:
    std::int64_t log2_integer(std::uint64_t n) const;    // log2 n, 16 fraction bits; n > 0
    std::int64_t log2_distance(SurfaceDistance v) const; // 16 fraction bits; mant > 0
    LodUnit log2_;
    int coord_frac_;
};

// Golden models (double).
// The datapath's formula on the same inputs with exact log2 (stage-local).
struct SurfaceLodGolden {
    LodGolden select;
    double log2_footprint = 0, log2_su = 0, log2_sv = 0; // as in SurfaceLodOut
    std::uint8_t flags = 0;
};
SurfaceLodGolden surface_lod_formula(const SurfaceLodSetup& s, double x, double y, double z,
                                     double dist2, double plane_dist, bool exact_constants);

// The footprint by ray differentials (Igehy 1999): the hit point's derivatives across the
// pixel grid on the tangent plane (dp_dx, dp_dy, object units per pixel), through the
// Jacobian of the mapping at the object point (x, y, z) (texels per object unit), then the
// major axis of the footprint ellipse as in the planar study: log2(F·major), unclamped
// (+∞ on the axis of an angular mapping).
double surface_lod_ellipse(VolumeMapping m, const glm::dvec3& p, const glm::dvec3& dp_dx,
                           const glm::dvec3& dp_dy, int tex_width, int tex_height,
                           const HardwareConfig& cfg);

} // namespace texsim
