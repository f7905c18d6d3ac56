// Internals of sim/geometry shared by its files: the placement as rotation, scale and
// translation, the canonical shapes' bounds, and the height net's cells as triangles.
#pragma once

#include <optional>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "geometry/geometry.hpp"

namespace texsim::geometry_detail {

// sin and cos of an angle in degrees from +, −, × and / only (range reduction by fmod and
// floor, both exact, then Taylor series): a placement gives the same bits with any libm.
void sincos_deg(double deg, double& s, double& c);

// p_world = translate + rotation·(scale ⊙ p_object), kept apart so that the way back is
// computed as scale⁻¹ ⊙ (rotationᵀ·(p − translate)) without an inverted matrix.
struct Placed {
    glm::dmat3 rotation{1.0};
    glm::dvec3 scale{1, 1, 1}, translate{0, 0, 0};

    explicit Placed(const Placement& p);
    glm::dvec3 point_to_world(const glm::dvec3& p) const;
    glm::dvec3 point_to_object(const glm::dvec3& p) const;
    glm::dvec3 dir_to_object(const glm::dvec3& d) const;
    glm::dvec3 normal_to_world(const glm::dvec3& n) const; // unit result
};

glm::dvec3 normalized_or(const glm::dvec3& v, const glm::dvec3& fallback);

// The canonical shape's bounding box in object space.
struct Box3 {
    glm::dvec3 lo{0, 0, 0}, hi{0, 0, 0};
};
Box3 canonical_bounds(const Object& o);

// The quadric's (or the box's) nearest hit in (t_min, t_max), object space.
std::optional<AnalyticHit> intersect_quadric(const Object& o, const Ray& r);

// A height net's surface: cell (i, j) spans samples i … i+1, j … j+1, split along the
// diagonal from (i+1, j) to (i, j+1) into triangle A (v00, v10, v01) and triangle B
// (v11, v01, v10), the split Embree's grid geometry uses.
struct NetHit {
    double t = 0;
    int i = 0, j = 0;
    bool upper = false;         // triangle B
    double b1 = 0, b2 = 0;      // barycentrics of the triangle's second and third vertex
    glm::dvec3 normal{0, 0, 1}; // unit geometric normal, +z side (object space)
};
glm::dvec3 net_sample(const HeightField& f, int i, int j);
// The nearest hit in the cells i0 … i1 × j0 … j1 (clamped to the grid).
std::optional<NetHit> intersect_net_cells(const HeightField& f, const Ray& r, int i0, int i1,
                                          int j0, int j1);
// The nearest hit anywhere on the net: the cells under the ray's path, with a margin of one.
std::optional<NetHit> intersect_net(const HeightField& f, const Ray& r);
// Per-sample unit normals from central differences (one-sided at the border), object space.
std::vector<glm::dvec3> net_sample_normals(const HeightField& f);
glm::dvec3 net_shading_normal(const HeightField& f, const std::vector<glm::dvec3>& normals,
                              const NetHit& h);
double net_min_z(const HeightField& f);
double net_max_z(const HeightField& f);

} // namespace texsim::geometry_detail
