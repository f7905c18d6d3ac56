// Shared by the perspective and LOD setups: a textured plane solved in camera space.
#pragma once

#include <array>

#include <glm/vec3.hpp>

#include "texsim/scene.hpp"
#include "texsim/view.hpp"

namespace texsim::detail {

// Rows m_u, m_v, m_w of M'^{-1} with M' = [U V O−E] in the camera basis (a·right, up, forward)
// (a = view.pixel_aspect),
// U = u_axis/tex_width, V = v_axis/tex_height: for the screen point d = (Xs, Ys, f),
// (u·W, v·W, W) = (m_u·d, m_v·d, m_w·d) with W = 1/τ. `ok` is false for a degenerate plane
// (through the eye, parallel axes, non-finite numbers).
struct CameraPlane {
    std::array<glm::dvec3, 3> rows{};
    bool ok = false;
};
CameraPlane camera_plane(const View& view, const Object& plane, int tex_width, int tex_height);

} // namespace texsim::detail
