// LOD setup (per plane and binding, double), the stage's golden models and the LOD study.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

#include "perspective/plane_inverse.hpp"
#include "texsim/lod.hpp"

namespace texsim {

namespace {

double footprint_factor(const HardwareConfig& cfg) {
    return cfg.lod_footprint == 0 ? 1.0 : 2.0;
}

// s: texels per world unit along the denser texture axis.
double texel_density(const Object& plane, int tex_width, int tex_height) {
    return std::max(tex_width / glm::length(plane.u_axis), tex_height / glm::length(plane.v_axis));
}

// d: the eye's distance to the plane (0 for a degenerate plane).
double eye_plane_distance(const View& view, const Object& plane) {
    const glm::dvec3 n = glm::cross(plane.u_axis, plane.v_axis);
    const double len = glm::length(n);
    if (!(len > 0)) return 0;
    return std::fabs(glm::dot(n / len, plane.origin - view.eye));
}

} // namespace

LodSetup make_lod_setup(const View& view, const Object& plane, int tex_width, int tex_height,
                        int levels, const TextureBinding& binding, const HardwareConfig& cfg) {
    LodSetup s;
    const double d = eye_plane_distance(view, plane);
    // F·s·δ·(Z²/d) with Z = f/W and δ = max(a, 1)/f: F·s·max(a, 1)·f/d over W².
    const double k = std::log2(footprint_factor(cfg) * texel_density(plane, tex_width, tex_height) *
                               view.sample_interval() * view.focal * view.focal / d);
    s.k_plane_exact = k;
    s.k_plane = std::isfinite(k) ? Log2Value::from_double(k).keep_frac(int(cfg.lod_log2_frac_bits))
                                 : Log2Value::highest();
    s.bias = Lambda::from_double(binding.lod_bias);
    s.min_lod = Lambda::from_double(binding.min_lod);
    s.max_lod = Lambda::from_double(binding.max_lod);
    s.levels = std::max(1, levels);
    s.filter = binding.filter;
    const double inv_f2 = 1.0 / (view.focal * view.focal);
    const auto term = [](double v) {
        return InvFocal2::from_double(
            std::isfinite(v) ? std::min(v, InvFocal2::highest().to_double()) : 0.0);
    };
    s.inv_focal2 = term(inv_f2);
    s.inv_focal2_x = term(view.pixel_aspect * view.pixel_aspect * inv_f2);
    s.focal = view.focal;
    s.width = view.width;
    s.height = view.height;
    s.pixel_aspect = view.pixel_aspect;
    return s;
}

LodGolden lod_select(const LodSetup& s, double lambda_unbiased) {
    LodGolden g;
    // No exact footprint (NaN: the exact ray misses the plane, beside a horizon where the
    // quantised W is still positive) is the horizon's limit, λ = +∞: the clamp gives max_lod.
    if (std::isnan(lambda_unbiased)) lambda_unbiased = std::numeric_limits<double>::infinity();
    g.lambda = std::clamp(lambda_unbiased + s.bias.to_double(), s.min_lod.to_double(),
                          s.max_lod.to_double());
    const int last = s.levels - 1;
    if (s.filter == Filter::Trilinear) {
        const double fl = std::floor(g.lambda);
        g.fine = int(std::clamp(fl, 0.0, double(last)));
        g.coarse = std::min(g.fine + 1, last);
        g.gamma = (g.lambda >= 0 && g.coarse != g.fine) ? g.lambda - fl : 0.0;
    } else {
        g.fine = g.coarse = int(std::clamp(std::ceil(g.lambda + 0.5) - 1, 0.0, double(last)));
    }
    return g;
}

LodGolden lod_golden_local(const LodSetup& s, const LodIn& in, const HardwareConfig& cfg) {
    if (in.w_mant.raw() == 0) return {};
    double lam = s.k_plane.to_double() - 2 * (std::log2(in.w_mant.to_double()) + in.w_exp);
    if (cfg.lod_distance == 1) {
        const double dx = 2.0 * in.x + 1 - s.width, dy = 2.0 * in.y + 1 - s.height;
        lam += std::log2(
            1 + (dx * dx * s.inv_focal2_x.to_double() + dy * dy * s.inv_focal2.to_double()) * 0.25);
    }
    return lod_select(s, lam);
}

LodStudyPlane make_lod_study_plane(const View& view, const Object& plane, int tex_width,
                                   int tex_height, const HardwareConfig& cfg) {
    LodStudyPlane sp;
    sp.footprint = footprint_factor(cfg);
    sp.density = texel_density(plane, tex_width, tex_height);
    sp.distance = eye_plane_distance(view, plane);
    const detail::CameraPlane cp = detail::camera_plane(view, plane, tex_width, tex_height);
    sp.rows = cp.rows;
    sp.ok = cp.ok;
    return sp;
}

LodStudy lod_study(const View& view, const Object& plane, int tex_width, int tex_height,
                   const HardwareConfig& cfg, double x, double y) {
    return lod_study(make_lod_study_plane(view, plane, tex_width, tex_height, cfg), view, x, y);
}

LodStudy lod_study(const LodStudyPlane& sp, const View& view, double x, double y) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    const double F = sp.footprint, s = sp.density, d = sp.distance;
    // The ray in the coordinates (Xs, Ys, f) of the basis (a·right, up, forward).
    const glm::dvec3 p(view.xs(x), view.ys(y), view.focal);
    const double w = sp.ok ? glm::dot(sp.rows[2], p) : 0.0; // W = 1/τ
    if (!(w > 0) || !(d > 0)) return {kNaN, kNaN, kNaN};
    LodStudy st;
    const double tau = 1 / w;
    const double D = tau * glm::length(glm::dvec3(view.pixel_aspect * p.x, p.y, p.z));
    const double Z = tau * view.focal, delta = view.sample_interval(); // δ = max(δx, δy)
    st.paper_exact_d = std::log2(F * s * delta * D * D / d);
    st.paper_z = std::log2(F * s * delta * Z * Z / d);
    // Jacobian of (u, v) = (N_u, N_v)/N_w in (Xs, Ys): ∂u/∂Xs = (m_u.x·W − N_u·m_w.x)/W².
    const double nu = glm::dot(sp.rows[0], p), nv = glm::dot(sp.rows[1], p);
    const auto& mu = sp.rows[0];
    const auto& mv = sp.rows[1];
    const auto& mw = sp.rows[2];
    const double ux = (mu.x * w - nu * mw.x) / (w * w), uy = (mu.y * w - nu * mw.y) / (w * w);
    const double vx = (mv.x * w - nv * mw.x) / (w * w), vy = (mv.y * w - nv * mw.y) / (w * w);
    const double A = ux * ux + vx * vx, C = uy * uy + vy * vy, B = 2 * (ux * uy + vx * vy);
    const double major = std::sqrt((A + C + std::sqrt((A - C) * (A - C) + B * B)) / 2);
    st.ellipse = std::log2(F * major);
    return st;
}

} // namespace texsim
