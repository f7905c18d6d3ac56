// Level-of-detail stage (SPEC §4.2).
//
// The paper's filter diameter Ø = 2·δ·D²/d ≈ 2·δ·Z²/d (δ = max(δx, δy) = max(a, 1)/f the
// sampling interval, a = camera.pixel_aspect the pixel's width over its height, D eye-to-hit
// distance, d eye to plane distance, Z = f/W), in texels Ø·s with s the texels per world unit along
// the denser texture axis. With footprint factor F (lod.footprint: 1 = `vulkan`, the same isotropic
// formula at one texel per pixel, on average 0.12 level below Vulkan's ρ_max (docs/verifier.md);
// 2 = `paper`, the paper's two texels per pixel):
//   λ = K_plane − 2·log2(W),   K_plane = log2(F·s·max(a, 1)·f/d)   (lod.distance = z)
//   λ += log2(1 + (a²·Xs² + Ys²)/f²)   (= log2(D²/Z²))             (lod.distance = exact)
// log2 by leading-zero count (done by the perspective stage: W = w_mant·2^w_exp) plus a
// 2^k-entry mantissa table with linear interpolation. Then the binding's bias and clamps,
// fine level ⌊λ⌋, coarse = fine + 1, γ = frac(λ).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "texsim/config.hpp"
#include "texsim/fixed.hpp"
#include "texsim/perspective.hpp"
#include "texsim/sampler.hpp"
#include "texsim/view.hpp"

