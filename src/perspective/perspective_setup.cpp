// Perspective setup (per plane, double) and the stage's golden models.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "perspective/plane_inverse.hpp"
#include "texsim/golden_scale.hpp"
#include "texsim/perspective.hpp"

namespace texsim {

View make_view(const Camera& c) {
    View v;
    v.eye = c.position;
    v.width = c.width;
    v.height = c.height;
    v.pixel_aspect = c.pixel_aspect;
    const glm::dvec3 dir = c.look_at - c.position;
    if (!(glm::length(dir) > 0)) throw std::invalid_argument("camera look_at equals position");
    v.forward = glm::normalize(dir);
    // Right-handed, as gluLookAt: right = forward × up, with up scaled to a largest component of
    // ±1 first (exact for the usual unit axes), so that a tiny up vector cannot underflow.
    const double up_max = std::max({std::fabs(c.up.x), std::fabs(c.up.y), std::fabs(c.up.z)});
    if (!(up_max > 0)) throw std::invalid_argument("camera up is the zero vector");
    const glm::dvec3 up = c.up / up_max;
    const glm::dvec3 r = glm::cross(v.forward, up);
    if (!(glm::length(r) > 1e-12 * glm::length(up)))
        throw std::invalid_argument("camera up is parallel to the view direction");
    v.right = glm::normalize(r);
    v.up = glm::cross(v.right, v.forward);
    const double half_fov = 0.5 * c.fov_y_deg * (std::numbers::pi / 180.0);
    v.focal = 0.5 * c.height / std::tan(half_fov);
    return v;
}

namespace detail {

CameraPlane camera_plane(const View& view, const Object& plane, int tex_width, int tex_height) {
    // Coordinates in the basis (a·right, up, forward) of the screen's (Xs, Ys, f): a point
    // t·(a·Xs·right + Ys·up + f·forward) is t·(Xs, Ys, f), whatever the pixel aspect a.
    const auto cam = [&](const glm::dvec3& w) {
        return glm::dvec3(glm::dot(w, view.right) / view.pixel_aspect, glm::dot(w, view.up),
                          glm::dot(w, view.forward));
    };
    const glm::dvec3 U = cam(plane.u_axis / double(tex_width));
    const glm::dvec3 V = cam(plane.v_axis / double(tex_height));
    const glm::dvec3 O = cam(plane.origin - view.eye);
    // Inverse of the matrix with columns U, V, O: its rows are (V×O, O×U, U×V)/det.
    const double det = glm::dot(U, glm::cross(V, O));
    CameraPlane p;
    if (!std::isfinite(det) || det == 0) return p;
    p.rows = {glm::cross(V, O) / det, glm::cross(O, U) / det, glm::cross(U, V) / det};
    p.ok = true;
    for (const auto& r : p.rows)
        for (int i = 0; i < 3; ++i) p.ok = p.ok && std::isfinite(r[i]);
    return p;
}

} // namespace detail

PerspectiveSetup make_perspective_setup(const View& view, const Object& plane, int tex_width,
                                        int tex_height, const HardwareConfig& cfg) {
    PerspectiveSetup s;
    const detail::CameraPlane cp = detail::camera_plane(view, plane, tex_width, tex_height);
    if (!cp.ok) return s; // all-zero rows: W = 0 everywhere, every pixel kBehindEye
    // N = m·(Xs, Ys, f) with Xs = x + 0.5 − width/2, Ys = height/2 − (y + 0.5).
    for (int r = 0; r < 3; ++r) {
        const glm::dvec3& m = cp.rows[r];
        s.a_exact[r] = m.x;
        s.b_exact[r] = -m.y;
        s.c_exact[r] =
            m.x * (0.5 - 0.5 * view.width) + m.y * (0.5 * view.height - 0.5) + m.z * view.focal;
    }
    // Largest |N_r| on the screen: a linear function peaks at a corner.
    const double xmax = view.width - 1, ymax = view.height - 1;
    const auto corner_max = [&](double a, double b, double c) {
        return std::max({std::fabs(c), std::fabs(a * xmax + c), std::fabs(b * ymax + c),
                         std::fabs(a * xmax + b * ymax + c)});
    };
    const double wmax = corner_max(s.a_exact[2], s.b_exact[2], s.c_exact[2]);
    if (!(wmax > 0) || !std::isfinite(wmax)) return PerspectiveSetup{};
    int q = 0;
    std::frexp(wmax, &q); // wmax ∈ [2^(q−1), 2^q)
    s.scale_exp = -q;     // scaled max |W| ∈ [0.5, 1)
    const int coef_bits = int(cfg.persp_coef_bits);
    for (int r = 0; r < 3; ++r) {
        const double a = std::ldexp(s.a_exact[r], s.scale_exp);
        const double b = std::ldexp(s.b_exact[r], s.scale_exp);
        const double c = std::ldexp(s.c_exact[r], s.scale_exp);
        const double peak = std::max({corner_max(a, b, c), std::fabs(a), std::fabs(b)});
        if (!(peak > 0)) continue;    // a zero row stays zero
        std::frexp(peak, &q);         // peak < 2^q
        s.exp[r] = coef_bits - 2 - q; // peak·2^exp < 2^(coef_bits−2): headroom for rounding
        s.a[r] = std::llround(std::ldexp(a, s.exp[r]));
        s.b[r] = std::llround(std::ldexp(b, s.exp[r]));
        s.c[r] = std::llround(std::ldexp(c, s.exp[r]));
    }
    return s;
}

PerspectiveGolden perspective_golden_local(const PerspectiveSetup& s,
                                           const PerspectiveNumerators& n) {
    PerspectiveGolden g;
    g.w = detail::ldexp_by_multiply(double(n.n[2]), -s.exp[2] - s.scale_exp);
    g.behind = n.n[2] <= 0;
    if (g.behind) return g;
    // Numerators are below 2^53: exact in double; one rounding in the division.
    g.u = detail::ldexp_by_multiply(double(n.n[0]) / double(n.n[2]), s.exp[2] - s.exp[0]);
    g.v = detail::ldexp_by_multiply(double(n.n[1]) / double(n.n[2]), s.exp[2] - s.exp[1]);
    return g;
}

PerspectiveGolden perspective_golden_exact(const PerspectiveSetup& s, double x, double y) {
    PerspectiveGolden g;
    const auto row = [&](int r) { return s.a_exact[r] * x + s.b_exact[r] * y + s.c_exact[r]; };
    g.w = row(2);
    g.behind = !(g.w > 0);
    if (g.behind) return g;
    g.u = row(0) / g.w;
    g.v = row(1) / g.w;
    return g;
}

} // namespace texsim
