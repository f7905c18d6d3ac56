// The free forms' scene keys (docs/scenes.md): shapes, placement, height samples and mapping
// load as written; every bad value is an error naming the file, the JSON path and the value.
#include <doctest/doctest.h>

#include <string>

#include "test_util.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"

using texsim::testing::run_cli;
using texsim::testing::source_path;
using texsim::testing::TempDir;

namespace {

const char* kFreeForms = R"({
  "camera": {"position": [0, 0, 0], "look_at": [0, 0, 5], "resolution": [32, 24]},
  "textures": {"checker": {"type": "checker", "size": [64, 64], "squares": 4}},
  "objects": [
    {"type": "sphere", "radius": 0.5,
     "placement": {"translate": [0, 0, 5], "rotate_deg": [-90, 0, 10], "scale": [2, 2, 2]},
     "texture": {"ref": "checker"}},
    {"type": "ellipsoid", "radii": [1, 0.5, 0.25], "mapping": "spherical_colatitude"},
    {"type": "cylinder", "radius": 0.75, "half_height": 0.5},
    {"type": "heightnet", "heights": [[0, 0.5, 1], [0.25, 0.5, 0.75]], "height_scale": 0.5,
     "color": [10, 20, 30]}
  ]
})";

std::string edited(const std::string& from, const std::string& to) {
    return texsim::testing::replaced_once(kFreeForms, from, to);
}

const auto& expect_error = texsim::testing::expect_info_error;

} // namespace

TEST_CASE("free forms load with their shape, placement, mapping and height samples") {
    TempDir dir;
    const texsim::Scene s = texsim::load_scene(dir.write("scene.json", kFreeForms));
    REQUIRE(s.objects.size() == 4);
    const texsim::Object& sphere = s.objects[0];
    CHECK(sphere.kind == texsim::ObjectKind::Sphere);
    CHECK(sphere.radii == glm::dvec3(0.5, 0.5, 0.5));
    CHECK(sphere.placement.translate == glm::dvec3(0, 0, 5));
    CHECK(sphere.placement.rotate_deg == glm::dvec3(-90, 0, 10));
    CHECK(sphere.placement.scale == glm::dvec3(2, 2, 2));
    CHECK(sphere.mapping == texsim::VolumeMapping::Spherical); // the default of a sphere
    REQUIRE(sphere.texture);
    const texsim::Object& ell = s.objects[1];
    CHECK(ell.radii == glm::dvec3(1, 0.5, 0.25));
    CHECK(ell.mapping == texsim::VolumeMapping::SphericalColatitude);
    const texsim::Object& cyl = s.objects[2];
    CHECK(cyl.radii == glm::dvec3(0.75, 0.75, 0.5)); // radius, then half_height sets z
    CHECK(cyl.mapping == texsim::VolumeMapping::Cylindrical);
    const texsim::Object& net = s.objects[3];
    CHECK(net.mapping == texsim::VolumeMapping::Linear);
    CHECK(net.heights.width == 3);
    CHECK(net.heights.height == 2);
    // Row-major, each value times height_scale.
    const std::vector<double> z{0, 0.25, 0.5, 0.125, 0.25, 0.375};
    CHECK(net.heights.z == z);
    CHECK(net.color == texsim::Rgba8{10, 20, 30, 255});
}

TEST_CASE("a height image is read with OpenImageIO, first channel times height_scale") {
    const texsim::Scene s = texsim::load_scene(source_path("scenes/heightnet.json"));
    const texsim::HeightField& h = s.objects.at(0).heights;
    REQUIRE(h.width == 64);
    REQUIRE(h.height == 64);
    // scripts/make_heights.py: h(x, y) at sample (0, 0), x = y = −1, stored as a 16-bit value;
    // the scene's height_scale is 0.5.
    const double x = -1, y = -1;
    const double v = 0.5 + 0.3 * std::sin(2.5 * x + 0.5) * std::cos(2 * y) +
                     0.2 * std::exp(-4 * ((x - 0.3) * (x - 0.3) + (y + 0.2) * (y + 0.2)));
    CHECK(h.z[0] == doctest::Approx(0.5 * std::floor(v * 65535 + 0.5) / 65535).epsilon(1e-7));
}

