// The camera as the setup sees it: eye, orthonormal basis and focal length in pixels.
// Pixel (x, y) (integer indices, y down) has its centre at screen coordinates
//   Xs = x + 0.5 − width/2,   Ys = height/2 − (y + 0.5),
// and its eye ray is t·(a·Xs·right + Ys·up + f·forward) (SPEC §4.1), a = camera.pixel_aspect.
#pragma once

#include <glm/vec3.hpp>

namespace texsim {

struct Camera; // texsim/scene.hpp

struct View {
    glm::dvec3 eye{0}, right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, 1};
    double focal = 1; // f: focal distance in pixel heights, (height/2) / tan(fov_y/2)
    int width = 1, height = 1;
    // a = δx/δy, a pixel's width over its height (camera.pixel_aspect): a step of one pixel
    // along a row moves the ray by a·right, one down a column by −up.
    double pixel_aspect = 1;

    double xs(double x) const { return x + 0.5 - 0.5 * width; }
    double ys(double y) const { return 0.5 * height - (y + 0.5); }
    // Unnormalised ray direction through the centre of pixel (x, y): (a·Xs, Ys, f) in world.
    glm::dvec3 ray(double x, double y) const {
        return pixel_aspect * xs(x) * right + ys(y) * up + focal * forward;
    }
    // The paper's sampling interval δ = max(δx, δy) at unit distance: max(a, 1)/f.
    double sample_interval() const { return (pixel_aspect > 1 ? pixel_aspect : 1.0) / focal; }
};

View make_view(const Camera& c);

} // namespace texsim
