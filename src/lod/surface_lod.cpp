// LOD on curved surfaces: setup (double, once per binding), the per-pixel datapath (integers)
// and the golden models (docs/stage_volume.md, "LOD on curved surfaces").
#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include <glm/geometric.hpp>

#include "texsim/scene.hpp"
#include "texsim/surface_lod.hpp"

namespace texsim {

namespace {

constexpr int kLogFrac = Log2Value::frac_bits; // 16: internal λ arithmetic
constexpr int kLambdaFrac = Lambda::frac_bits; // 8
constexpr int kMantFrac = WMantissa::frac_bits;
constexpr std::int64_t kOne = std::int64_t(1) << kLogFrac;

double footprint_factor(const HardwareConfig& cfg) {
    return cfg.lod_footprint == 0 ? 1.0 : 2.0;
}

bool angular(VolumeMapping m) {
    return m != VolumeMapping::Linear;
}

// Constant parts of log2 s_U and log2 s_V (texels per object unit), see surface_lod.hpp.
double log2_scale_u(VolumeMapping m, int w) {
    return angular(m) ? std::log2(w / (2 * std::numbers::pi)) : std::log2(w / 2.0);
}
double log2_scale_v(VolumeMapping m, int h) {
    switch (m) {
    case VolumeMapping::Linear:
    case VolumeMapping::Cylindrical:
        return std::log2(h / 2.0);
    case VolumeMapping::SphericalColatitude:
        return std::log2(h / (2 * std::numbers::pi));
    case VolumeMapping::Spherical:
        return std::log2(h / std::numbers::pi);
    }
    return 0;
}

Log2Value quantised(double v, const HardwareConfig& cfg) {
    return Log2Value::from_double(v).keep_frac(int(cfg.lod_log2_frac_bits));
}

Log2Value to_log2_value(std::int64_t raw) {
    return Log2Value::from_raw(raw);
} // saturates

} // namespace

double SurfaceDistance::to_double() const {
    return std::ldexp(mant.to_double(), exp);
}

SurfaceDistance quantise_distance(double v) {
    SurfaceDistance d;
    if (!(v > 0) || !std::isfinite(v)) return d;
    int e = 0;
    const double m = std::frexp(v, &e); // v = m·2^e, m ∈ [0.5, 1): exact
    std::int64_t raw = std::int64_t(std::floor(std::ldexp(m, kMantFrac) + 0.5));
    if (raw == std::int64_t(1) << kMantFrac) { // rounded up to 1.0
        raw >>= 1;
        ++e;
    }
    d.mant = WMantissa::from_raw(raw);
    d.exp = std::clamp(e, -1000, 1000);
    return d;
}

SurfaceLodSetup make_surface_lod_setup(const View& view, const Object& object, int tex_width,
                                       int tex_height, int levels, const TextureBinding& binding,
                                       const HardwareConfig& cfg) {
    SurfaceLodSetup s;
    s.mapping = object.mapping;
    const glm::dvec3& sc = object.placement.scale;
    const double sigma_min = std::min({sc.x, sc.y, sc.z});
    const double log2_f = std::log2(footprint_factor(cfg));
    // log2(δ/σ_min), δ = max(δx, δy) = max(a, 1)/f (view.hpp).
    s.k_footprint_exact =
        -std::log2(view.focal * sigma_min) + std::log2(std::max(view.pixel_aspect, 1.0));
    s.k_u_exact = log2_f + log2_scale_u(s.mapping, tex_width);
    s.k_v_exact = log2_f + log2_scale_v(s.mapping, tex_height);
    s.k_footprint = quantised(s.k_footprint_exact, cfg);
    s.k_u = quantised(s.k_u_exact, cfg);
    s.k_v = quantised(s.k_v_exact, cfg);
    s.select.bias = Lambda::from_double(binding.lod_bias);
    s.select.min_lod = Lambda::from_double(binding.min_lod);
    s.select.max_lod = Lambda::from_double(binding.max_lod);
    s.select.levels = std::max(1, levels);
    s.select.filter = binding.filter;
    return s;
}

SurfaceLodUnit::SurfaceLodUnit(const HardwareConfig& cfg)
    : log2_(cfg), coord_frac_(ObjectCoord::frac_bits) {}

std::int64_t SurfaceLodUnit::log2_integer(std::uint64_t n) const {
    const int bits = 64 - std::countl_zero(n); // n = m·2^bits, m ∈ [0.5, 1)
    const std::uint64_t m = bits > kMantFrac ? n >> (bits - kMantFrac) : n << (kMantFrac - bits);
    return std::int64_t(log2_.log2_mantissa(WMantissa::from_raw(m)).raw()) + bits * kOne;
}

std::int64_t SurfaceLodUnit::log2_distance(SurfaceDistance v) const {
    return std::int64_t(log2_.log2_mantissa(v.mant).raw()) + std::int64_t(v.exp) * kOne;
}

SurfaceLodOut SurfaceLodUnit::compute(const SurfaceLodSetup& s, const SurfaceLodIn& in) const {
    SurfaceLodOut out;
    const LodSetup& sel = s.select;
    const std::int64_t hi = std::int64_t(sel.max_lod.raw()) << (kLogFrac - kLambdaFrac);
    std::int64_t lam = 0;
    if (in.plane_dist.mant.raw() == 0 || in.dist2.mant.raw() == 0) {
        out.flags |= kSurfaceGrazing;
        lam = hi;
    } else {
        const std::int64_t fp = log2_distance(in.dist2) - log2_distance(in.plane_dist) +
                                std::int64_t(s.k_footprint.raw());
        const std::int64_t half_fp = fp - kOne; // log2(Ø_obj/2)
        std::int64_t su = s.k_u.raw(), sv = s.k_v.raw();
        if (angular(s.mapping)) {
            const std::int64_t x = in.coord.x.raw(), y = in.coord.y.raw(), z = in.coord.z.raw();
            const std::uint64_t rho2 = std::uint64_t(x * x + y * y); // 2·coord_frac fraction bits
            const std::uint64_t r2 = rho2 + std::uint64_t(z * z);
            const std::int64_t scale = 2 * coord_frac_ * kOne;
            // log2 ρ = (log2 ρ² − scale)/2: the shift drops the LSB (floor).
            std::int64_t log2_rho = rho2 ? (log2_integer(rho2) - scale) >> 1 : half_fp;
            if (!rho2 || log2_rho < half_fp) {
                log2_rho = half_fp;
                out.flags |= kSurfacePole;
            }
            su -= log2_rho;
            if (s.mapping == VolumeMapping::SphericalColatitude ||
                s.mapping == VolumeMapping::Spherical) {
                std::int64_t log2_r = r2 ? (log2_integer(r2) - scale) >> 1 : half_fp;
                if (!r2 || log2_r < half_fp) {
                    log2_r = half_fp;
                    out.flags |= kSurfaceOrigin;
                }
                sv -= log2_r;
                // Paper's V: R²/(4ρ² + Z²) ∈ [1/4, 1], 0 at the origin by definition.
                if (s.mapping == VolumeMapping::Spherical && r2)
                    sv += log2_integer(r2) - log2_integer(4 * rho2 + std::uint64_t(z * z));
            }
        }
        out.log2_footprint = to_log2_value(fp);
        out.log2_su = to_log2_value(su);
        out.log2_sv = to_log2_value(sv);
        lam = fp + std::max(su, sv);
    }
    // Bias, clamps, one rounding and the level selection: the planar LOD stage's (lod.hpp).
    out.lod = log2_.select(sel, lam);
    return out;
}

SurfaceLodGolden surface_lod_formula(const SurfaceLodSetup& s, double x, double y, double z,
                                     double dist2, double plane_dist, bool exact_constants) {
    SurfaceLodGolden g;
    if (!(plane_dist > 0) || !(dist2 > 0)) {
        g.flags = kSurfaceGrazing;
        g.select = lod_select(s.select, std::numeric_limits<double>::infinity());
        return g;
    }
    const double kf = exact_constants ? s.k_footprint_exact : s.k_footprint.to_double();
    double su = exact_constants ? s.k_u_exact : s.k_u.to_double();
    double sv = exact_constants ? s.k_v_exact : s.k_v.to_double();
    const double fp = std::log2(dist2) - std::log2(plane_dist) + kf;
    if (angular(s.mapping)) {
        const double rho2 = x * x + y * y, r2 = rho2 + z * z;
        double log2_rho = rho2 > 0 ? 0.5 * std::log2(rho2) : -HUGE_VAL;
        if (log2_rho < fp - 1) {
            log2_rho = fp - 1;
            g.flags |= kSurfacePole;
        }
        su -= log2_rho;
        if (s.mapping != VolumeMapping::Cylindrical) {
            double log2_r = r2 > 0 ? 0.5 * std::log2(r2) : -HUGE_VAL;
            if (log2_r < fp - 1) {
                log2_r = fp - 1;
                g.flags |= kSurfaceOrigin;
            }
            sv -= log2_r;
            if (s.mapping == VolumeMapping::Spherical && r2 > 0)
                sv += std::log2(r2 / (4 * rho2 + z * z));
        }
    }
    g.log2_footprint = fp;
    g.log2_su = su;
    g.log2_sv = sv;
    g.select = lod_select(s.select, fp + std::max(su, sv));
    return g;
}

double surface_lod_ellipse(VolumeMapping m, const glm::dvec3& p, const glm::dvec3& dp_dx,
                           const glm::dvec3& dp_dy, int tex_width, int tex_height,
                           const HardwareConfig& cfg) {
    // Gradients of U and V (turns or units per object unit) at p.
    glm::dvec3 gu{0.5, 0, 0}, gv{0, 0.5, 0};
    if (angular(m)) {
        const double rho2 = p.x * p.x + p.y * p.y;
        if (!(rho2 > 0)) return std::numeric_limits<double>::infinity();
        const double two_pi = 2 * std::numbers::pi, rho = std::sqrt(rho2);
        gu = glm::dvec3(-p.y, p.x, 0) / (two_pi * rho2);
        const glm::dvec3 grad_rho(p.x / rho, p.y / rho, 0), grad_z(0, 0, 1);
        if (m == VolumeMapping::Cylindrical) {
            gv = {0, 0, 0.5};
        } else if (m == VolumeMapping::SphericalColatitude) {
            gv = (p.z * grad_rho - rho * grad_z) / ((rho2 + p.z * p.z) * two_pi);
        } else { // atan2(2ρ, Z)
            gv = (2 * p.z * grad_rho - 2 * rho * grad_z) / ((4 * rho2 + p.z * p.z) * two_pi);
        }
    }
    const double ux = tex_width * glm::dot(gu, dp_dx), uy = tex_width * glm::dot(gu, dp_dy);
    const double vx = tex_height * glm::dot(gv, dp_dx), vy = tex_height * glm::dot(gv, dp_dy);
    const double A = ux * ux + vx * vx, C = uy * uy + vy * vy, B = 2 * (ux * uy + vx * vy);
    const double major = std::sqrt((A + C + std::sqrt((A - C) * (A - C) + B * B)) / 2);
    return std::log2(footprint_factor(cfg) * major);
}

} // namespace texsim
