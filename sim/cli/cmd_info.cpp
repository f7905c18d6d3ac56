// `texsim info SCENE`: what the scene holds, the hardware configuration it runs with, and the
// pipeline composed for it: each unit built, its input and output formats (the stage headers'
// `using` formats) and its latency and initiation interval in the timing model.
#include <ostream>
#include <sstream>

#include "cli/commands.hpp"
#include "texsim/config.hpp"
#include "texsim/scene.hpp"
#include "texsim/simd.hpp"
#include "texsim/volume.hpp"
#include "timing/stage_timing.hpp"
#include "unit/pipeline.hpp"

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
    out << "camera " << c.width << "x" << c.height << ", fov_y " << c.fov_y_deg << " deg";
    if (c.pixel_aspect != 1) out << ", pixel_aspect " << c.pixel_aspect;
    out << "\n";
    out << "textures " << s.textures.size() << "\n";
    for (const auto& t : s.textures) {
        out << "  " << t.name << ": " << to_string(t.kind);
        if (t.kind == TextureKind::Image)
            out << " " << t.file;
        else if (t.kind == TextureKind::Dds)
            out << " " << t.file << ", block_offset " << t.block_offset[0] << " "
                << t.block_offset[1];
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
        for (const TextureChainLink& l : o.texture_chain) {
            out << ", moved (offset_" << (l.link.axis == 0 ? "u" : "v") << ", channel "
                << "rgbt"[l.link.channel] << ", amount " << l.amount << ") by ";
            print_binding(out, s, l.texture);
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

// "TexCoord s16.8 (24 bits)": a format by name, sign, integer and fraction bits.
template <typename F>
std::string format(const char* name) {
    std::ostringstream o;
    o << name << " " << (F::is_signed ? "s" : "u") << F::int_bits << "." << F::frac_bits << " ("
      << F::width << " bits)";
    return o.str();
}

std::string filter_list(const Pipeline& p) {
    std::ostringstream s;
    const char* sep = "";
    for (Filter f : p.filters()) {
        s << sep << to_string(f);
        sep = ", ";
    }
    return s.str();
}

void print_pipeline(std::ostream& out, const Pipeline& p) {
    const timing::StageTiming t = timing::stage_timing(p.scene().hardware);
    out << "pipeline";
    const char* sep = " ";
    for (const std::string& n : p.stage_names()) {
        out << sep << n;
        sep = " -> ";
    }
    out << "\n";
    for (const std::string& n : p.stage_names()) {
        out << "  " << n << ": ";
        if (n == "perspective") {
            out << "in rows N_u, N_v, N_w (int64, forward differences); out u, v "
                << format<TexCoord>("TexCoord") << ", W " << format<WMantissa>("WMantissa")
                << " x 2^exp, 1/W " << format<Reciprocal>("Reciprocal") << "; latency "
                << t.perspective << ", II 1";
        } else if (n == "hit") {
            out << "the testbench's geometry (Embree 3, double; docs/geometry.md): primary ray -> "
                << "object-space hit X, Y, Z " << format<ObjectCoord>("ObjectCoord") << " ("
                << p.scene().hardware.volume_coord_frac_bits
                << " fraction bits used), D^2 and d (u0.40 x 2^exp); not a hardware stage";
        } else if (n == "mapping") {
            out << "linear / cylindrical / spherical (CORDIC "
                << p.scene().hardware.volume_cordic_iterations
                << " iterations, digit-recurrence sqrt); out U, V, W "
                << format<MappedCoord>("MappedCoord") << " (angles "
                << p.scene().hardware.volume_angle_frac_bits
                << " fraction bits), flags pole/seam/origin; CORDIC " << t.cordic
                << " cycles, sqrt " << t.sqrt << " cycles; latency / II: linear "
                << t.mapping_latency(VolumeMapping::Linear) << " / "
                << t.mapping_interval(VolumeMapping::Linear) << ", cylindrical "
                << t.mapping_latency(VolumeMapping::Cylindrical) << " / "
                << t.mapping_interval(VolumeMapping::Cylindrical) << ", spherical "
                << t.mapping_latency(VolumeMapping::Spherical) << " / "
                << t.mapping_interval(VolumeMapping::Spherical)
                << " (in the perspective stage's place)";
        } else if (n == "chain") {
            out << "in each link's Rgba8 sample (a lookup of its own, before the texture's); out "
                << "du, dv " << format<TexCoord>("TexCoord")
                << " = sum of (sample - 128) x amount texture units, rounded half up; the "
                << "address reads u + du, v + dv saturated; the lookups are the filter's passes";
        } else if (n == "lod") {
            out << (p.freeform() ? "planes: " : "") << "in W " << format<WMantissa>("WMantissa")
                << "; log2 " << format<Log2Value>("Log2Value") << "; out lambda "
                << format<Lambda>("Lambda") << ", gamma " << format<LodWeight>("LodWeight")
                << ", levels; latency " << t.lod << ", II 1";
            if (p.freeform())
                out << "; free forms: the curved-surface LOD (2 delta D^2 / d times the mapping's "
                    << "texel scale, the same log2 and " << format<Lambda>("Lambda")
                    << " lambda; docs/stage_volume.md), latency "
                    << t.surface_lod_latency(VolumeMapping::Linear) << " (linear) / "
                    << t.surface_lod_latency(VolumeMapping::Spherical) << " (angular), II 1";
        } else if (n == "address") {
            out << "in u, v " << format<TexCoord>("TexCoord") << ", levels; out texel indices, "
                << "alpha/beta " << format<TexelWeight>("TexelWeight") << " per level; latency "
                << t.address << ", II 1";
        } else if (n == "fetch") {
            out << "in texel addresses; out 4 or 8 texels Rgba8; tag check II max(1, "
                << "ceil(lines/" << t.cache_ports << ")), memory latency " << t.memory_latency
                << ", fragment FIFO " << t.fragment_fifo;
        } else if (n == "filter") {
            out << "modes " << filter_list(p) << " (bound per binding at setup); in texels, "
                << format<BlendWeight>("BlendWeight") << " weights; lerps "
                << format<Blend>("Blend") << "; out Rgba8; latency " << t.filter_latency(1)
                << " (bilinear) / " << t.filter_latency(2) << " (trilinear), II "
                << t.filter_interval(1) << " / " << t.filter_interval(2);
        } else if (n == "volume") {
            out << "3D textures (8-voxel interpolation, " << format<BlendWeight>("BlendWeight")
                << " weights), texture chains, Phong in the testbench (double); each 3D "
                << "lookup " << timing::StageTiming::kPassesPer3dLookup
                << " filter passes; Phong after the filter, latency "
                << "(5 + P)*" << t.mul << " + 6 + lights - 1 (P the power's multiplies; "
                << "shininess 16, 1 light: " << t.phong_latency(16, 1) << "), II lights";
        } else if (n == "march") {
            out << "ray march through boxes: transfer function, front-to-back compositing "
                << "(Rgba8); one 3D lookup per sample (" << timing::StageTiming::kPassesPer3dLookup
                << " filter passes)";
        } else if (n == "contour") {
            const HardwareConfig& hw = p.scene().hardware;
            out << "in T " << format<Blend>("Blend") << ", log2 Ps " << format<Lambda>("Lambda")
                << (hw.contour_rule == 0 ? " (the paper's lambda)" : " (lambda - 1, footprint)")
                << ", gamma' "
                << (hw.contour_gamma == 0 ? "frac(-log2 Ps)" : "2^frac(-log2 Ps) - 1 (ROM)")
                << "; T' " << format<ContourT>("ContourT") << "; out Rgba8; latency " << t.contour
                << ", II 1";
        }
        out << "\n";
    }
    out << "goldens stage-local and end-to-end for the stages above\n";
    out << "SIMD target " << simd_target() << " (this CPU and binary: " << simd_target_list()
        << "; force with --simd or TEXSIM_SIMD)\n";
}

} // namespace

void add_info_command(CLI::App& app, std::vector<Command>& commands) {
    auto* sub = app.add_subcommand("info", "Load a scene (strictly) and show what it holds and "
                                           "the pipeline composed for it");
    auto scene = std::make_shared<std::string>();
    sub->add_option("SCENE", *scene, "Scene file (JSON)")->required();
    commands.push_back({sub, [=](std::ostream& out, std::ostream&) {
                            const Scene s = load_scene(*scene);
                            // Built (textures read) before anything is printed: a texture
                            // that fails to read leaves stdout empty.
                            const Pipeline pipeline(s, PipelineOptions{false});
                            print_scene(out, s);
                            print_pipeline(out, pipeline);
                            return 0;
                        }});
}

} // namespace texsim::cli
