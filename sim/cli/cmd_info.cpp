// `texsim info SCENE`: what the scene holds and the hardware configuration it runs with.
#include <ostream>

#include "cli/commands.hpp"
#include "texsim/config.hpp"
#include "texsim/scene.hpp"

namespace texsim::cli {

namespace {

void print_binding(std::ostream& out, const Scene& s, const TextureBinding& b) {
    out << s.textures[b.texture].name << " (" << to_string(b.filter) << ", wrap "
        << to_string(b.wrap_s) << "/" << to_string(b.wrap_t) << ", lod bias " << b.lod_bias
        << ", clamp [" << b.min_lod << ", " << b.max_lod << "])";
}

void print_scene(std::ostream& out, const Scene& s) {
    const Camera& c = s.camera;
    out << "scene " << s.file << "\n";
    out << "camera " << c.width << "x" << c.height << ", fov_y " << c.fov_y_deg << " deg\n";
    out << "textures " << s.textures.size() << "\n";
    for (const auto& t : s.textures) {
        out << "  " << t.name << ": " << to_string(t.kind);
        if (t.kind == TextureKind::Image)
            out << " " << t.file;
        else
            out << " " << t.width << "x" << t.height;
        out << "\n";
    }
    print_volume_scene(out, s.volume); // 3D textures, transfer functions, lights
    out << "objects " << s.objects.size() << "\n";
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const Object& o = s.objects[i];
        out << "  [" << i << "] " << to_string(o.kind);
        if (is_free_form(o.kind)) out << " (" << to_string(o.mapping) << " mapping)";
        if (o.texture) {
            out << ", texture ";
            print_binding(out, s, *o.texture);
        }
        if (o.contour) {
            out << ", contour ";
            print_binding(out, s, o.contour->shape);
        }
        print_object_shading(out, s.volume, o.shading);
        out << "\n";
    }
    out << "effects mipmap " << (s.effects.mipmap ? "on" : "off") << ", contour "
        << (s.effects.contour ? "on" : "off") << "\n";
    out << "hardware config " << hash_hex(config_hash(s.hardware)) << "\n";
    const HardwareConfig defaults;
    for (const auto& k : knobs()) {
        if (s.hardware.*k.member != defaults.*k.member)
            out << "  " << k.name() << " = " << k.value_name(s.hardware.*k.member) << " (default "
                << k.value_name(k.def) << ")\n";
    }
}

} // namespace

void add_info_command(CLI::App& app, std::vector<Command>& commands) {
    auto* sub = app.add_subcommand("info", "Load a scene (strictly) and show what it holds and "
                                           "the pipeline composed for it");
    auto scene = std::make_shared<std::string>();
    sub->add_option("SCENE", *scene, "Scene file (JSON)")->required();
    commands.push_back({sub, [=](std::ostream& out, std::ostream&) {
                            print_scene(out, load_scene(*scene));
                            return 0;
                        }});
}

} // namespace texsim::cli