namespace texsim {

struct Object; // a plane of the scene (texsim/scene.hpp)

// λ: s5.8, −16 … +15.996 levels (D3D11 8.8, radv/NVK 8 fraction bits); lod.lambda_frac_bits used.
using Lambda = SFixed<13, 5, Quant::RoundHalfUp, Overflow::Saturate>;
// γ = frac(λ), the coarse level's weight: u0.8, 0 … 0.996.
using LodWeight = UFixed<8, 0>;
// log2 values inside the stage: s8.16 container, lod.log2_frac_bits used; −128 … +127.99.
using Log2Value = SFixed<24, 8, Quant::RoundHalfUp, Overflow::Saturate>;

// 1/f² and a²/f² of the exact-D term: u8.40, truncated from the double (setup clamps to its top).
using InvFocal2 = UFixed<48, 8>;

// Per plane and binding, made once by setup.
struct LodSetup {
    Log2Value k_plane;                 // log2(F·s·f/d), quantised
    double k_plane_exact = 0;          // the same in double
    Lambda bias, min_lod, max_lod;     // the binding's, quantised
    int levels = 1;                    // mip levels of the texture (≥ 1)
    Filter filter = Filter::Trilinear; // trilinear: two levels; else one (nearest level)
    // exact-D term D²/Z² = 1 + (a²·Xs² + Ys²)/f²: 1/f² and a²/f² (a = camera.pixel_aspect)
    InvFocal2 inv_focal2, inv_focal2_x;
    double focal = 1;        // setup only
    double pixel_aspect = 1; // setup only
    int width = 1, height = 1; // screen size, for 2·Xs = 2x + 1 − width, 2·Ys = height − 2y − 1
};

enum LodFlags : std::uint8_t {
    kMagnified = 1,   // λ < 0: level 0 only, λ goes on to the contour stage
    kClampedLow = 2,  // λ hit min_lod (after bias)
    kClampedHigh = 4, // λ hit max_lod, or the selected level was clamped to the last level
    kNoW = 8,         // w_mant = 0 (pixel behind the eye): no log2; outputs are zero
};

struct LodOut {
    Lambda lambda;           // after bias and clamps
    std::uint8_t fine = 0;   // level of the first lookup, 0 … levels−1
    std::uint8_t coarse = 0; // fine + 1 clamped (== fine for one-level filters)
    LodWeight gamma;         // weight of the coarse level (0 for one-level filters)
    std::uint8_t flags = 0;
};

struct LodIn {
    WMantissa w_mant; // from the perspective stage
    std::int32_t w_exp = 0;
    int x = 0, y = 0; // pixel, for the exact-D term
};

// What the LOD reads of a binding's setup and of the unit's knobs, for the lane code
// (src/lod/lod-inl.h) that every path runs: the unit here and the fast path's batches.
struct LodConstants {
    // LodUnit::log2_pairs(): entry i is log2_table[i] | log2_table[i + 1] << 32 (one read gives
    // both ends of the interpolation).
    const std::int64_t* log2_pairs = nullptr;
    int log2_table_bits = 0, log2_frac_bits = 0, lambda_frac_bits = 0;
    bool interpolate = false, exact_distance = false;
    // K_plane, bias and the clamps, raw with Log2Value::frac_bits fraction bits.
    std::int64_t k_plane = 0, bias = 0, min_lod = 0, max_lod = 0;
    std::uint64_t inv_focal2 = 0, inv_focal2_x = 0; // LodSetup's, raw (u8.40)
    int width = 1, height = 1;                      // screen, for the exact-D term
    bool trilinear = true;                          // two levels (else Vulkan's nearest level)
    int last_level = 0;                             // levels − 1
};

class LodUnit {
public:
    explicit LodUnit(const HardwareConfig& cfg);
    // The LOD's constants for binding `s` (they point into this unit's log2 table).
    LodConstants constants(const LodSetup& s) const;
    LodOut compute(const LodSetup& s, const LodIn& in) const;
    // compute()'s last steps alone, for any λ before the bias (raw with Log2Value fraction
    // bits): the bias and clamps, the rounding and the level selection of binding `s` (the
    // curved surfaces' LOD ends here too).
    LodOut select(const LodSetup& s, std::int64_t lambda) const;
    // log2 of a normalised mantissa m ∈ [0.5, 1) by table and interpolation: −1 … 0.
    Log2Value log2_mantissa(WMantissa m) const;
    // The log2 ROM: log2(1 + i/2^k), raw with lod.log2_frac_bits fraction bits, 2^k + 1 entries.
    const std::vector<std::int64_t>& log2_table() const { return table_; }
    // Entry i: table[i] | table[i + 1] << 32 (every entry is below 2^17), 2^k entries.
    const std::vector<std::int64_t>& log2_pairs() const { return pairs_; }

private:
    int table_bits_, log2_frac_bits_, lambda_frac_bits_;
    bool interpolate_, exact_distance_;
    std::vector<std::int64_t> table_; // log2(1 + i/2^k), raw with log2_frac_bits, 2^k + 1 entries
    std::vector<std::int64_t> pairs_;
};

// K_plane from the exact geometry: F·s·f/d with s = max(tex_width/|u_axis|,
// tex_height/|v_axis|) texels per world unit and d the eye's distance to the plane (a plane
// through the eye gets the largest K_plane). levels ≥ 1.
LodSetup make_lod_setup(const View& view, const Object& plane, int tex_width, int tex_height,
                        int levels, const TextureBinding& binding, const HardwareConfig& cfg);

// Golden LOD (double).
struct LodGolden {
    double lambda = 0; // after bias and clamps, same formula as the hardware (stage-local)
    double gamma = 0;
    int fine = 0, coarse = 0;
};
// Stage-local: the same inputs (quantised K_plane, w_mant, w_exp), exact log2.
LodGolden lod_golden_local(const LodSetup& s, const LodIn& in, const HardwareConfig& cfg);

// The three diameters of the LOD study, as unclamped λ = log2(F·Ø_tex) from exact geometry:
struct LodStudy {
    double paper_exact_d = 0; // 2δD²/d with the true D
    double paper_z = 0;       // 2δZ²/d
    double ellipse = 0;       // F × the major axis of the pixel's footprint ellipse (Jacobian)
};
LodStudy lod_study(const View& view, const Object& plane, int tex_width, int tex_height,
                   const HardwareConfig& cfg, double x, double y);
// What lod_study reads of a plane and the configuration, made once per binding (the first
// form above makes it on every call).
struct LodStudyPlane {
    double footprint = 0;           // F (lod.footprint)
    double density = 0;             // texels per unit of the plane
    double distance = 0;            // d, eye to plane
    std::array<glm::dvec3, 3> rows; // the plane solved in camera space (m_u, m_v, m_w)
    bool ok = false;                // false for a degenerate plane
};
LodStudyPlane make_lod_study_plane(const View& view, const Object& plane, int tex_width,
                                   int tex_height, const HardwareConfig& cfg);
LodStudy lod_study(const LodStudyPlane& sp, const View& view, double x, double y);
// From a golden λ before the bias: adds the bias, clamps to [min_lod, max_lod], then selects
// levels and γ the way the hardware does (trilinear: ⌊λ⌋ and ⌊λ⌋+1; one-level filters:
// Vulkan's nearest level ⌈λ + 0.5⌉ − 1).
LodGolden lod_select(const LodSetup& s, double lambda_unbiased);

} // namespace texsim
