#include "texsim/scene.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include <glm/geometric.hpp>

#include "core/scene_volume_parse.hpp"
#include "core/strict_json.hpp"
#include "image_io/image_io.hpp"
#include "texsim/dds.hpp"
#include "texsim/error.hpp"
#include "texsim/texture.hpp"

namespace texsim {

namespace {

constexpr double kCoordLimit = 1e6; // world coordinates, |x| ≤ 1e6
constexpr int kMaxTextureSize = kMaxImageSide;

// OpenImageIO's message, first line only (a truncated file gives one line per missing strip).
std::string oiio_message(std::string msg) {
    if (const auto nl = msg.find('\n'); nl != std::string::npos) msg.resize(nl);
    return msg.empty() ? "not an image OpenImageIO reads" : printable(msg, 200);
}

glm::dvec3 vec3(const JsonNode& n) {
    const auto a = n.vec3(-kCoordLimit, kCoordLimit);
    return {a[0], a[1], a[2]};
}

Rgba8 color(const JsonNode& n) {
    const auto e = n.array(3, 4);
    Rgba8 c{0, 0, 0, 255};
    for (std::size_t i = 0; i < e.size(); ++i) c[i] = std::uint8_t(e[i].integer(0, 255));
    return c;
}

std::array<int, 2> size2(const JsonNode& n, int lo, int hi) {
    const auto e = n.array(2, 2);
    return {int(e[0].integer(lo, hi)), int(e[1].integer(lo, hi))};
}

Camera parse_camera(const JsonNode& node) {
    JsonObject o(node, {"position", "look_at", "up", "fov_y_deg", "resolution", "pixel_aspect"});
    Camera c;
    c.position = vec3(o.at("position"));
    c.look_at = vec3(o.at("look_at"));
    if (auto n = o.get("up")) c.up = vec3(*n);
    if (auto n = o.get("fov_y_deg")) c.fov_y_deg = n->number(1e-3, 179.0);
    if (auto n = o.get("pixel_aspect")) c.pixel_aspect = n->number(1.0 / 16, 16.0);
    const auto res = size2(o.at("resolution"), 1, 16384);
    c.width = res[0];
    c.height = res[1];
    o.finish();
    const glm::dvec3 fwd = c.look_at - c.position;
    if (glm::length(fwd) < 1e-9) node.fail("look_at must differ from position");
    if (!(glm::length(c.up) > 0)) node.fail("up must be a non-zero vector");
    if (glm::length(glm::cross(fwd, c.up)) < 1e-9 * glm::length(fwd) * glm::length(c.up))
        node.fail("up must not be parallel to the viewing direction");
    return c;
}

void require_regular_file(const JsonNode& node, const std::string& path, const char* what) {
    if (const std::string why = image_io::not_a_regular_file(path); !why.empty())
        throw InputError(node.where(), std::string("cannot read ") + what + " '" +
                                           printable_path(path) + "': " + why);
}

TextureDesc parse_texture(const std::string& name, const JsonNode& node) {
    JsonObject o(node, {"type", "file", "size", "squares", "colors", "text", "block_offset"});
    TextureDesc t;
    t.name = name;
    t.where = node.where();
    t.kind = TextureKind(
        o.at("type").choice({"image", "checker", "mip_colors", "contour_glyphs", "dds"}));
    if (t.kind == TextureKind::Image) {
        const JsonNode f = o.at("file");
        t.file = resolve(node.file(), f.string());
        t.where = f.where();
        check_image_header(t.file, t.where); // the pixels are read when the pipeline is built
    } else if (t.kind == TextureKind::Dds) {
        const JsonNode f = o.at("file");
        t.file = resolve(node.file(), f.string());
        t.where = f.where();
        require_regular_file(f, t.file, "DDS file");
        read_dds(t.file, t.where, /*header_only=*/true); // the blocks: when the pipeline is built
        if (auto n = o.get("block_offset")) {
            const auto e = n->array(2, 2);
            t.block_offset = {int(e[0].integer(0, 3)), int(e[1].integer(0, 3))};
        }
    } else {
        if (auto n = o.get("block_offset")) n->fail("'block_offset' applies to type \"dds\" only");
        const auto sz = size2(o.at("size"), 1, kMaxTextureSize);
        t.width = sz[0];
        t.height = sz[1];
    }
    if (t.kind == TextureKind::Checker) {
        if (auto n = o.get("squares")) t.squares = int(n->integer(1, 4096));
        if (auto n = o.get("colors")) {
            const auto e = n->array(2, 2);
            t.colors = {color(e[0]), color(e[1])};
        }
    }
    if (t.kind == TextureKind::ContourGlyphs) {
        if (auto n = o.get("text")) {
            t.text = n->string();
            if (t.text.empty() || t.text.size() > 64) n->fail("expected 1 to 64 glyphs");
            for (const char c : t.text)
                if (glyph_charset().find(c) == std::string::npos)
                    n->fail("no glyph for '" + printable(std::string_view(&c, 1)) + "' (have \"" +
                            glyph_charset() + "\")");
            t.where = n->where();
        }
    }
    o.finish();
    return t;
}

Wrap parse_wrap(const JsonNode& n) {
    return Wrap(n.choice({"repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border"}));
}

TextureBinding parse_binding(const JsonNode& node, const std::map<std::string, std::size_t>& ids) {
    JsonObject o(node, {"ref", "wrap", "filter", "lod_bias", "min_lod", "max_lod", "border_color"});
    TextureBinding b;
    const JsonNode ref = o.at("ref");
    const auto it = ids.find(ref.string());
    if (it == ids.end()) ref.fail("no texture of this name in 'textures'");
    b.texture = it->second;
    if (auto n = o.get("wrap")) {
        if (n->raw().is_array()) {
            const auto e = n->array(2, 2);
            b.wrap_s = parse_wrap(e[0]);
            b.wrap_t = parse_wrap(e[1]);
        } else {
            b.wrap_s = b.wrap_t = parse_wrap(*n);
        }
    }
    if (auto n = o.get("filter"))
        b.filter = Filter(n->choice({"nearest", "bilinear", "trilinear"}));
    if (auto n = o.get("lod_bias")) b.lod_bias = n->number(-16, 16);
    if (auto n = o.get("min_lod")) b.min_lod = n->number(-16, 16);
    if (auto n = o.get("max_lod")) b.max_lod = n->number(-16, 16);
    if (auto n = o.get("border_color")) b.border = color(*n);
    o.finish();
    if (b.min_lod > b.max_lod) node.fail("min_lod must not exceed max_lod");
    return b;
}

// A 2D texture's `modulate` list (docs/scenes.md, "2D chains"): each link another 2D binding
// whose sample channel moves offset_u or offset_v.
std::vector<TextureChainLink> parse_texture_chain(const JsonNode& list,
                                                  const std::map<std::string, std::size_t>& ids,
                                                  const VolumeSceneDesc& volume) {
    std::vector<TextureChainLink> chain;
    for (const JsonNode& e : list.array(1, kMaxChainLinks)) {
        JsonObject o(e, {"target", "texture", "channel", "amount"});
        TextureChainLink l;
        const JsonNode target = o.at("target");
        const std::size_t t = target.choice({"offset_u", "offset_v", "offset_w", "color",
                                             "transparency", "ambient", "diffuse", "specular"});
        if (t > 1)
            target.fail("a 2D texture's modulate list moves its coordinates: expected offset_u or "
                        "offset_v");
        l.link.axis = int(t);
        const JsonNode tex = o.at("texture");
        if (tex.raw().is_object() && tex.raw().contains("ref") && tex.raw()["ref"].is_string()) {
            const std::string ref = tex.raw()["ref"].get<std::string>();
            for (const VolumeTextureDesc& d : volume.textures)
                if (d.name == ref)
                    tex.child("ref").fail("a 3D texture; a 2D texture's chain takes 2D textures");
            if (tex.raw().contains("modulate"))
                tex.child("modulate")
                    .fail("a chain's texture has no chain of its own (2D chains are one link "
                          "deep)");
        }
        l.texture = parse_binding(tex, ids);
        if (auto n = o.get("channel")) l.link.channel = int(n->choice({"r", "g", "b", "t"}));
        if (auto n = o.get("amount")) l.amount = n->number(-1, 1);
        l.link.amount_raw = std::int32_t(std::llround(l.amount * 131072.0)); // ·2^17, exact
        o.finish();
        chain.push_back(l);
    }
    return chain;
}

ContourLayer parse_layer(const JsonNode& node, const std::map<std::string, std::size_t>& ids) {
    JsonObject o(node, {"texture", "color"});
    ContourLayer l;
    if (auto n = o.get("texture")) l.texture = parse_binding(*n, ids);
    if (auto n = o.get("color")) l.color = color(*n);
    o.finish();
    return l;
}

// The plane's keys (SPEC §4.1): P(s, t) = origin + s·u_axis + t·v_axis.
void parse_plane_keys(JsonObject& o, Object& ob) {
    ob.origin = vec3(o.at("origin"));
    ob.u_axis = vec3(o.at("u_axis"));
    ob.v_axis = vec3(o.at("v_axis"));
    const double area = glm::length(glm::cross(ob.u_axis, ob.v_axis));
    if (!(area > 1e-12 * glm::length(ob.u_axis) * glm::length(ob.v_axis)) || area == 0)
        o.node().fail("u_axis and v_axis must be non-zero and not parallel");
}

Placement parse_placement(const JsonNode& node) {
    JsonObject o(node, {"translate", "rotate_deg", "scale"});
    Placement p;
    if (auto n = o.get("translate")) p.translate = vec3(*n);
    if (auto n = o.get("rotate_deg")) {
        const auto a = n->vec3(-360, 360);
        p.rotate_deg = {a[0], a[1], a[2]};
    }
    if (auto n = o.get("scale")) {
        const auto a = n->vec3(1e-6, kCoordLimit);
        p.scale = {a[0], a[1], a[2]};
    }
    o.finish();
    return p;
}

// Height samples |z| ≤ 1 (object units), z = height_scale · value.
constexpr int kMaxHeightSamples = 4096;

HeightField heights_from_image(const JsonNode& node, const std::string& path, double scale) {
    require_regular_file(node, path, "height image");
    const std::string name = printable_path(path);
    std::string error;
    auto in = image_io::module().open(path, /*unassociated_alpha=*/false, error);
    if (!in)
        throw InputError(node.where(),
                         "cannot read height image '" + name + "': " + oiio_message(error));
    const image_io::ImageHeader spec = in->header();
    if (spec.deep || spec.channels < 1 || spec.width < 2 || spec.height < 2 ||
        spec.width > kMaxHeightSamples || spec.height > kMaxHeightSamples || spec.depth != 1) {
        throw InputError(node.where(),
                         "height image '" + name + "' is " + std::to_string(spec.width) + "x" +
                             std::to_string(spec.height) + (spec.deep ? " deep" : "") +
                             "; flat 2D images of 2 to 4096 samples a side are "
                             "supported");
    }
    // OpenImageIO reads whole pixels before it picks the first channel.
    const std::uint64_t bytes =
        std::uint64_t(spec.width) * std::uint64_t(spec.height) * spec.pixel_bytes;
    if (bytes > kMaxImageBytes)
        throw InputError(node.where(), "height image '" + name + "' holds " +
                                           std::to_string(bytes) + " bytes of pixels, more than " +
                                           "the limit of " + std::to_string(kMaxImageBytes) +
                                           " (1 GiB)");
    // The first channel, as OpenImageIO converts it to float: 0 … 1 for integer formats.
    std::vector<float> px(std::size_t(spec.width) * std::size_t(spec.height));
    if (!in->read_float(1, px.data(), error))
        throw InputError(node.where(),
                         "cannot read height image '" + name + "': " + oiio_message(error));
    HeightField h;
    h.width = spec.width;
    h.height = spec.height;
    h.z.reserve(px.size());
    for (std::size_t i = 0; i < px.size(); ++i) {
        const double z = scale * double(px[i]);
        if (!std::isfinite(z) || std::fabs(z) > 1) {
            throw InputError(node.where(), "height image '" + name + "' sample " +
                                               std::to_string(i) + " times height_scale is " +
                                               std::to_string(z) + "; heights must lie in [-1, 1]");
        }
        h.z.push_back(z);
    }
    return h;
}

HeightField heights_inline(const JsonNode& node, double scale) {
    HeightField h;
    const auto rows = node.array(2, kMaxHeightSamples);
    h.height = int(rows.size());
    for (const JsonNode& r : rows) {
        const auto e = r.array(2, kMaxHeightSamples);
        if (h.width == 0) h.width = int(e.size());
        if (int(e.size()) != h.width)
            r.fail("every row of heights must have " + std::to_string(h.width) + " samples");
        for (const JsonNode& v : e) {
            const double z = scale * v.number(-kCoordLimit, kCoordLimit);
            if (std::fabs(z) > 1) v.fail("heights times height_scale must lie in [-1, 1]");
            h.z.push_back(z);
        }
    }
    return h;
}

// The free forms' keys (SPEC §4.6): shape, placement, height samples, mapping.
void parse_free_form_keys(JsonObject& o, Object& ob) {
    if (auto n = o.get("radii")) {
        const auto a = n->vec3(1e-6, 1);
        ob.radii = {a[0], a[1], a[2]};
        if (o.has("radius")) o.at("radius").fail("give either radii or radius, not both");
        if (o.has("half_height"))
            o.at("half_height").fail("give either radii or half_height, not both");
    }
    if (auto n = o.get("radius")) ob.radii.x = ob.radii.y = ob.radii.z = n->number(1e-6, 1);
    if (auto n = o.get("half_height")) ob.radii.z = n->number(1e-6, 1);
    if (auto n = o.get("placement")) ob.placement = parse_placement(*n);
    switch (ob.kind) {
    case ObjectKind::Sphere:
    case ObjectKind::Ellipsoid:
        ob.mapping = VolumeMapping::Spherical;
        break;
    case ObjectKind::Cylinder:
    case ObjectKind::Cone:
    case ObjectKind::Paraboloid:
        ob.mapping = VolumeMapping::Cylindrical;
        break;
    default:
        ob.mapping = VolumeMapping::Linear;
    }
    if (auto n = o.get("mapping"))
        ob.mapping = VolumeMapping(
            n->choice({"linear", "cylindrical", "spherical", "spherical_colatitude"}));
    if (ob.kind == ObjectKind::HeightNet) {
        double scale = 1;
        if (auto n = o.get("height_scale")) scale = n->number(-kCoordLimit, kCoordLimit);
        const JsonNode h = o.at("heights");
        if (h.raw().is_string()) {
            const std::string file = resolve(h.file(), h.string());
            ob.heights = heights_from_image(h, file, scale);
            ob.heights.file = file;
        } else if (h.raw().is_array())
            ob.heights = heights_inline(h, scale);
        else
            h.fail("expected an image file name or an array of rows of samples");
    }
}

Object parse_object(const JsonNode& node, const std::map<std::string, std::size_t>& ids,
                    const VolumeSceneDesc& volume) {
    std::vector<std::string> known = {
        "type",      "origin",  "u_axis",       "v_axis",  "radii", "radius",  "half_height",
        "placement", "mapping", "height_scale", "heights", "color", "texture", "contour"};
    for (const char* k : object_shading_keys()) known.emplace_back(k);
    JsonObject o(node, std::move(known));
    Object ob;
    ob.kind = ObjectKind(o.at("type").choice(
        {"plane", "sphere", "ellipsoid", "cylinder", "cone", "paraboloid", "box", "heightnet"}));
    if (is_free_form(ob.kind))
        parse_free_form_keys(o, ob);
    else
        parse_plane_keys(o, ob);
    if (auto n = o.get("color")) ob.color = color(*n);
    if (auto n = o.get("texture")) {
        // A plane's texture may have a chain: its `modulate` key, taken out before the binding's
        // own keys are checked.
        nlohmann::json binding = n->raw();
        if (binding.is_object() && binding.contains("modulate")) {
            const JsonNode list = n->child("modulate");
            ob.texture_chain = parse_texture_chain(list, ids, volume);
            binding.erase("modulate");
        }
        ob.texture = parse_binding(JsonNode(binding, n->file(), n->path()), ids);
    }
    if (auto n = o.get("contour")) {
        if (is_free_form(ob.kind)) n->fail("contour textures are supported on planes only");
        JsonObject c(*n, {"shape", "inside", "outside"});
        ContourBinding cb;
        cb.shape = parse_binding(c.at("shape"), ids);
        if (auto m = c.get("inside")) cb.inside = parse_layer(*m, ids);
        if (auto m = c.get("outside")) cb.outside = parse_layer(*m, ids);
        c.finish();
        ob.contour = cb;
    }
    ob.shading = parse_object_shading(o, is_free_form(ob.kind), ob.kind == ObjectKind::Box, volume,
                                      ids); // volume features (scene_volume.cpp)
    o.finish();
    return ob;
}

} // namespace

Scene load_scene(const std::string& path) {
    const nlohmann::json j = read_json_file(path);
    Scene s;
    s.file = path;
    std::vector<std::string> known = {"camera",  "textures",   "objects",
                                      "effects", "background", "hardware"};
    for (const char* k : volume_scene_keys()) known.emplace_back(k);
    JsonObject top(JsonNode(j, path, ""), std::move(known)); // unknown keys first
    s.camera = parse_camera(top.at("camera"));

    std::map<std::string, std::size_t> ids;
    if (auto n = top.get("textures")) {
        JsonObject tex(*n);
        for (const std::string& name : tex.keys()) {
            if (is_volume_texture(tex.at(name))) { // 3D textures (scene_volume.cpp)
                parse_volume_texture(name, tex.at(name), s.volume);
                continue;
            }
            ids[name] = s.textures.size();
            s.textures.push_back(parse_texture(name, tex.at(name)));
        }
        tex.finish();
    }
    parse_volume_scene_keys(top, s.volume); // transfer_functions, lights
    const JsonNode objs = top.at("objects");
    for (const JsonNode& o : objs.array(0, 4096))
        s.objects.push_back(parse_object(o, ids, s.volume));

    if (auto n = top.get("effects")) {
        JsonObject e(*n, {"mipmap", "contour"});
        if (auto m = e.get("mipmap")) s.effects.mipmap = m->boolean();
        if (auto m = e.get("contour")) s.effects.contour = m->boolean();
        e.finish();
    }
    if (auto n = top.get("background")) s.background = color(*n);
    if (auto n = top.get("hardware")) {
        if (n->raw().is_string()) {
            const std::string cfg = resolve(path, n->string());
            require_regular_file(*n, cfg, "hardware configuration file");
            s.hardware = load_config_file(cfg);
            s.hardware_file = cfg;
        } else {
            s.hardware = config_from_json(n->raw(), path, "hardware");
        }
    }
    top.finish();
    return s;
}

const char* to_string(Wrap w) {
    switch (w) {
    case Wrap::Repeat:
        return "repeat";
    case Wrap::MirroredRepeat:
        return "mirrored_repeat";
    case Wrap::ClampToEdge:
        return "clamp_to_edge";
    case Wrap::ClampToBorder:
        return "clamp_to_border";
    }
    return "?";
}

const char* to_string(Filter f) {
    switch (f) {
    case Filter::Nearest:
        return "nearest";
    case Filter::Bilinear:
        return "bilinear";
    case Filter::Trilinear:
        return "trilinear";
    }
    return "?";
}

const char* to_string(TextureKind k) {
    switch (k) {
    case TextureKind::Image:
        return "image";
    case TextureKind::Checker:
        return "checker";
    case TextureKind::MipColors:
        return "mip_colors";
    case TextureKind::Dds:
        return "dds";
    case TextureKind::ContourGlyphs:
        return "contour_glyphs";
    }
    return "?";
}

const char* to_string(ObjectKind k) {
    switch (k) {
    case ObjectKind::Plane:
        return "plane";
    case ObjectKind::Sphere:
        return "sphere";
    case ObjectKind::Ellipsoid:
        return "ellipsoid";
    case ObjectKind::Cylinder:
        return "cylinder";
    case ObjectKind::Cone:
        return "cone";
    case ObjectKind::Paraboloid:
        return "paraboloid";
    case ObjectKind::Box:
        return "box";
    case ObjectKind::HeightNet:
        return "heightnet";
    }
    return "?";
}

bool is_free_form(ObjectKind k) {
    return k != ObjectKind::Plane;
}

std::string resolve(const std::string& scene_file, const std::string& rel) {
    const std::filesystem::path p(rel);
    if (p.is_absolute()) return rel;
    return (std::filesystem::path(scene_file).parent_path() / p).lexically_normal().string();
}

} // namespace texsim
