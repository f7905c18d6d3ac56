// The scene's free forms as an Embree 3 scene (SPEC §4.6): quadrics as user geometry with
// their intersection computed in double, height nets as Embree grid geometry refined in
// double. The testbench asks it for every pixel's hit and feeds the texture unit with the
// hit's object-space point; Embree is the testbench's geometry, not part of the hardware.
#pragma once

#include <limits>
#include <memory>
#include <optional>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "texsim/scene.hpp"

namespace texsim {

struct Ray {
    glm::dvec3 origin{0, 0, 0};
    glm::dvec3 dir{0, 0, 1}; // need not be unit: world distance = t·|dir|
    double t_min = 0;
    double t_max = std::numeric_limits<double>::infinity();
};

struct Hit {
    int object = -1; // index into Scene::objects; −1: the ray hits no free form
    double t = 0;    // ray parameter of the hit, double precision
    glm::dvec3 world{0, 0, 0}, object_point{0, 0, 0};
    // Unit geometric normals, outward (the side the implicit function grows towards); the
    // shading normal is the smooth one (height nets: interpolated from the samples' normals).
    glm::dvec3 normal_world{0, 0, 1}, normal_object{0, 0, 1}, shading_normal_world{0, 0, 1};
    int face = -1; // Box: the face hit, 2·axis + (1 on the + side): 0 −x, 1 +x, … 5 +z; else −1
    int cell = -1; // HeightNet: the grid cell hit, j·(width − 1) + i (samples i … i+1, j … j+1)
};

// The placement as matrices (object → world and back; the normal matrix is the inverse
// transpose of the linear part).
struct ObjectTransform {
    glm::dmat4 to_world{1.0}, to_object{1.0};
    glm::dmat3 normal_to_world{1.0};
};
ObjectTransform object_transform(const Placement& p);

class Geometry {
public:
    // Every free form of the scene (planes are the perspective unit's and are not added).
    explicit Geometry(const Scene& scene);
    ~Geometry();
    Geometry(const Geometry&) = delete;
    Geometry& operator=(const Geometry&) = delete;

    bool empty() const;
    // The nearest free-form hit in (t_min, t_max). Thread-safe.
    Hit intersect(const Ray& ray) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The canonical shape's intersection in object space, double precision, without Embree: the
// smallest t in (t_min, t_max), and the unit outward normal there.
struct AnalyticHit {
    double t = 0;
    glm::dvec3 normal{0, 0, 1};
    int face = -1, cell = -1; // as in Hit
};
std::optional<AnalyticHit> intersect_object_space(const Object& o, const Ray& ray_object);

} // namespace texsim
