// The C API (include/texsim/texsim.h) over the texture unit: a Pipeline built without goldens,
// and the stage units its bindings are set up for, called with the caller's inputs.
#include "texsim/texsim.h"

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "texsim/config.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "unit/pipeline.hpp"

struct texsim_model {
    explicit texsim_model(const texsim::Scene& s)
        : pipeline(s, texsim::PipelineOptions{false}), persp(s.hardware), lod(s.hardware),
          address(s.hardware), trilinear(s.hardware), contour(s.hardware) {}
    texsim::Pipeline pipeline;
    texsim::PerspectiveUnit persp;
    texsim::LodUnit lod;
    texsim::AddressUnit address;
    texsim::TrilinearUnit trilinear;
    texsim::ContourUnit contour; // for the contour calls, whether or not the scene has one
};

namespace {

thread_local std::string last_error;

texsim_status fail(texsim_status s, std::string message) {
    last_error = std::move(message);
    return s;
}

// A model table (a ROM an RTL stage reads) into out[0 … min(capacity, size)), its size to
// *count: the *_table calls.
template <class T>
texsim_status copy_table(const char* call, const std::vector<T>& table, uint64_t* out,
                         int32_t capacity, int32_t* count) {
    if (!count || (capacity > 0 && !out))
        return fail(TEXSIM_BAD_ARGUMENT, std::string(call) + ": null argument");
    *count = int32_t(table.size());
    for (std::size_t i = 0; i < table.size() && int64_t(i) < int64_t(capacity); ++i)
        out[i] = uint64_t(table[i]);
    return TEXSIM_OK;
}

// A raw λ outside s5.8 refused, naming the call and argument.
bool lambda_in_range(int32_t raw, const char* call, const char* name) {
    if (raw >= texsim::Lambda::raw_min && raw <= texsim::Lambda::raw_max) return true;
    fail(TEXSIM_BAD_ARGUMENT,
         std::string(call) + ": " + name + " " + std::to_string(raw) + " is not s5.8");
    return false;
}

// Runs f, turning exceptions into a status and the thread's message.
template <class F>
texsim_status guarded(F f) {
    try {
        return f();
    } catch (const texsim::InputError& e) {
        return fail(TEXSIM_BAD_INPUT, e.what());
    } catch (const std::exception& e) {
        return fail(TEXSIM_INTERNAL, e.what());
    }
}

// The binding `b` of scene object `object`, or null with the message set.
const texsim::BoundTexture* binding_of(const texsim_model* m, int32_t object, texsim_binding b) {
    if (!m) {
        last_error = "texsim: null model";
        return nullptr;
    }
    const auto& planes = m->pipeline.planes();
    if (object < 0 || std::size_t(object) >= planes.size() ||
        planes[std::size_t(object)].free_form) {
        last_error = "texsim: object " + std::to_string(object) + " is not a plane of the scene";
        return nullptr;
    }
    const texsim::PlaneSetup& p = planes[std::size_t(object)];
    const std::optional<texsim::BoundTexture>* slot[] = {&p.texture, &p.shape, &p.inside,
                                                         &p.outside};
    static_assert(TEXSIM_LINK1 - TEXSIM_LINK0 + 1 == texsim::kMaxChainLinks,
                  "one texsim_binding per chain link");
    const int link = int(b) - TEXSIM_LINK0;
    if (link >= 0 && link < int(p.chain.size())) return &p.chain[std::size_t(link)];
    if (int(b) < 0 || int(b) > 3 || !*slot[int(b)]) {
        last_error = "texsim: object " + std::to_string(object) + " has no binding " +
                     std::to_string(int(b)) +
                     " (0 texture, 1 shape, 2 inside, 3 outside, 4 and 5 its chain's links)";
        return nullptr;
    }
    return &**slot[int(b)];
}

void to_c(const texsim::LevelAddress& a, texsim_level_address& o) {
    o.level = a.level;
    for (int k = 0; k < 2; ++k) {
        o.i[k] = a.i[std::size_t(k)];
        o.j[k] = a.j[std::size_t(k)];
    }
    o.alpha_raw = std::uint16_t(a.alpha.raw());
    o.beta_raw = std::uint16_t(a.beta.raw());
    const auto split = [](const texsim::CoordSplit& c, texsim_coord_split& s) {
        s.block = c.block;
        s.local = c.local;
        s.weight_raw = std::uint16_t(c.weight.raw());
        s.drop = c.drop;
    };
    split(a.su, o.su);
    split(a.sv, o.sv);
    for (int k = 0; k < 4; ++k) o.addr[k] = a.addr[std::size_t(k)];
    o.border_mask = a.border_mask;
}

void from_c(const texsim_level_address& o, texsim::LevelAddress& a) {
    a.level = o.level;
    for (int k = 0; k < 2; ++k) {
        a.i[std::size_t(k)] = o.i[k];
        a.j[std::size_t(k)] = o.j[k];
    }
    a.alpha = texsim::TexelWeight::from_raw(o.alpha_raw);
    a.beta = texsim::TexelWeight::from_raw(o.beta_raw);
    for (int k = 0; k < 4; ++k) a.addr[std::size_t(k)] = o.addr[k];
    a.border_mask = o.border_mask;
}

void to_c(const texsim::TrilinearOut& t, texsim_filter_out& o) {
    for (int k = 0; k < 4; ++k) {
        o.rgba[k] = t.color[std::size_t(k)];
        o.unrounded_raw[k] = std::uint16_t(t.unrounded[std::size_t(k)].raw());
    }
}

texsim::Quad quad(const std::uint8_t (&q)[4][4]) {
    texsim::Quad out;
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 4; ++c) out[std::size_t(k)][std::size_t(c)] = q[k][c];
    return out;
}

