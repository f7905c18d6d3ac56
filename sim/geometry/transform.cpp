// Placements as rotation, scale and translation (scene.hpp: R = Rz·Ry·Rx of rotate_deg).
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "geometry/shapes.hpp"

namespace texsim {
namespace geometry_detail {

void sincos_deg(double deg, double& s, double& c) {
    double d = std::fmod(deg, 360.0); // exact
    if (d < 0) d += 360.0;
    const double quadrant = std::floor(d / 90.0 + 0.5); // 0 … 4
    const double rest = d - 90.0 * quadrant;            // about −45 … 45 degrees
    const int k = static_cast<int>(quadrant) & 3;
    const double x = rest * (3.14159265358979323846 / 180.0);
    const double x2 = x * x;
    // Taylor series to x^17 and x^18: the first omitted term is below 1e-19 for |x| ≤ π/4.
    double sn = 1.0 / 355687428096000.0; // 1/17!
    sn = -1.0 / 1307674368000.0 + x2 * sn;
    sn = 1.0 / 6227020800.0 + x2 * sn;
    sn = -1.0 / 39916800.0 + x2 * sn;
    sn = 1.0 / 362880.0 + x2 * sn;
    sn = -1.0 / 5040.0 + x2 * sn;
    sn = 1.0 / 120.0 + x2 * sn;
    sn = -1.0 / 6.0 + x2 * sn;
    sn = x + x * x2 * sn;
    double cs = 1.0 / 6402373705728000.0; // 1/18!
    cs = -1.0 / 20922789888000.0 + x2 * cs;
    cs = 1.0 / 87178291200.0 + x2 * cs;
    cs = -1.0 / 479001600.0 + x2 * cs;
    cs = 1.0 / 3628800.0 + x2 * cs;
    cs = -1.0 / 40320.0 + x2 * cs;
    cs = 1.0 / 720.0 + x2 * cs;
    cs = -1.0 / 24.0 + x2 * cs;
    cs = 0.5 + x2 * cs;
    cs = 1.0 - x2 * cs;
    switch (k) {
    case 0:
        s = sn, c = cs;
        break;
    case 1:
        s = cs, c = -sn;
        break;
    case 2:
        s = -sn, c = -cs;
        break;
    default:
        s = -cs, c = sn;
        break;
    }
}

namespace {

// glm matrices are column-major: m[column][row].
glm::dmat3 rotation_xyz_deg(const glm::dvec3& deg) {
    double sx, cx, sy, cy, sz, cz;
    sincos_deg(deg.x, sx, cx);
    sincos_deg(deg.y, sy, cy);
    sincos_deg(deg.z, sz, cz);
    glm::dmat3 rx(1.0), ry(1.0), rz(1.0);
    rx[1][1] = cx, rx[2][1] = -sx, rx[1][2] = sx, rx[2][2] = cx;
    ry[0][0] = cy, ry[2][0] = sy, ry[0][2] = -sy, ry[2][2] = cy;
    rz[0][0] = cz, rz[1][0] = -sz, rz[0][1] = sz, rz[1][1] = cz;
    return rz * (ry * rx);
}

} // namespace

Placed::Placed(const Placement& p)
    : rotation(rotation_xyz_deg(p.rotate_deg)), scale(p.scale), translate(p.translate) {}

glm::dvec3 Placed::point_to_world(const glm::dvec3& p) const {
    return translate + rotation * (scale * p);
}
glm::dvec3 Placed::point_to_object(const glm::dvec3& p) const {
    return (glm::transpose(rotation) * (p - translate)) / scale;
}
glm::dvec3 Placed::dir_to_object(const glm::dvec3& d) const {
    return (glm::transpose(rotation) * d) / scale;
}
glm::dvec3 Placed::normal_to_world(const glm::dvec3& n) const {
    // The inverse transpose of rotation·diag(scale) is rotation·diag(1/scale).
    return normalized_or(rotation * (n / scale), rotation * n);
}

glm::dvec3 normalized_or(const glm::dvec3& v, const glm::dvec3& fallback) {
    const double len2 = glm::dot(v, v);
    if (!(len2 > 0) || !std::isfinite(len2)) return fallback;
    return v / std::sqrt(len2);
}

} // namespace geometry_detail

ObjectTransform object_transform(const Placement& p) {
    const geometry_detail::Placed placed(p);
    ObjectTransform t;
    const glm::dmat3 lin =
        placed.rotation * glm::dmat3(glm::dvec3(p.scale.x, 0, 0), glm::dvec3(0, p.scale.y, 0),
                                     glm::dvec3(0, 0, p.scale.z));
    const glm::dmat3 inv_scale(glm::dvec3(1 / p.scale.x, 0, 0), glm::dvec3(0, 1 / p.scale.y, 0),
                               glm::dvec3(0, 0, 1 / p.scale.z));
    const glm::dmat3 lin_inv = inv_scale * glm::transpose(placed.rotation);
    t.to_world = glm::dmat4(lin);
    t.to_world[3] = glm::dvec4(p.translate, 1.0);
    t.to_object = glm::dmat4(lin_inv);
    t.to_object[3] = glm::dvec4(-(lin_inv * p.translate), 1.0);
    t.normal_to_world = placed.rotation * inv_scale;
    return t;
}

} // namespace texsim
