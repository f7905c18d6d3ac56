#include "timing/texture_memory.hpp"

#include <algorithm>

#include "unit/freeform.hpp"

#include "texsim/address.hpp"

namespace texsim::timing {

namespace {
constexpr std::uint64_t kTextureAlign = 4096;
std::uint64_t align_up(std::uint64_t v) {
    return (v + kTextureAlign - 1) / kTextureAlign * kTextureAlign;
}
} // namespace

TextureMemory::TextureMemory(const Pipeline& p, int line_bytes)
    : pipeline_(p), line_bytes_(line_bytes) {
    std::uint64_t next = 0;
    for (const TextureImage& image : p.images()) {
        TextureRange r;
        r.base = next;
        std::uint64_t bytes = image.setup.image_bytes;
        if (image.setup.grid) {
            // Compressed blocks in the DDS's order whatever the layout of the others.
            bytes = image.setup.block_bytes_total;
            r.compressed = image.setup;
        }
        next = align_up(next + bytes);
        textures_.push_back(std::move(r));
    }
    total_bytes_ = next;
}

template <class Level>
void TextureMemory::add_level(std::size_t texture, const Level& a, PixelWork& w) const {
    const TextureRange& r = textures_[texture];
    for (std::size_t k = 0; k < 4; ++k) {
        const std::int32_t ti = a.i[k & 1], tj = a.j[k >> 1];
        if (ti < 0 || tj < 0) continue; // the border colour: no texel fetched
        // A compressed texel's block (the unit's addr; the fast path's is of the decoded image).
        const std::uint64_t addr =
            r.base +
            (r.compressed ? compressed_block_offset(*r.compressed, a.level, ti, tj) : a.addr[k]);
        w.lines.add_distinct(addr / std::uint64_t(line_bytes_));
    }
}

// One lookup: its fine level, and the coarse one when blended. `Level` is the units'
// LevelAddress or the fast path's FastFootprint (both give level, i, j, addr).
template <class Level>
void TextureMemory::add_lookup(const MipChain* chain, const Level& fine, const Level& coarse,
                               bool two_levels, PixelWork& w) const {
    const std::size_t texture = std::size_t(chain - pipeline_.textures().data());
    add_level(texture, fine, w);
    w.filter_passes += 1;
    if (two_levels) {
        add_level(texture, coarse, w);
        w.filter_passes += 1;
    }
}

void TextureMemory::add_lookup(const MipChain* chain, const SampleResult& s, PixelWork& w) const {
    add_lookup(chain, s.addr.fine, s.addr.coarse, s.addr.two_levels, w);
}

void TextureMemory::describe(const PixelLookups& px, PixelWork& w) const {
    w.clear();
    for (int k = 0; k < px.count; ++k) {
        const FastSample& s = px.sample[std::size_t(k)];
        add_lookup(px.chain[std::size_t(k)], s.fine, s.coarse, s.two_levels, w);
        if (k == 0) w.level = s.fine.level;
    }
}

void TextureMemory::describe(const PixelResult& px, PixelWork& w) const {
    w.clear();
    if (px.object < 0) return;
    if (px.freeform) {
        // A free form's lookup (unit/freeform.hpp): the texels of its binding's chain.
        const FreeformSetup* f = pipeline_.freeform()->setup(px.object);
        if (px.texture && f && f->texture) {
            add_lookup(f->texture->chain, *px.texture, w);
            w.level = px.texture->addr.fine.level;
            for (int k = 0; k < px.chain_count; ++k) // its 2D chain's links
                add_lookup(f->chain[std::size_t(k)].chain, px.chain[std::size_t(k)].sample, w);
        }
        // What the free form asks beyond the lookup (docs/timing.md "Free forms"): the
        // mapping unit, the curved-surface LOD, its 3D lookups (two filter passes each; the
        // voxels are not in this memory model) and Phong.
        const Scene& scene = pipeline_.scene();
        const Object& ob = scene.objects[std::size_t(px.object)];
        FreeformWork& ff = w.freeform;
        ff.present = true;
        ff.mapping = ob.mapping;
        ff.surface_lod = px.texture.has_value();
        if (px.volume) {
            ff.volume_lookups = int(px.volume->lookups.size()) +
                                (px.volume->march ? px.volume->march->out.samples : 0);
            if (px.volume->lit && ob.shading.material) {
                ff.phong_lights = int(scene.volume.lights.size());
                ff.shininess = ob.shading.material->shininess;
            }
        }
        w.filter_passes += StageTiming::kPassesPer3dLookup * ff.volume_lookups;
        return;
    }
    const PlaneSetup& plane = pipeline_.planes()[std::size_t(px.object)];
    if (px.texture && plane.texture) {
        add_lookup(plane.texture->chain, *px.texture, w);
        w.level = px.texture->addr.fine.level;
    }
    // Its chain's links (texsim/chain.hpp), after it, as Pipeline::lookups lists them.
    for (int k = 0; k < px.chain_count; ++k)
        add_lookup(plane.chain[std::size_t(k)].chain, px.chain[std::size_t(k)].sample, w);
    if (px.contour && plane.shape) {
        add_lookup(plane.shape->chain, px.contour->shape, w);
        if (!px.texture) w.level = px.contour->shape.addr.fine.level;
        if (px.contour->inside_textured && plane.inside)
            add_lookup(plane.inside->chain, px.contour->inside, w);
        if (px.contour->outside_textured && plane.outside)
            add_lookup(plane.outside->chain, px.contour->outside, w);
    }
}

} // namespace texsim::timing