// Whether the texels level address `l` names are inside its level of `t`'s texture (−1 for
// the border, with its bit in border_mask); else false with the message set.
bool level_in_texture(const texsim::BoundTexture& t, const texsim::LevelAddress& l,
                      const char* call) {
    if (l.level >= t.chain->levels_count()) {
        last_error = std::string(call) + ": level beyond the texture";
        return false;
    }
    const texsim::MipLevel& m = t.chain->levels[l.level];
    for (int k = 0; k < 4; ++k) {
        const int i = l.i[std::size_t(k & 1)], j = l.j[std::size_t(k >> 1)];
        const bool border = (l.border_mask >> k & 1) != 0;
        if (i < -1 || i >= m.width || j < -1 || j >= m.height || border != (i < 0 || j < 0)) {
            last_error = std::string(call) + ": texel (" + std::to_string(i) + ", " +
                         std::to_string(j) + ") outside its level or its border bit wrong";
            return false;
        }
        // The fetch reads at the address: a texel's word inside the image, or a compressed
        // texel's block inside its level's blocks.
        if (border) continue;
        const std::uint32_t a = l.addr[std::size_t(k)];
        const texsim::AddressSetup& s = t.image->setup;
        bool inside = a % 4 == 0 && a < s.image_bytes;
        if (s.grid) {
            const std::uint32_t bytes = std::uint32_t(texsim::block_bytes(s.grid->format));
            const std::uint32_t at = a - s.block_base[l.level];
            inside = a >= s.block_base[l.level] && at % bytes == 0 && at + bytes <= m.blocks.size();
        }
        if (!inside) {
            last_error = std::string(call) + ": texel address " + std::to_string(a) +
                         " outside the texture's image";
            return false;
        }
    }
    return true;
}

} // namespace

