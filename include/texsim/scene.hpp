// A scene as read from its JSON file: camera, textures, objects with their texture bindings,
// effects and the hardware configuration. The loader is strict (docs/scenes.md): an unknown
// key, a wrong type, an out-of-range or non-finite value, a missing or unreadable file all
// throw InputError naming the file and the JSON path.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "texsim/chain.hpp" // ChainLink
#include "texsim/config.hpp"
#include "texsim/sampler.hpp"      // Wrap, Filter, TextureBinding
#include "texsim/scene_volume.hpp" // 3D textures, materials, chains, lights
#include "texsim/texel.hpp"        // Rgba8
#include "texsim/volume.hpp"

namespace texsim {

struct Camera {
    glm::dvec3 position{0, 0, 0};
    glm::dvec3 look_at{0, 0, 1};
    glm::dvec3 up{0, 1, 0};
    double fov_y_deg = 60; // vertical field of view, (0, 180)
    int width = 640;       // pixels, 1..16384
    int height = 480;
    // A pixel's width over its height, δx/δy (1/16 … 16): fov_y spans the height, so a pixel
    // is 1/f high and pixel_aspect/f wide at unit distance (texsim/view.hpp).
    double pixel_aspect = 1;
};

enum class TextureKind { Image, Checker, MipColors, ContourGlyphs, Dds };

struct TextureDesc {
    std::string name;
    TextureKind kind = TextureKind::Checker;
    std::string file;                      // Image, Dds: resolved path
    std::array<int, 2> block_offset{0, 0}; // Dds: du, dv, 0 … 3 (the block grid's offset)
    int width = 256;                       // procedural kinds: level-0 size in texels, 1..16384
    int height = 256;
    int squares = 8; // Checker: squares along each side
    std::array<Rgba8, 2> colors{Rgba8{255, 255, 255, 255}, Rgba8{0, 0, 0, 255}}; // Checker
    std::string text = "A"; // ContourGlyphs: the glyphs drawn, left to right
    // For errors while the texture is built: "scene.json: textures.NAME" ("" outside a scene).
    std::string where;
};

// A contour texture (SPEC §4.5): the distance-like T channel of `shape` cuts the surface into
// an inside layer and an outside layer, each a full-colour texture or a constant colour.
struct ContourLayer {
    std::optional<TextureBinding> texture;
    Rgba8 color{255, 255, 255, 255}; // when there is no texture
};
struct ContourBinding {
    TextureBinding shape;
    ContourLayer inside, outside;
};

// A link of a 2D texture's chain (texsim/chain.hpp): another 2D texture, read at the same pixel
// through its own binding, whose sample moves one coordinate of the object's texture.
struct TextureChainLink {
    TextureBinding texture;
    ChainLink link;
    double amount = 0.125; // as given, −1 … 1 texture units per 128 of the sample (link.amount_raw)
};

// Plane: the planar pipeline's object (perspective unit). The others are free forms, hit by
// Embree (sim/geometry) and mapped to texture space by a volume mapping (SPEC §4.6). Their
// canonical shapes in object space (r = radii.x, h = radii.z; every radius and h in (0, 1], so
// object coordinates stay inside the mapping's −2 … 2 range):
//   Sphere       |p| = r
//   Ellipsoid    (x/a)² + (y/b)² + (z/c)² = 1, (a, b, c) = radii
//   Cylinder     x² + y² = r², |z| ≤ h, open at both ends
//   Cone         x² + y² = (r·(h − z)/(2h))², |z| ≤ h: apex at z = h, radius r at z = −h, open
//   Paraboloid   z = −h + 2h·(x² + y²)/r², z ≤ h: vertex at z = −h, radius r at z = h, open
//   Box          |x| ≤ a, |y| ≤ b, |z| ≤ c, (a, b, c) = radii, closed (six faces): solid
//                textures and the bounds of a ray-marched volume (entry and exit hits)
//   HeightNet    z = heights(x, y) over x, y ∈ [−1, 1], a regular grid of samples
enum class ObjectKind { Plane, Sphere, Ellipsoid, Cylinder, Cone, Paraboloid, Box, HeightNet };
bool is_free_form(ObjectKind k);

// Where a free form sits: p_world = translate + R·(scale ⊙ p_object), R = Rz·Ry·Rx of
// rotate_deg (rotation about X first, then Y, then Z; degrees, right-handed).
struct Placement {
    glm::dvec3 translate{0, 0, 0};
    glm::dvec3 rotate_deg{0, 0, 0};
    glm::dvec3 scale{1, 1, 1}; // each > 0
};

// A height net's samples: z[j·width + i] at x = −1 + 2i/(width − 1), y = −1 + 2j/(height − 1),
// object units, |z| ≤ 1. width, height ≥ 2.
struct HeightField {
    int width = 0, height = 0;
    std::vector<double> z;
    std::string file; // the image the heights were read from ("" when given inline)
};

struct Object {
    ObjectKind kind = ObjectKind::Plane;
    // Free forms: shape parameters (see ObjectKind), placement and height samples.
    glm::dvec3 radii{1, 1, 1};
    Placement placement;
    HeightField heights;
    // Free forms: the object-to-texture transform (SPEC §4.6) whose (U, V) address the 2D
    // texture binding (U, V ∈ [0, 1) span the texture once; W is not used by a 2D texture).
    VolumeMapping mapping = VolumeMapping::Linear;
    // Plane: P(s, t) = origin + s·u_axis + t·v_axis, with (s, t) ∈ [0, 1]² spanning the texture
    // once (t = 0 is the texture's top row, as OpenImageIO and Vulkan).
    glm::dvec3 origin{0, 0, 0};
    glm::dvec3 u_axis{1, 0, 0};
    glm::dvec3 v_axis{0, 0, 1};
    Rgba8 color{128, 128, 128, 255}; // answered when the object has no texture
    std::optional<TextureBinding> texture;
    // Textures that move `texture`'s coordinates (its `modulate` list), in order,
    // 0 … kMaxChainLinks.
    std::vector<TextureChainLink> texture_chain;
    std::optional<ContourBinding> contour;
    ObjectShading shading; // free forms: material, modulate (chains), ray-marched volume
};

// Scene-wide switches of the effects the pipeline can simulate (SPEC §1: an unused effect
// costs nothing).
struct Effects {
    bool mipmap = true;  // off: every trilinear binding samples level 0 only
    bool contour = true; // off: contour bindings show their inside layer
};

struct Scene {
    std::string file;          // the scene file as given
    std::string hardware_file; // the hardware configuration file it names ("" when inline)
    Camera camera;
    std::vector<TextureDesc> textures;
    std::vector<Object> objects;
    Effects effects;
    Rgba8 background{0, 0, 0, 0};
    HardwareConfig hardware;
    VolumeSceneDesc volume; // 3D textures, transfer functions, lights (scene_volume.hpp)
};

Scene load_scene(const std::string& path);

const char* to_string(TextureKind k);
const char* to_string(ObjectKind k);

} // namespace texsim
