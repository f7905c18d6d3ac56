// The pipeline's free-form path (SPEC §4.6), composed once when a scene has free forms:
//   primary ray (the planar path's pixel centre, view.hpp) → Embree hit (sim/geometry,
//   testbench) → quantise_object_coord → VolumeMappingUnit::map → SurfaceLodUnit → address →
//   texel fetch → trilinear.
// The hit competes with the visible plane by depth: the plane's exact ray parameter in double.
// With goldens, each stage keeps its stage-local golden (same quantised inputs) and the
// end-to-end golden (the exact hit through the golden chain) in the PixelResult.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "geometry/geometry.hpp"
#include "texsim/chain.hpp" // mapped_to_texel
#include "texsim/surface_lod.hpp"
#include "texsim/volume.hpp"
#include "unit/pipeline.hpp"

namespace texsim {

// A free form's texture binding, resolved when the pipeline is built.
struct FreeformBinding {
    const MipChain* chain = nullptr;
    const TextureImage* image = nullptr; // the chain's, in address.layout
    TextureBinding binding;
    AddressSetup address;
    SurfaceLodSetup lod;
    FilterFn filter = nullptr; // from binding.filter, as the planes' (pipeline.hpp)
    LocalFilterFn local_filter = nullptr;
};

struct FreeformSetup {
    int object = -1; // index into Scene::objects
    ObjectTransform transform;
    std::optional<FreeformBinding> texture;
    // Its 2D chain (texsim/chain.hpp): links read at the same mapped (U, V), in order.
    std::vector<FreeformBinding> chain;
    std::array<ChainLink, kMaxChainLinks> links{};
    Rgba8 color{};
};

class FreeformPath {
public:
    // `images[k]` is `chains[k]`'s image; both must outlive the path.
    FreeformPath(const Scene& scene, const View& view, const std::vector<MipChain>& chains,
                 const std::vector<TextureImage>& images);

    // If a free form is nearer than the plane px.object (−1: none) at pixel (x, y), fills px
    // with it and returns true; else leaves px alone. Without `goldens` only the bit-exact
    // fields are written (the golden ones stay 0, the volume path's aside).
    bool evaluate(int x, int y, PixelResult& px, bool goldens) const;
    // The pixel's primary ray and its nearest free-form hit.
    Ray primary_ray(int x, int y) const;
    Hit trace(int x, int y) const { return geometry_.intersect(primary_ray(x, y)); }
    // The setup of scene object `object` (a free form), or null.
    const FreeformSetup* setup(int object) const;
    bool any_texture() const;
    // The volume features (materials, chains, ray-marched boxes), or null when none is used.
    const VolumePath* volume() const { return volume_.get(); }

private:
    void shade(const Hit& h, int x, int y, PixelResult& px, bool goldens) const;
    // A lookup of binding b at the hit's mapped coordinates (moved by `moved`, which then sets
    // px.moved_u, px.moved_v), with its curved-surface LOD's outputs `lod`.
    void look_up(const FreeformBinding& b, const FreeformResult& r, const LodOut& lod,
                 const ChainOffset* moved, SampleResult& s, PixelResult& px) const;
    // The goldens of a textured free form's lookup s (and of r's mapping LOD study), its exact
    // coordinates moved by `moved_e2e` texels (a chain's).
    void add_goldens(const FreeformBinding& b, const FreeformSetup& f, const Object& ob,
                     const Hit& h, FreeformResult& r, SampleResult& s, const PixelResult& px,
                     const std::array<double, 2>& moved_e2e) const;

    const Scene& scene_;
    const View& view_;
    Geometry geometry_;
    std::vector<FreeformSetup> objects_;
    std::vector<int> slot_; // scene object → index into objects_, −1 for planes
    VolumeMappingUnit mapping_;
    SurfaceLodUnit lod_;
    AddressUnit address_;
    TrilinearUnit trilinear_;
    std::unique_ptr<VolumePath> volume_;
};

} // namespace texsim
