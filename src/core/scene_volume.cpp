// Strict parsing of the volume features of a scene (docs/scenes.md, "Volumes, characteristics
// and chains"): every bad value is an InputError naming the file, the JSON path and the value.
#include <cmath>
#include <cstdint>
#include <ostream>

#include <glm/geometric.hpp>

#include "core/scene_volume_parse.hpp"
#include "texsim/error.hpp"
#include "texsim/volume_texture.hpp"

namespace texsim {

namespace {

constexpr int kMaxVolumeAxis = 512;
constexpr std::int64_t kMaxVoxels = std::int64_t(1) << 24; // 64 MiB of RGBT
constexpr std::size_t kMaxChainDepth = 4;  // textures of textures of textures of textures
constexpr std::size_t kMaxModulations = 8; // per list
constexpr std::size_t kMaxLights = 8;

constexpr std::initializer_list<const char*> kVolumeKinds = {"phantom", "volume_checker",
                                                             "volume_noise", "volume_file"};

Rgba8 color8(const JsonNode& n) {
    const auto e = n.array(3, 4);
    Rgba8 c{0, 0, 0, 255};
    for (std::size_t i = 0; i < e.size(); ++i) c[i] = std::uint8_t(e[i].integer(0, 255));
    return c;
}

// A factor 0 … 1 as u0.8 with 255 = 1 (setup: one IEEE multiply, rounded half away).
std::uint8_t factor8(const JsonNode& n) {
    return std::uint8_t(std::lround(n.number(0, 1) * 255.0));
}

std::size_t find_name(const JsonNode& ref, const std::vector<VolumeTextureDesc>& textures,
                      const std::map<std::string, std::size_t>& textures2d) {
    const std::string name = ref.string();
    for (std::size_t i = 0; i < textures.size(); ++i)
        if (textures[i].name == name) return i;
    if (textures2d.count(name))
        ref.fail("a 2D texture; this binding takes a 3D texture (phantom, volume_checker, "
                 "volume_noise, volume_file)");
    ref.fail("no 3D texture of this name in 'textures'");
}

std::vector<Modulation> parse_modulations(const JsonNode& list, bool binding_level,
                                          std::size_t depth, const VolumeSceneDesc& s,
                                          const std::map<std::string, std::size_t>& textures2d);

VolumeBinding parse_volume_binding(const JsonNode& node, std::size_t depth,
                                   const VolumeSceneDesc& s,
                                   const std::map<std::string, std::size_t>& textures2d) {
    JsonObject o(node, {"ref", "mapping", "wrap", "modulate"});
    VolumeBinding b;
    b.texture = find_name(o.at("ref"), s.textures, textures2d);
    if (auto n = o.get("mapping"))
        b.mapping = VolumeMapping(
            n->choice({"linear", "cylindrical", "spherical", "spherical_colatitude"}));
    if (auto n = o.get("wrap")) {
        if (n->raw().is_array()) {
            const auto e = n->array(3, 3);
            for (std::size_t k = 0; k < 3; ++k)
                b.repeat[k] = e[k].choice({"clamp_to_edge", "repeat"}) == 1;
        } else {
            const bool r = n->choice({"clamp_to_edge", "repeat"}) == 1;
            b.repeat = {r, r, r};
        }
    }
    if (auto n = o.get("modulate")) {
        if (depth + 1 >= kMaxChainDepth)
            n->fail("chains are at most " + std::to_string(kMaxChainDepth) + " textures deep");
        b.modulate = parse_modulations(*n, true, depth + 1, s, textures2d);
    }
    o.finish();
    return b;
}

Modulation parse_modulation(const JsonNode& node, bool binding_level, std::size_t depth,
                            const VolumeSceneDesc& s,
                            const std::map<std::string, std::size_t>& textures2d) {
    JsonObject o(node, {"target", "texture", "op", "channel", "amount"});
    Modulation m;
    const JsonNode target = o.at("target");
    m.target = ModTarget(target.choice({"color", "transparency", "ambient", "diffuse", "specular",
                                        "offset_u", "offset_v", "offset_w"}));
    if (binding_level && !is_binding_target(m.target))
        target.fail("a texture's own modulate list changes its coordinates: expected offset_u, "
                    "offset_v or offset_w");
    if (!binding_level && is_binding_target(m.target))
        target.fail("offsets change a texture's coordinates: put them in the modulate list of "
                    "that texture's binding");
    m.texture = parse_volume_binding(o.at("texture"), depth, s, textures2d);
    if (auto n = o.get("op")) {
        if (binding_level) n->fail("'op' applies to object characteristics, not to offsets");
        m.op = ModOp(n->choice({"multiply", "replace"}));
    }
    if (auto n = o.get("channel")) {
        if (m.target == ModTarget::Color)
            n->fail("'channel' selects the sample channel of a scalar target (transparency, "
                    "ambient, diffuse, specular, the offsets)");
        m.channel = SampleChannel(n->choice({"r", "g", "b", "t"}));
    } else if (m.target == ModTarget::Transparency) {
        m.channel = SampleChannel::T;
    }
    if (auto n = o.get("amount")) {
        if (!binding_level) n->fail("'amount' applies to offset targets only");
        m.amount = n->number(-1, 1);
    }
    m.amount_raw = std::int32_t(std::llround(m.amount * 131072.0)); // ·2^17, exact scaling
    o.finish();
    return m;
}

std::vector<Modulation> parse_modulations(const JsonNode& list, bool binding_level,
                                          std::size_t depth, const VolumeSceneDesc& s,
                                          const std::map<std::string, std::size_t>& textures2d) {
    std::vector<Modulation> out;
    for (const JsonNode& e : list.array(1, kMaxModulations))
        out.push_back(parse_modulation(e, binding_level, depth, s, textures2d));
    return out;
}

} // namespace

const std::vector<const char*>& volume_scene_keys() {
    static const std::vector<const char*> keys = {"transfer_functions", "lights"};
    return keys;
}

const std::vector<const char*>& object_shading_keys() {
    static const std::vector<const char*> keys = {"material", "modulate", "volume"};
    return keys;
}

bool is_binding_target(ModTarget t) {
    return t == ModTarget::OffsetU || t == ModTarget::OffsetV || t == ModTarget::OffsetW;
}

bool is_volume_texture(const JsonNode& texture) {
    const nlohmann::json& j = texture.raw();
    if (!j.is_object() || !j.contains("type") || !j["type"].is_string()) return false;
    const std::string t = j["type"].get<std::string>();
    for (const char* k : kVolumeKinds)
        if (t == k) return true;
    return false;
}

void parse_volume_texture(const std::string& name, const JsonNode& texture, VolumeSceneDesc& s) {
    JsonObject o(texture,
                 {"type", "size", "densities", "squares", "colors", "seed", "file", "slices"});
    VolumeTextureDesc d;
    d.name = name;
    d.where = texture.where();
    d.kind = VolumeTextureKind(o.at("type").choice(kVolumeKinds));
    if (d.kind == VolumeTextureKind::File) {
        // Measured data: the size is the files'; their headers are read now, the voxels when
        // the pipeline is built.
        if (auto n = o.get("size")) n->fail("'size' is the file's own; it is not given here");
        const auto file = o.get("file");
        const auto slices = o.get("slices");
        if (bool(file) == bool(slices)) texture.fail("give either 'file' or 'slices'");
        if (file) {
            d.files = {resolve(file->file(), file->string())};
            d.where = file->where();
        } else {
            for (const JsonNode& f : slices->array(1, kMaxVolumeAxis))
                d.files.push_back(resolve(f.file(), f.string()));
            d.slices = true;
            d.where = slices->where();
        }
        d.size = volume_file_size(d.files, d.slices, d.where);
        std::int64_t voxels = std::int64_t(d.size[0]) * d.size[1] * d.size[2];
        if (voxels > kMaxVoxels)
            throw InputError(d.where, "the volume has " + std::to_string(voxels) +
                                          " voxels, more than 2^24");
    } else {
        for (const char* key : {"file", "slices"})
            if (auto n = o.get(key))
                n->fail(std::string("'") + key + "' applies to volume_file only");
        const JsonNode size = o.at("size");
        const auto e = size.array(3, 3);
        std::int64_t voxels = 1;
        for (std::size_t k = 0; k < 3; ++k) {
            d.size[k] = int(e[k].integer(1, kMaxVolumeAxis));
            voxels *= d.size[k];
        }
        if (voxels > kMaxVoxels) size.fail("more than 2^24 voxels");
    }
    if (auto n = o.get("densities")) {
        if (d.kind != VolumeTextureKind::Phantom) n->fail("'densities' applies to phantom only");
        d.densities = PhantomSet(n->choice({"yu_ye_wang", "kak_slaney"}));
    }
    if (auto n = o.get("squares")) {
        if (d.kind != VolumeTextureKind::VolumeChecker)
            n->fail("'squares' applies to volume_checker only");
        d.squares = int(n->integer(1, kMaxVolumeAxis));
        for (int k = 0; k < 3; ++k)
            if (d.size[std::size_t(k)] > 1 && d.squares > d.size[std::size_t(k)])
                n->fail("more squares than voxels along an axis");
    }
    if (auto n = o.get("colors")) {
        if (d.kind != VolumeTextureKind::VolumeChecker)
            n->fail("'colors' applies to volume_checker only");
        const auto c = n->array(2, 2);
        d.colors = {color8(c[0]), color8(c[1])};
    }
    if (auto n = o.get("seed")) {
        if (d.kind != VolumeTextureKind::VolumeNoise)
            n->fail("'seed' applies to volume_noise only");
        d.seed = std::uint32_t(n->integer(0, 0xffffffffLL));
    }
    o.finish();
    s.textures.push_back(d);
}

void parse_volume_scene_keys(JsonObject& top, VolumeSceneDesc& s) {
    if (auto n = top.get("transfer_functions")) {
        JsonObject tfs(*n);
        for (const std::string& name : tfs.keys()) {
            JsonObject tf(tfs.at(name), {"points"});
            TransferFunctionDesc d;
            d.name = name;
            const JsonNode points = tf.at("points");
            for (const JsonNode& p : points.array(1, 256)) {
                JsonObject po(p, {"scalar", "color"});
                TransferPointDesc pt;
                const JsonNode sc = po.at("scalar");
                pt.scalar = int(sc.integer(0, 255));
                if (!d.points.empty() && pt.scalar <= d.points.back().scalar)
                    sc.fail("scalars must increase strictly along the points");
                pt.value = color8(po.at("color"));
                po.finish();
                d.points.push_back(pt);
            }
            tf.finish();
            s.transfer_functions.push_back(d);
        }
        tfs.finish();
    }
    if (auto n = top.get("lights")) {
        for (const JsonNode& l : n->array(1, kMaxLights)) {
            JsonObject lo(l, {"direction", "color"});
            LightDesc d;
            const JsonNode dir = lo.at("direction");
            const auto v = dir.vec3(-1e6, 1e6);
            d.direction = {v[0], v[1], v[2]};
            const double len = glm::length(d.direction);
            if (!(len > 1e-9)) dir.fail("the direction must be a non-zero vector");
            d.direction /= len;
            if (auto c = lo.get("color")) {
                const auto e = c->array(3, 3);
                for (std::size_t k = 0; k < 3; ++k) d.color[k] = e[k].number(0, 1);
            }
            lo.finish();
            s.lights.push_back(d);
        }
    }
}

ObjectShading parse_object_shading(JsonObject& object, bool free_form, bool box,
                                   const VolumeSceneDesc& s,
                                   const std::map<std::string, std::size_t>& textures2d) {
    ObjectShading sh;
    auto need_free_form = [&](const JsonNode& n) {
        if (!free_form)
            n.fail("needs a free-form object (an object space to map into the texture)");
    };
    if (auto n = object.get("material")) {
        need_free_form(*n);
        JsonObject m(*n, {"ambient", "diffuse", "specular", "shininess"});
        MaterialDesc d;
        if (auto k = m.get("ambient")) d.ambient = factor8(*k);
        if (auto k = m.get("diffuse")) d.diffuse = factor8(*k);
        if (auto k = m.get("specular")) d.specular = factor8(*k);
        if (auto k = m.get("shininess")) d.shininess = int(k->integer(1, 1024));
        m.finish();
        sh.material = d;
    }
    if (auto n = object.get("modulate")) {
        need_free_form(*n);
        sh.modulate = parse_modulations(*n, false, 0, s, textures2d);
    }
    if (auto n = object.get("volume")) {
        need_free_form(*n);
        if (!box) n->fail("a ray-marched volume needs a box (its entry and exit faces)");
        if (sh.material || !sh.modulate.empty())
            n->fail("a ray-marched volume takes its colour from the transfer function: no "
                    "'material' or 'modulate' beside it");
        JsonObject v(*n, {"texture", "transfer_function", "samples_per_voxel"});
        MarchDesc d;
        d.texture = find_name(v.at("texture"), s.textures, textures2d);
        const JsonNode tf = v.at("transfer_function");
        const std::string tf_name = tf.string();
        bool found = false;
        for (std::size_t i = 0; i < s.transfer_functions.size() && !found; ++i) {
            if (s.transfer_functions[i].name == tf_name) {
                d.transfer_function = i;
                found = true;
            }
        }
        if (!found) tf.fail("no transfer function of this name in 'transfer_functions'");
        if (auto k = v.get("samples_per_voxel")) d.samples_per_voxel = int(k->integer(1, 16));
        v.finish();
        sh.volume = d;
    }
    return sh;
}

namespace {

void print_binding(std::ostream& out, const VolumeSceneDesc& s, const VolumeBinding& b) {
    out << s.textures[b.texture].name << " (" << to_string(b.mapping);
    for (const Modulation& m : b.modulate) {
        out << ", " << to_string(m.target) << " by ";
        print_binding(out, s, m.texture);
    }
    out << ")";
}

} // namespace

void print_volume_scene(std::ostream& out, const VolumeSceneDesc& s) {
    if (s.textures.empty() && s.transfer_functions.empty() && s.lights.empty()) return;
    out << "3D textures " << s.textures.size() << "\n";
    for (const VolumeTextureDesc& t : s.textures)
        out << "  " << t.name << ": " << to_string(t.kind) << " " << t.size[0] << "x" << t.size[1]
            << "x" << t.size[2] << "\n";
    out << "transfer functions " << s.transfer_functions.size() << "\n";
    for (const TransferFunctionDesc& t : s.transfer_functions)
        out << "  " << t.name << ": " << t.points.size() << " points\n";
    out << "lights " << s.lights.size() << "\n";
}

void print_object_shading(std::ostream& out, const VolumeSceneDesc& s, const ObjectShading& o) {
    if (o.material)
        out << ", material ambient " << int(o.material->ambient) << "/255 diffuse "
            << int(o.material->diffuse) << "/255 specular " << int(o.material->specular)
            << "/255 shininess " << o.material->shininess;
    for (const Modulation& m : o.modulate) {
        out << ", " << to_string(m.target) << (m.op == ModOp::Replace ? " = " : " *= ");
        print_binding(out, s, m.texture);
    }
    if (o.volume)
        out << ", ray-marched volume " << s.textures[o.volume->texture].name << " through "
            << s.transfer_functions[o.volume->transfer_function].name << " ("
            << o.volume->samples_per_voxel << " samples per voxel)";
}

const char* to_string(VolumeTextureKind k) {
    switch (k) {
    case VolumeTextureKind::Phantom:
        return "phantom";
    case VolumeTextureKind::VolumeChecker:
        return "volume_checker";
    case VolumeTextureKind::VolumeNoise:
        return "volume_noise";
    case VolumeTextureKind::File:
        return "volume_file";
    }
    return "?";
}

const char* to_string(ModTarget t) {
    switch (t) {
    case ModTarget::Color:
        return "color";
    case ModTarget::Transparency:
        return "transparency";
    case ModTarget::Ambient:
        return "ambient";
    case ModTarget::Diffuse:
        return "diffuse";
    case ModTarget::Specular:
        return "specular";
    case ModTarget::OffsetU:
        return "offset_u";
    case ModTarget::OffsetV:
        return "offset_v";
    case ModTarget::OffsetW:
        return "offset_w";
    }
    return "?";
}

} // namespace texsim
