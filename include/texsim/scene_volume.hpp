// The scene's volume features (SPEC §4.6, docs/scenes.md "Volumes, characteristics and
// chains"): 3D textures (object-arrays of 1, 2 or 3 dimensions), transfer functions, lights,
// and per object its Phong material, the textures that change its characteristics (a chain:
// a texture's own binding parameters may be changed by further textures) and a ray-marched
// volume. Parsed by the strict loader (src/core/scene_volume.cpp); evaluated by the testbench
// (sim/unit/volume_path.hpp, shading.hpp).
//
// Self-contained (scene.hpp includes it before Object and Scene): it repeats the Rgba8 alias.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "texsim/volume.hpp"

namespace texsim {

using Rgba8 = std::array<std::uint8_t, 4>; // R, G, B, T (transparency/alpha), 0..255

// Object-arrays: procedural, or measured data from files. An axis of size 1 is unused (1D and
// 2D arrays).
enum class VolumeTextureKind : std::uint8_t {
    Phantom,       // the 3D Shepp–Logan head phantom (make_shepp_logan_3d), grey in all channels
    VolumeChecker, // squares³ cells alternating between two colours
    VolumeNoise,   // value noise: every voxel a hash of (seed, i, j, k), grey in all channels
    File,          // a scalar volume from files (load_volume_file), grey in all channels
};
enum class PhantomSet : std::uint8_t { YuYeWang, KakSlaney };

struct VolumeTextureDesc {
    std::string name;
    VolumeTextureKind kind = VolumeTextureKind::VolumeChecker;
    std::array<int, 3> size{16, 16, 16}; // voxels per axis, 1 … 512
    PhantomSet densities = PhantomSet::YuYeWang;
    int squares = 4; // VolumeChecker: cells along each axis of size > 1, 1 … size
    std::array<Rgba8, 2> colors{Rgba8{255, 255, 255, 255}, Rgba8{0, 0, 0, 255}};
    std::uint32_t seed = 1; // VolumeNoise
    // File: one 3D image (an OpenVDB grid), or with `slices` one 2D image per W slice in order
    // (a DICOM series); paths resolved against the scene's folder. `size` is the files'.
    std::vector<std::string> files;
    bool slices = false;
    std::string where; // the scene key, for messages
};

struct TransferPointDesc {
    int scalar = 0; // 0 … 255, strictly increasing along the list
    Rgba8 value{0, 0, 0, 0};
};
struct TransferFunctionDesc {
    std::string name;
    std::vector<TransferPointDesc> points; // 1 … 256
};

// A directional light: `direction` points from the surface towards the light (unit length
// after loading); colour factors 0 … 1 per channel.
struct LightDesc {
    glm::dvec3 direction{0, 0, 1};
    std::array<double, 3> color{1, 1, 1};
};

// Phong factors in the testbench's shading (docs/stage_volume.md). Loaded as numbers 0 … 1
// and held as u0.8 characteristics with 255 = 1 (textures change them in integers).
struct MaterialDesc {
    std::uint8_t ambient = 26;  // 0.1
    std::uint8_t diffuse = 230; // 0.9
    std::uint8_t specular = 0;  // 0
    int shininess = 16;         // 1 … 1024, an integer exponent (computed by squaring)
};

// What a texture changes. Object level: the characteristics. Binding level (a texture of a
// texture, the chain): the coordinates the modulated texture is read at.
enum class ModTarget : std::uint8_t {
    Color,        // R, G, B, T
    Transparency, // T only
    Ambient,
    Diffuse,
    Specular,
    OffsetU, // binding level only: added to the binding's U (V, W)
    OffsetV,
    OffsetW,
};
bool is_binding_target(ModTarget t);
enum class ModOp : std::uint8_t {
    Multiply, // value·sample/255, rounded half up
    Replace,  // the sample
};
enum class SampleChannel : std::uint8_t { R, G, B, T };

struct Modulation;

// How an object (or a texture) reads a 3D texture at its hit: object point → mapping → U, V,
// W (+ the offsets its own modulations give) → 8-voxel interpolation.
struct VolumeBinding {
    std::size_t texture = 0; // index into VolumeSceneDesc::textures
    VolumeMapping mapping = VolumeMapping::Linear;
    std::array<bool, 3> repeat{false, false, false}; // per axis: repeat, else clamp to edge
    std::vector<Modulation> modulate;                // binding-level: offsets, in order
};

struct Modulation {
    ModTarget target = ModTarget::Color;
    VolumeBinding texture;
    ModOp op = ModOp::Multiply;               // object-level targets
    SampleChannel channel = SampleChannel::R; // scalar targets: the sample channel used
    // Offsets: the offset is (sample − 128)·amount/128 texture units (amount −1 … 1),
    // quantised at load to amount_raw = round(amount·2^17) in 2^−24 units (so the per-pixel
    // product (sample − 128)·amount_raw is exact).
    double amount = 0.125;
    std::int32_t amount_raw = 1 << 14;
};

// A Box filled with a scalar object-array and rendered by ray marching (RayMarcher).
struct MarchDesc {
    std::size_t texture = 0;           // index into VolumeSceneDesc::textures (channel R)
    std::size_t transfer_function = 0; // index into VolumeSceneDesc::transfer_functions
    int samples_per_voxel = 2;         // 1 … 16: steps = ⌈max-axis voxel distance · this⌉
};

struct ObjectShading {
    std::optional<MaterialDesc> material; // Phong lit; none: the characteristics' colour
    std::vector<Modulation> modulate;     // object level, applied in order
    std::optional<MarchDesc> volume;      // ray marched (then no material, no modulate)
    bool used() const { return material || !modulate.empty() || volume; }
};

struct VolumeSceneDesc {
    std::vector<VolumeTextureDesc> textures;
    std::vector<TransferFunctionDesc> transfer_functions;
    std::vector<LightDesc> lights; // 0 … 8; a lit object without a light sees the ambient term
};

const char* to_string(VolumeTextureKind k);
const char* to_string(ModTarget t);
// For `texsim info`: the 3D textures, transfer functions and lights, one per line ("  " first);
// an object's features on one line fragment (", material …, modulate …").
void print_volume_scene(std::ostream& out, const VolumeSceneDesc& s);
void print_object_shading(std::ostream& out, const VolumeSceneDesc& s, const ObjectShading& o);

} // namespace texsim