TEST_CASE("bad free-form values name the file, the JSON path and the value") {
    expect_error(edited(R"("type": "sphere")", R"("type": "torus")"),
                 {"objects[0].type", "heightnet", "\"torus\""});
    expect_error(edited(R"("radii": [1, 0.5, 0.25])", R"("radii": [1, 0, 0.25])"),
                 {"objects[1].radii[1]", "out of range", "0"});
    expect_error(edited(R"("radii": [1, 0.5, 0.25])", R"("radii": [1, 0.5, 0.25], "radius": 1)"),
                 {"objects[1].radius", "either radii or radius"});
    expect_error(edited(R"("radius": 0.5)", R"("radius": 1.5)"),
                 {"objects[0].radius", "out of range", "1.5"});
    expect_error(edited(R"("mapping": "spherical_colatitude")", R"("mapping": "polar")"),
                 {"objects[1].mapping", "spherical_colatitude", "\"polar\""});
    expect_error(edited(R"("scale": [2, 2, 2])", R"("scale": [2, -1, 2])"),
                 {"objects[0].placement.scale[1]", "out of range", "-1"});
    expect_error(edited(R"("scale": [2, 2, 2])", R"("scale": [2, 2, 2], "shear": 1)"),
                 {"objects[0].placement.shear", "unknown key"});
    expect_error(edited(R"("rotate_deg": [-90, 0, 10])", R"("rotate_deg": [-90, 0, 1e999])"),
                 {"objects[0].placement.rotate_deg[2]", "non-finite"});
    // Plane keys on a free form, free-form keys on a plane.
    expect_error(edited(R"("radius": 0.5,)", R"("radius": 0.5, "origin": [0, 0, 0],)"),
                 {"objects[0].origin", "unknown key"});
    expect_error(edited(R"({"type": "cylinder",)",
                        R"({"type": "plane", "origin": [0, 0, 0], "u_axis": [1, 0, 0],
                            "v_axis": [0, 0, 1],)"),
                 {"objects[2].half_height", "unknown key"});
    expect_error(
        edited(R"("texture": {"ref": "checker"}})", R"("contour": {"shape": {"ref": "checker"}}})"),
        {"objects[0].contour", "planes only"});
}

TEST_CASE("bad height samples name the sample") {
    expect_error(edited(R"([[0, 0.5, 1], [0.25, 0.5, 0.75]])", R"([[0, 0.5, 1], [0.25, 0.5]])"),
                 {"objects[3].heights[1]", "3 samples"});
    expect_error(edited(R"([[0, 0.5, 1], [0.25, 0.5, 0.75]])", R"([[0, 0.5, 3], [0.25, 0.5, 1]])"),
                 {"objects[3].heights[0][2]", "[-1, 1]", "3"});
    expect_error(edited(R"([[0, 0.5, 1], [0.25, 0.5, 0.75]])", R"([[0, 0.5, 1]])"),
                 {"objects[3].heights", "array of 2"});
    expect_error(edited(R"([[0, 0.5, 1], [0.25, 0.5, 0.75]])", R"(5)"),
                 {"objects[3].heights", "image file name or an array"});
    expect_error(edited(R"([[0, 0.5, 1], [0.25, 0.5, 0.75]])", R"("no_such.png")"),
                 {"objects[3].heights", "no_such.png"});
    expect_error(edited(R"("heights": [[0, 0.5, 1], [0.25, 0.5, 0.75]], )", ""),
                 {"objects[3].heights", "missing"});
    // An image whose samples times height_scale leave [−1, 1].
    const std::string big =
        edited(R"([[0, 0.5, 1], [0.25, 0.5, 0.75]], "height_scale": 0.5)",
               R"(")" + source_path("scenes/heights.png") + R"(", "height_scale": 4)");
    expect_error(big, {"objects[3].heights", "heights.png", "[-1, 1]"});
}
