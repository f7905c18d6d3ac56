// The canonical quadrics and the box (scene.hpp, ObjectKind) intersected analytically in
// double, in object space. Quadratics are solved as a·t² + 2·b·t + c = 0 with the stable
// q = −(b + sign(b)·√(b² − a·c)), roots c/q and q/a, so neither root loses digits to
// cancellation; for the sphere and the cylinder the discriminant is taken in the form
// a·(r² − |o − (b/a)·d|²), which keeps its digits when the ray starts far away.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "geometry/shapes.hpp"

namespace texsim::geometry_detail {

namespace {

// Up to two roots of a·t² + 2·b·t + c = 0, ascending; `disc` = b² − a·c.
int solve_quadratic(double a, double b, double c, double disc, double roots[2]) {
    if (a == 0) { // the ray runs parallel to a generator: one root, or none
        if (b == 0) return 0;
        roots[0] = -c / (2 * b);
        return 1;
    }
    if (!(disc >= 0)) return 0;
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    if (q == 0) { // b = 0 and a·c = 0, so c = 0: a double root at 0
        roots[0] = roots[1] = 0;
        return 2;
    }
    roots[0] = c / q;
    roots[1] = q / a;
    if (roots[0] > roots[1]) std::swap(roots[0], roots[1]);
    return 2;
}

// The smallest root in (t_min, t_max) whose point passes `keep`.
template <class Keep>
std::optional<double> first_root(const double* roots, int n, const Ray& r, Keep keep) {
    for (int k = 0; k < n; ++k) {
        const double t = roots[k];
        if (t > r.t_min && t < r.t_max && keep(r.origin + t * r.dir)) return t;
    }
    return std::nullopt;
}

bool always(const glm::dvec3&) {
    return true;
}

// The unit sphere after dividing every coordinate by `radii` (sphere and ellipsoid).
std::optional<AnalyticHit> ellipsoid(const glm::dvec3& radii, const Ray& r) {
    const glm::dvec3 o = r.origin / radii, d = r.dir / radii;
    const double a = glm::dot(d, d), b = glm::dot(o, d), c = glm::dot(o, o) - 1.0;
    if (!(a > 0)) return std::nullopt;
    const glm::dvec3 f = o - (b / a) * d; // the point of the line nearest to the centre
    const double disc = a * (1.0 - glm::dot(f, f));
    double roots[2];
    const auto t = first_root(roots, solve_quadratic(a, b, c, disc, roots), r, always);
    if (!t) return std::nullopt;
    const glm::dvec3 p = r.origin + *t * r.dir;
    // ∇((x/a)² + (y/b)² + (z/c)²) ∝ (x/a², y/b², z/c²)
    return AnalyticHit{*t, normalized_or(p / (radii * radii), glm::dvec3(0, 0, 1))};
}

std::optional<AnalyticHit> cylinder(double rad, double h, const Ray& r) {
    const glm::dvec3& o = r.origin;
    const glm::dvec3& d = r.dir;
    const double a = d.x * d.x + d.y * d.y;
    if (!(a > 0)) return std::nullopt; // along the axis: never crosses the wall
    const double b = o.x * d.x + o.y * d.y;
    const double c = o.x * o.x + o.y * o.y - rad * rad;
    const double fx = o.x - (b / a) * d.x, fy = o.y - (b / a) * d.y;
    const double disc = a * (rad * rad - (fx * fx + fy * fy));
    double roots[2];
    const auto t = first_root(roots, solve_quadratic(a, b, c, disc, roots), r,
                              [h](const glm::dvec3& p) { return std::abs(p.z) <= h; });
    if (!t) return std::nullopt;
    const glm::dvec3 p = r.origin + *t * r.dir;
    return AnalyticHit{*t, normalized_or(glm::dvec3(p.x, p.y, 0), glm::dvec3(1, 0, 0))};
}

// x² + y² = s²·(h − z)², s = r/(2h), the nappe z ≤ h.
std::optional<AnalyticHit> cone(double rad, double h, const Ray& r) {
    const glm::dvec3& o = r.origin;
    const glm::dvec3& d = r.dir;
    const double s2 = (rad / (2 * h)) * (rad / (2 * h));
    const double w = h - o.z;
    const double a = d.x * d.x + d.y * d.y - s2 * d.z * d.z;
    const double b = o.x * d.x + o.y * d.y + s2 * w * d.z;
    const double c = o.x * o.x + o.y * o.y - s2 * w * w;
    double roots[2];
    const auto t = first_root(roots, solve_quadratic(a, b, c, b * b - a * c, roots), r,
                              [h](const glm::dvec3& p) { return std::abs(p.z) <= h; });
    if (!t) return std::nullopt;
    const glm::dvec3 p = r.origin + *t * r.dir;
    // ∇(x² + y² − s²(h − z)²) / 2; zero at the apex only, where the axis stands in.
    return AnalyticHit{*t,
                       normalized_or(glm::dvec3(p.x, p.y, s2 * (h - p.z)), glm::dvec3(0, 0, 1))};
}

// x² + y² = k·(z + h), k = r²/(2h), z ≤ h; outward is away from the axis (and down).
std::optional<AnalyticHit> paraboloid(double rad, double h, const Ray& r) {
    const glm::dvec3& o = r.origin;
    const glm::dvec3& d = r.dir;
    const double k = rad * rad / (2 * h);
    const double a = d.x * d.x + d.y * d.y;
    const double b = o.x * d.x + o.y * d.y - 0.5 * k * d.z;
    const double c = o.x * o.x + o.y * o.y - k * (o.z + h);
    double roots[2];
    const auto t = first_root(roots, solve_quadratic(a, b, c, b * b - a * c, roots), r,
                              [h](const glm::dvec3& p) { return p.z <= h; });
    if (!t) return std::nullopt;
    const glm::dvec3 p = r.origin + *t * r.dir;
    return AnalyticHit{*t, normalized_or(glm::dvec3(2 * p.x, 2 * p.y, -k), glm::dvec3(0, 0, -1))};
}

// Slabs: the entry face if the entry is in range, else the exit face (a ray from inside).
std::optional<AnalyticHit> box(const glm::dvec3& half, const Ray& r) {
    double t_in = -std::numeric_limits<double>::infinity();
    double t_out = std::numeric_limits<double>::infinity();
    int face_in = -1, face_out = -1;
    for (int k = 0; k < 3; ++k) {
        const double o = r.origin[k], d = r.dir[k], e = half[k];
        if (d == 0) {
            if (std::abs(o) > e) return std::nullopt;
            continue;
        }
        const double t_lo = (-e - o) / d, t_hi = (e - o) / d;
        // d > 0: enters through −e (face 2k), leaves through +e (face 2k + 1).
        const double near_t = d > 0 ? t_lo : t_hi, far_t = d > 0 ? t_hi : t_lo;
        if (near_t > t_in) t_in = near_t, face_in = 2 * k + (d > 0 ? 0 : 1);
        if (far_t < t_out) t_out = far_t, face_out = 2 * k + (d > 0 ? 1 : 0);
    }
    if (!(t_in <= t_out)) return std::nullopt;
    double t;
    int face;
    if (face_in >= 0 && t_in > r.t_min && t_in < r.t_max) {
        t = t_in, face = face_in;
    } else if (face_out >= 0 && t_out > r.t_min && t_out < r.t_max) {
        t = t_out, face = face_out;
    } else {
        return std::nullopt;
    }
    glm::dvec3 n(0, 0, 0);
    n[face / 2] = (face % 2) ? 1.0 : -1.0;
    AnalyticHit hit{t, n};
    hit.face = face;
    return hit;
}

} // namespace

Box3 canonical_bounds(const Object& o) {
    const double rad = o.radii.x, h = o.radii.z;
    switch (o.kind) {
    case ObjectKind::Sphere:
        return {glm::dvec3(-rad), glm::dvec3(rad)};
    case ObjectKind::Ellipsoid:
    case ObjectKind::Box:
        return {-o.radii, o.radii};
    case ObjectKind::Cylinder:
    case ObjectKind::Cone:
    case ObjectKind::Paraboloid:
        return {glm::dvec3(-rad, -rad, -h), glm::dvec3(rad, rad, h)};
    case ObjectKind::HeightNet:
        return {glm::dvec3(-1, -1, net_min_z(o.heights)), glm::dvec3(1, 1, net_max_z(o.heights))};
    case ObjectKind::Plane:
        break;
    }
    throw std::logic_error("canonical_bounds: a plane has no bounds");
}

std::optional<AnalyticHit> intersect_quadric(const Object& o, const Ray& r) {
    const double rad = o.radii.x, h = o.radii.z;
    switch (o.kind) {
    case ObjectKind::Sphere:
        return ellipsoid(glm::dvec3(rad), r);
    case ObjectKind::Ellipsoid:
        return ellipsoid(o.radii, r);
    case ObjectKind::Cylinder:
        return cylinder(rad, h, r);
    case ObjectKind::Cone:
        return cone(rad, h, r);
    case ObjectKind::Paraboloid:
        return paraboloid(rad, h, r);
    case ObjectKind::Box:
        return box(o.radii, r);
    case ObjectKind::HeightNet:
    case ObjectKind::Plane:
        break;
    }
    throw std::logic_error("intersect_quadric: not a quadric");
}

} // namespace texsim::geometry_detail

namespace texsim {

std::optional<AnalyticHit> intersect_object_space(const Object& o, const Ray& ray_object) {
    if (o.kind == ObjectKind::Plane) return std::nullopt; // the perspective unit's
    if (o.kind != ObjectKind::HeightNet) return geometry_detail::intersect_quadric(o, ray_object);
    const auto h = geometry_detail::intersect_net(o.heights, ray_object);
    if (!h) return std::nullopt;
    AnalyticHit hit{h->t, h->normal};
    hit.cell = h->j * (o.heights.width - 1) + h->i;
    return hit;
}

} // namespace texsim
