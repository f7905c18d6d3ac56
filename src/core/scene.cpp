#include "texsim/scene.hpp"

#include <cmath>
#include <filesystem>
#include <map>

#include <OpenImageIO/imageio.h>
#include <glm/geometric.hpp>

#include "core/strict_json.hpp"
#include "texsim/error.hpp"

namespace texsim {

namespace {

constexpr double kCoordLimit = 1e6; // world coordinates, |x| ≤ 1e6
constexpr int kMaxTextureSize = 16384;

std::string resolve(const std::string& scene_file, const std::string& rel) {
    const std::filesystem::path p(rel);
    if (p.is_absolute()) return rel;
    return (std::filesystem::path(scene_file).parent_path() / p).lexically_normal().string();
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
    JsonObject o(node);
    Camera c;
    c.position = vec3(o.at("position"));
    c.look_at = vec3(o.at("look_at"));
    if (auto n = o.get("up")) c.up = vec3(*n);
    if (auto n = o.get("fov_y_deg")) c.fov_y_deg = n->number(1e-3, 179.0);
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

void check_image_file(const JsonNode& node, const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string why = OIIO::geterror();
        if (why.empty()) why = "cannot open";
        throw InputError(node.file() + ": " + node.path(),
                         "cannot read image '" + path + "': " + why);
    }
    const auto& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.width > kMaxTextureSize ||
        spec.height > kMaxTextureSize || spec.depth != 1) {
        throw InputError(node.file() + ": " + node.path(),
                         "image '" + path + "' is " + std::to_string(spec.width) + "x" +
                             std::to_string(spec.height) + "x" + std::to_string(spec.depth) +
                             "; 2D images of 1 to 16384 texels a side are supported");
    }
    in->close();
}

TextureDesc parse_texture(const std::string& name, const JsonNode& node) {
    JsonObject o(node);
    TextureDesc t;
    t.name = name;
    t.kind = TextureKind(o.at("type").choice({"image", "checker", "mip_colors", "contour_glyphs"}));
    if (t.kind == TextureKind::Image) {
        const JsonNode f = o.at("file");
        t.file = resolve(node.file(), f.string());
        check_image_file(f, t.file);
    } else {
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
        }
    }
    o.finish();
    return t;
}

Wrap parse_wrap(const JsonNode& n) {
    return Wrap(n.choice({"repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border"}));
}

TextureBinding parse_binding(const JsonNode& node, const std::map<std::string, std::size_t>& ids) {
    JsonObject o(node);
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

ContourLayer parse_layer(const JsonNode& node, const std::map<std::string, std::size_t>& ids) {
    JsonObject o(node);
    ContourLayer l;
    if (auto n = o.get("texture")) l.texture = parse_binding(*n, ids);
    if (auto n = o.get("color")) l.color = color(*n);
    o.finish();
    return l;
}

Object parse_object(const JsonNode& node, const std::map<std::string, std::size_t>& ids) {
    JsonObject o(node);
    Object ob;
    ob.kind = ObjectKind(o.at("type").choice({"plane"}));
    ob.origin = vec3(o.at("origin"));
    ob.u_axis = vec3(o.at("u_axis"));
    ob.v_axis = vec3(o.at("v_axis"));
    if (auto n = o.get("color")) ob.color = color(*n);
    if (auto n = o.get("texture")) ob.texture = parse_binding(*n, ids);
    if (auto n = o.get("contour")) {
        JsonObject c(*n);
        ContourBinding cb;
        cb.shape = parse_binding(c.at("shape"), ids);
        if (auto m = c.get("inside")) cb.inside = parse_layer(*m, ids);
        if (auto m = c.get("outside")) cb.outside = parse_layer(*m, ids);
        c.finish();
        ob.contour = cb;
    }
    o.finish();
    const double area = glm::length(glm::cross(ob.u_axis, ob.v_axis));
    if (!(area > 1e-12 * glm::length(ob.u_axis) * glm::length(ob.v_axis)) || area == 0)
        node.fail("u_axis and v_axis must be non-zero and not parallel");
    return ob;
}

} // namespace

Scene load_scene(const std::string& path) {
    const nlohmann::json j = read_json_file(path);
    Scene s;
    s.file = path;
    JsonObject top(JsonNode(j, path, ""));
    s.camera = parse_camera(top.at("camera"));

    std::map<std::string, std::size_t> ids;
    if (auto n = top.get("textures")) {
        JsonObject tex(*n);
        for (const std::string& name : tex.keys()) {
            ids[name] = s.textures.size();
            s.textures.push_back(parse_texture(name, tex.at(name)));
        }
        tex.finish();
    }
    const JsonNode objs = top.at("objects");
    for (const JsonNode& o : objs.array(0, 4096)) s.objects.push_back(parse_object(o, ids));

    if (auto n = top.get("effects")) {
        JsonObject e(*n);
        if (auto m = e.get("mipmap")) s.effects.mipmap = m->boolean();
        if (auto m = e.get("contour")) s.effects.contour = m->boolean();
        e.finish();
    }
    if (auto n = top.get("background")) s.background = color(*n);
    if (auto n = top.get("hardware")) {
        if (n->raw().is_string()) {
            const std::string cfg = resolve(path, n->string());
            if (!std::filesystem::exists(cfg))
                n->fail("hardware configuration file '" + cfg + "' does not exist");
            s.hardware = load_config_file(cfg);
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
    case TextureKind::ContourGlyphs:
        return "contour_glyphs";
    }
    return "?";
}

bool is_free_form(ObjectKind k) { return k != ObjectKind::Plane; }

} // namespace texsim
