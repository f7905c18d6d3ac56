// Cameras and planes for tests that drive the stage units without a scene file.
#pragma once

#include <glm/vec3.hpp>

#include "texsim/scene.hpp"

namespace texsim::testing {

inline Camera camera(glm::dvec3 pos, glm::dvec3 at, double fov, int w, int h) {
    Camera c;
    c.position = pos;
    c.look_at = at;
    c.fov_y_deg = fov;
    c.width = w;
    c.height = h;
    return c;
}

// P(s, t) = o + s·u + t·v.
inline Object plane(glm::dvec3 o, glm::dvec3 u, glm::dvec3 v) {
    Object p;
    p.origin = o;
    p.u_axis = u;
    p.v_axis = v;
    return p;
}

} // namespace texsim::testing