extern "C" {

int texsim_api_version(void) {
    return TEXSIM_API_VERSION;
}

const char* texsim_last_error(void) {
    return last_error.c_str();
}

texsim_status texsim_model_create(const char* scene_path, const char* config_path,
                                  texsim_model** out) {
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_model_create: null out");
    *out = nullptr;
    if (!scene_path) return fail(TEXSIM_BAD_ARGUMENT, "texsim_model_create: null scene path");
    return guarded([&] {
        texsim::Scene s = texsim::load_scene(scene_path);
        if (config_path) s.hardware = texsim::load_config_file(config_path);
        *out = new texsim_model(s);
        return TEXSIM_OK;
    });
}

void texsim_model_destroy(texsim_model* model) {
    delete model;
}

texsim_status texsim_knob(const texsim_model* model, const char* name, int64_t* out) {
    if (!model || !name || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_knob: null argument");
    const texsim::KnobInfo* k = texsim::find_knob(name);
    if (!k) return fail(TEXSIM_BAD_ARGUMENT, std::string("texsim_knob: no knob ") + name);
    *out = model->pipeline.scene().hardware.*(k->member);
    return TEXSIM_OK;
}

texsim_status texsim_scene(const texsim_model* model, texsim_scene_info* out) {
    if (!model || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_scene: null argument");
    const texsim::Scene& s = model->pipeline.scene();
    *out = {s.camera.width, s.camera.height, int32_t(s.objects.size())};
    return TEXSIM_OK;
}

texsim_status texsim_object(const texsim_model* model, int32_t object, texsim_object_info* out) {
    if (!model || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_object: null argument");
    const auto& planes = model->pipeline.planes();
    if (object < 0 || std::size_t(object) >= planes.size())
        return fail(TEXSIM_BAD_ARGUMENT,
                    "texsim_object: the scene has no object " + std::to_string(object));
    const texsim::PlaneSetup& p = planes[std::size_t(object)];
    out->plane = !p.free_form;
    out->textured = p.texture.has_value();
    out->contour = p.shape.has_value() && model->pipeline.has_contour();
    return TEXSIM_OK;
}

texsim_status texsim_numerators_at(const texsim_model* model, int32_t object,
                                   texsim_binding binding, int32_t x, int32_t y,
                                   texsim_numerators* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_numerators_at: null out");
    const texsim::PerspectiveNumerators n = texsim::PerspectiveUnit::evaluate(t->persp, x, y);
    *out = {n.n[0], n.n[1], n.n[2]};
    return TEXSIM_OK;
}

texsim_status texsim_perspective(const texsim_model* model, int32_t object, texsim_binding binding,
                                 const texsim_numerators* in, texsim_perspective_out* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!in || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_perspective: null argument");
    const texsim::PerspectiveOut p = model->persp.divide(t->persp, {{in->n_u, in->n_v, in->n_w}});
    *out = {int32_t(p.u.raw()),      int32_t(p.v.raw()),
            int64_t(p.w_mant.raw()), p.w_exp,
            int64_t(p.recip.raw()),  p.flags};
    return TEXSIM_OK;
}

texsim_status texsim_perspective_setup(const texsim_model* model, int32_t object,
                                       texsim_binding binding, texsim_perspective_plane* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_perspective_setup: null out");
    for (int r = 0; r < 3; ++r) {
        out->a[r] = t->persp.a[std::size_t(r)];
        out->b[r] = t->persp.b[std::size_t(r)];
        out->c[r] = t->persp.c[std::size_t(r)];
        out->exp[r] = t->persp.exp[std::size_t(r)];
    }
    out->scale_exp = t->persp.scale_exp;
    return TEXSIM_OK;
}

texsim_status texsim_perspective_seeds(const texsim_model* model, uint64_t* out, int32_t capacity,
                                       int32_t* count) {
    if (!model) return fail(TEXSIM_BAD_ARGUMENT, "texsim_perspective_seeds: null argument");
    return copy_table("texsim_perspective_seeds", model->persp.seed_table(), out, capacity, count);
}

texsim_status texsim_lod(const texsim_model* model, int32_t object, texsim_binding binding,
                         int64_t w_mant_raw, int32_t w_exp, int32_t x, int32_t y,
                         texsim_lod_out* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_lod: null out");
    if (w_mant_raw < 0 || w_mant_raw > int64_t(texsim::WMantissa::raw_max))
        return fail(TEXSIM_BAD_ARGUMENT,
                    "texsim_lod: w_mant_raw " + std::to_string(w_mant_raw) + " is not u0.40");
    const texsim::LodOut l =
        model->lod.compute(t->lod, {texsim::WMantissa::from_raw(w_mant_raw), w_exp, x, y});
    *out = {int32_t(l.lambda.raw()), l.fine, l.coarse, uint16_t(l.gamma.raw()), l.flags};
    return TEXSIM_OK;
}

texsim_status texsim_lod_setup(const texsim_model* model, int32_t object, texsim_binding binding,
                               texsim_lod_constants* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_lod_setup: null out");
    const texsim::LodSetup& s = t->lod;
    *out = {int32_t(s.k_plane.raw()),
            int32_t(s.bias.raw()),
            int32_t(s.min_lod.raw()),
            int32_t(s.max_lod.raw()),
            uint64_t(s.inv_focal2.raw()),
            uint64_t(s.inv_focal2_x.raw()),
            s.width,
            s.height,
            uint8_t(s.filter == texsim::Filter::Trilinear),
            uint8_t(s.levels)};
    return TEXSIM_OK;
}

texsim_status texsim_lod_log2_table(const texsim_model* model, uint64_t* out, int32_t capacity,
                                    int32_t* count) {
    if (!model) return fail(TEXSIM_BAD_ARGUMENT, "texsim_lod_log2_table: null argument");
    return copy_table("texsim_lod_log2_table", model->lod.log2_table(), out, capacity, count);
}

texsim_status texsim_address(const texsim_model* model, int32_t object, texsim_binding binding,
                             int32_t u_raw, int32_t v_raw, const texsim_lod_out* lod,
                             texsim_address_out* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!lod || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_address: null argument");
    const int levels = int(t->address.level_size.size());
    if (lod->fine >= levels || lod->coarse >= levels)
        return fail(TEXSIM_BAD_ARGUMENT, "texsim_address: level beyond the texture's " +
                                             std::to_string(levels) + " levels");
    texsim::LodOut l;
    l.lambda = texsim::Lambda::from_raw(lod->lambda_raw);
    l.fine = lod->fine;
    l.coarse = lod->coarse;
    l.gamma = texsim::LodWeight::from_raw(lod->gamma_raw);
    l.flags = lod->flags;
    const texsim::AddressOut a = model->address.compute(
        t->address, texsim::TexCoord::from_raw(u_raw), texsim::TexCoord::from_raw(v_raw), l);
    to_c(a.fine, out->fine);
    to_c(a.coarse, out->coarse);
    out->two_levels = a.two_levels;
    return TEXSIM_OK;
}

texsim_status texsim_address_setup(const texsim_model* model, int32_t object,
                                   texsim_binding binding, texsim_address_constants* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_address_setup: null out");
    const texsim::AddressSetup& s = t->address;
    const texsim::FootprintConstants c = model->address.constants(s);
    *out = texsim_address_constants{};
    out->width = c.width;
    out->height = c.height;
    out->wrap_s = uint8_t(c.wrap_s);
    out->wrap_t = uint8_t(c.wrap_t);
    out->masked_s = c.masked_s;
    out->masked_t = c.masked_t;
    out->filter = uint8_t(s.filter);
    out->levels = uint8_t(c.last_level + 1);
    out->layout = uint8_t(c.layout);
    out->compressed = s.grid.has_value();
    static_assert(TEXSIM_MAX_LEVELS == 15, "a chain has at most 15 levels (texsim/texture.hpp)");
    for (std::size_t r = 0; r < s.region_base.size() && r < TEXSIM_MAX_LEVELS; ++r) {
        out->region_base[r] = uint32_t(s.region_base[r]);
        out->row_pitch[r] = uint32_t(s.row_pitch[r]);
    }
    if (s.grid) {
        out->block_bytes = uint8_t(texsim::block_bytes(s.grid->format));
        out->grid_du = uint8_t(s.grid->du);
        out->grid_dv = uint8_t(s.grid->dv);
        for (std::size_t l = 0; l < s.block_base.size() && l < TEXSIM_MAX_LEVELS; ++l)
            out->block_base[l] = s.block_base[l];
    }
    return TEXSIM_OK;
}

texsim_status texsim_filter(const texsim_model* model, int32_t object, texsim_binding binding,
                            const texsim_address_out* address, uint16_t gamma_raw,
                            texsim_filter_out* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!address || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_filter: null argument");
    texsim::AddressOut a;
    from_c(address->fine, a.fine);
    from_c(address->coarse, a.coarse);
    a.two_levels = address->two_levels != 0;
    // The texels the address names must be inside their levels (−1 for the border).
    for (const texsim::LevelAddress* l : {&a.fine, &a.coarse}) {
        if (!level_in_texture(*t, *l, "texsim_filter")) return TEXSIM_BAD_ARGUMENT;
        if (l == &a.coarse && !a.two_levels) break;
    }
    to_c(t->filter(model->trilinear, *t->image, t->binding.border, a,
                   texsim::LodWeight::from_raw(gamma_raw)),
         *out);
    return TEXSIM_OK;
}

texsim_status texsim_trilinear(const texsim_model* model, const texsim_trilinear_in* in,
                               texsim_filter_out* out) {
    if (!model || !in || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_trilinear: null argument");
    using W = texsim::BlendWeight;
    for (uint16_t w :
         {in->f_alpha_raw, in->f_beta_raw, in->c_alpha_raw, in->c_beta_raw, in->gamma_raw})
        if (w > W::raw_max)
            return fail(TEXSIM_BAD_ARGUMENT,
                        "texsim_trilinear: weight " + std::to_string(w) + " is not u0.8");
    to_c(model->trilinear.trilinear({quad(in->fine), quad(in->coarse), W::from_raw(in->f_alpha_raw),
                                     W::from_raw(in->f_beta_raw), W::from_raw(in->c_alpha_raw),
                                     W::from_raw(in->c_beta_raw), W::from_raw(in->gamma_raw)}),
         *out);
    return TEXSIM_OK;
}

texsim_status texsim_filter_setup(const texsim_model* model, int32_t object, texsim_binding binding,
                                  texsim_filter_constants* out) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_filter_setup: null out");
    switch (t->binding.filter) {
    case texsim::Filter::Nearest:
        out->filter = TEXSIM_NEAREST;
        break;
    case texsim::Filter::Bilinear:
        out->filter = TEXSIM_BILINEAR;
        break;
    case texsim::Filter::Trilinear:
        out->filter = TEXSIM_TRILINEAR;
        break;
    }
    for (int c = 0; c < 4; ++c) out->border[c] = t->binding.border[std::size_t(c)];
    return TEXSIM_OK;
}

texsim_status texsim_fetch(const texsim_model* model, int32_t object, texsim_binding binding,
                           const texsim_level_address* level, uint8_t out[4][4]) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return TEXSIM_BAD_ARGUMENT;
    if (!level || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_fetch: null argument");
    texsim::LevelAddress l;
    from_c(*level, l);
    if (!level_in_texture(*t, l, "texsim_fetch")) return TEXSIM_BAD_ARGUMENT;
    const texsim::Quad q = texsim::fetch_quad(*t->image, l, t->binding.border);
    for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 4; ++c) out[k][c] = q[std::size_t(k)][std::size_t(c)];
    return TEXSIM_OK;
}

namespace {

// The binding's uncompressed image (texsim_texture_words*), or null with the message set.
const texsim::TextureImage* words_image(const texsim_model* model, int32_t object,
                                        texsim_binding binding, const char* call) {
    const texsim::BoundTexture* t = binding_of(model, object, binding);
    if (!t) return nullptr;
    if (t->image->setup.grid) {
        last_error = std::string(call) + ": object " + std::to_string(object) + " binding " +
                     std::to_string(int(binding)) +
                     ": a block-compressed texture, whose memory is its blocks, not texel words";
        return nullptr;
    }
    return t->image;
}

} // namespace

texsim_status texsim_texture_words_count(const texsim_model* model, int32_t object,
                                         texsim_binding binding, uint32_t* count) {
    const texsim::TextureImage* m =
        words_image(model, object, binding, "texsim_texture_words_count");
    if (!m) return TEXSIM_BAD_ARGUMENT;
    if (!count) return fail(TEXSIM_BAD_ARGUMENT, "texsim_texture_words_count: null count");
    *count = uint32_t(m->words.size());
    return TEXSIM_OK;
}

texsim_status texsim_texture_words(const texsim_model* model, int32_t object,
                                   texsim_binding binding, uint32_t first, uint32_t count,
                                   uint32_t* out) {
    const texsim::TextureImage* m = words_image(model, object, binding, "texsim_texture_words");
    if (!m) return TEXSIM_BAD_ARGUMENT;
    if (!out && count != 0) return fail(TEXSIM_BAD_ARGUMENT, "texsim_texture_words: null out");
    const std::uint64_t end = std::uint64_t(first) + count;
    if (end > m->words.size())
        return fail(TEXSIM_BAD_ARGUMENT, "texsim_texture_words: words " + std::to_string(first) +
                                             " ... " + std::to_string(end) +
                                             " reach past the image's " +
                                             std::to_string(m->words.size()));
    for (uint32_t k = 0; k < count; ++k) out[k] = m->words[std::size_t(first) + k];
    return TEXSIM_OK;
}

texsim_status texsim_pixel(const texsim_model* model, int32_t x, int32_t y, texsim_pixel_out* out) {
    if (!model || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_pixel: null argument");
    const texsim::Scene& s = model->pipeline.scene();
    if (x < 0 || y < 0 || x >= s.camera.width || y >= s.camera.height)
        return fail(TEXSIM_BAD_ARGUMENT, "texsim_pixel: (" + std::to_string(x) + ", " +
                                             std::to_string(y) + ") is outside the frame");
    return guarded([&] {
        const texsim::PixelResult px =
            model->pipeline.evaluate(x, y, model->pipeline.start_row(x, y));
        out->object = px.object;
        for (int k = 0; k < 4; ++k) out->rgba[k] = px.color[std::size_t(k)];
        return TEXSIM_OK;
    });
}

namespace {

int packed(const uint8_t rgba[4]) {
    return int(uint32_t(rgba[0]) | uint32_t(rgba[1]) << 8 | uint32_t(rgba[2]) << 16 |
               uint32_t(rgba[3]) << 24);
}

} // namespace

void* texsim_dpi_create(const char* scene_path, const char* config_path) {
    texsim_model* m = nullptr;
    texsim_model_create(scene_path, config_path && *config_path ? config_path : nullptr, &m);
    return m;
}

void texsim_dpi_destroy(void* model) {
    texsim_model_destroy(static_cast<texsim_model*>(model));
}

const char* texsim_dpi_last_error(void) {
    return texsim_last_error();
}

int texsim_dpi_frame(void* model, int* width, int* height) {
    if (!width || !height) return fail(TEXSIM_BAD_ARGUMENT, "texsim_dpi_frame: null argument");
    texsim_scene_info info{};
    const texsim_status s = texsim_scene(static_cast<const texsim_model*>(model), &info);
    *width = info.width;
    *height = info.height;
    return s;
}

int texsim_dpi_object(void* model, int object, int* plane, int* textured, int* contour) {
    if (!plane || !textured || !contour)
        return fail(TEXSIM_BAD_ARGUMENT, "texsim_dpi_object: null argument");
    texsim_object_info info{};
    const texsim_status s = texsim_object(static_cast<const texsim_model*>(model), object, &info);
    *plane = info.plane;
    *textured = info.textured;
    *contour = info.contour;
    return s;
}

int texsim_dpi_pixel(void* model, int x, int y, int* object, int* rgba) {
    if (!object || !rgba) return fail(TEXSIM_BAD_ARGUMENT, "texsim_dpi_pixel: null argument");
    texsim_pixel_out px{};
    const texsim_status s = texsim_pixel(static_cast<const texsim_model*>(model), x, y, &px);
    *object = px.object;
    *rgba = packed(px.rgba);
    return s;
}

int texsim_dpi_texture_stages(void* model, int object, int x, int y, int* rgba) {
    if (!rgba) return fail(TEXSIM_BAD_ARGUMENT, "texsim_dpi_texture_stages: null argument");
    const auto* m = static_cast<const texsim_model*>(model);
    const texsim_binding b = TEXSIM_TEXTURE;
    texsim_numerators n;
    texsim_perspective_out p;
    texsim_lod_out l;
    texsim_address_out a;
    texsim_filter_out f{};
    texsim_status s = texsim_numerators_at(m, object, b, x, y, &n);
    if (s == TEXSIM_OK) s = texsim_perspective(m, object, b, &n, &p);
    if (s == TEXSIM_OK) s = texsim_lod(m, object, b, p.w_mant_raw, p.w_exp, x, y, &l);
    if (s == TEXSIM_OK) s = texsim_address(m, object, b, p.u_raw, p.v_raw, &l, &a);
    if (s == TEXSIM_OK) s = texsim_filter(m, object, b, &a, l.gamma_raw, &f);
    *rgba = packed(f.rgba);
    return s;
}

// --- Contour (API version 6) -------------------------------------------------------------------

texsim_status texsim_contour(const texsim_model* model, uint16_t t_raw, int32_t lambda_raw,
                             const uint8_t inside[4], const uint8_t outside[4],
                             texsim_contour_out* out) {
    if (!model || !inside || !outside || !out)
        return fail(TEXSIM_BAD_ARGUMENT, "texsim_contour: null argument");
    using texsim::Lambda;
    if (!lambda_in_range(lambda_raw, "texsim_contour", "lambda_raw")) return TEXSIM_BAD_ARGUMENT;
    texsim::Rgba8 in, outer;
    for (std::size_t c = 0; c < 4; ++c) {
        in[c] = inside[c];
        outer[c] = outside[c];
    }
    const texsim::ContourOut o = model->contour.compute(texsim::Blend::from_raw(t_raw),
                                                        Lambda::from_raw(lambda_raw), in, outer);
    out->t_raw = int32_t(o.t.raw());
    out->t8 = o.t8;
    for (std::size_t c = 0; c < 4; ++c) out->rgba[c] = o.color[c];
    out->lambda_raw = int32_t(o.lambda.raw());
    out->delta_raw = int32_t(o.delta.raw());
    out->shift = o.shift;
    out->gamma_raw = uint16_t(o.gamma.raw());
    out->magnified = o.magnified;
    return TEXSIM_OK;
}

texsim_status texsim_contour_lambda(const texsim_model* model, int32_t lod_lambda_raw,
                                    int32_t* out) {
    if (!model || !out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_contour_lambda: null argument");
    using texsim::Lambda;
    if (!lambda_in_range(lod_lambda_raw, "texsim_contour_lambda", "lod_lambda_raw"))
        return TEXSIM_BAD_ARGUMENT;
    *out = int32_t(model->pipeline.log2_ps(Lambda::from_raw(lod_lambda_raw)).raw());
    return TEXSIM_OK;
}

texsim_status texsim_contour_setup(const texsim_model* model, int32_t object,
                                   texsim_contour_constants* out) {
    if (!binding_of(model, object, TEXSIM_SHAPE)) return TEXSIM_BAD_ARGUMENT;
    if (!out) return fail(TEXSIM_BAD_ARGUMENT, "texsim_contour_setup: null out");
    const texsim::ContourBinding& cb =
        *model->pipeline.scene().objects[std::size_t(object)].contour;
    *out = texsim_contour_constants{};
    out->inside_textured = cb.inside.texture.has_value();
    out->outside_textured = cb.outside.texture.has_value();
    for (std::size_t c = 0; c < 4; ++c) {
        out->inside[c] = cb.inside.color[c];
        out->outside[c] = cb.outside.color[c];
    }
    return TEXSIM_OK;
}

texsim_status texsim_contour_gamma_table(const texsim_model* model, uint64_t* out, int32_t capacity,
                                         int32_t* count) {
    if (!model) return fail(TEXSIM_BAD_ARGUMENT, "texsim_contour_gamma_table: null argument");
    return copy_table("texsim_contour_gamma_table", model->contour.gamma_table(), out, capacity,
                      count);
}

} // extern "C"
