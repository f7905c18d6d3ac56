#include "unit/freeform.hpp"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include "unit/golden_lookup.hpp"

namespace texsim {

namespace {

// The golden lookup of one level (golden_lookup.hpp) for this path's bindings.
std::array<double, 4> golden_level(const FreeformBinding& t, double u, double v, int level) {
    return texsim::golden_level(t.address, *t.chain, t.binding, u, v, level);
}

} // namespace

FreeformPath::FreeformPath(const Scene& scene, const View& view,
                           const std::vector<MipChain>& chains,
                           const std::vector<TextureImage>& images)
    : scene_(scene), view_(view), geometry_(scene), mapping_(scene.hardware), lod_(scene.hardware),
      address_(scene.hardware), trilinear_(scene.hardware) {
    slot_.assign(scene.objects.size(), -1);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const Object& o = scene.objects[i];
        if (!is_free_form(o.kind)) continue;
        FreeformSetup f;
        f.object = int(i);
        f.transform = object_transform(o.placement);
        f.color = o.color;
        const auto bind = [&](const TextureBinding& binding) {
            FreeformBinding b;
            b.chain = &chains[binding.texture];
            b.image = &images[binding.texture];
            b.binding = binding;
            const int levels = scene.effects.mipmap ? b.chain->levels_count() : 1;
            const MipLevel& l0 = b.chain->levels[0];
            b.address =
                make_address_setup(*b.chain, b.binding, Layout(scene.hardware.address_layout));
            b.lod = make_surface_lod_setup(view, o, l0.width, l0.height, levels, b.binding,
                                           scene.hardware);
            b.filter = filter_function(b.binding.filter);
            b.local_filter = local_filter_function(b.binding.filter);
            return b;
        };
        if (o.texture) f.texture = bind(*o.texture);
        for (std::size_t k = 0; k < o.texture_chain.size(); ++k) {
            f.chain.push_back(bind(o.texture_chain[k].texture));
            f.links[k] = o.texture_chain[k].link;
        }
        slot_[i] = int(objects_.size());
        objects_.push_back(std::move(f));
    }
    volume_ = std::make_unique<VolumePath>(scene); // volume features (volume_path.hpp)
    if (volume_->empty()) volume_.reset();
}

const FreeformSetup* FreeformPath::setup(int object) const {
    if (object < 0 || std::size_t(object) >= slot_.size() || slot_[std::size_t(object)] < 0)
        return nullptr;
    return &objects_[std::size_t(slot_[std::size_t(object)])];
}

bool FreeformPath::any_texture() const {
    for (const FreeformSetup& f : objects_)
        if (f.texture) return true;
    return false;
}

Ray FreeformPath::primary_ray(int x, int y) const {
    Ray r;
    r.origin = view_.eye;
    r.dir = view_.ray(x, y);
    return r;
}

bool FreeformPath::evaluate(int x, int y, PixelResult& px, bool goldens) const {
    const Ray ray = primary_ray(x, y);
    const Hit h = geometry_.intersect(ray);
    if (h.object < 0) return false;
    if (px.object >= 0) {
        // The visible plane's depth: its exact ray parameter, in double.
        const Object& pl = scene_.objects[std::size_t(px.object)];
        const glm::dvec3 n = glm::cross(pl.u_axis, pl.v_axis);
        const double den = glm::dot(n, ray.dir);
        const double tp = den != 0 ? glm::dot(n, pl.origin - ray.origin) / den : -1.0;
        if (tp > 0 && tp <= h.t) return false;
    }
    shade(h, x, y, px, goldens);
    return true;
}

void FreeformPath::shade(const Hit& h, int x, int y, PixelResult& px, bool goldens) const {
    const FreeformSetup& f = objects_[std::size_t(slot_[std::size_t(h.object)])];
    const Object& ob = scene_.objects[std::size_t(h.object)];
    px.object = h.object;
    px.color = f.color;
    px.color_e2e = to_double(f.color);

    // The ray unit's outputs.
    FreeformResult r;
    r.t = h.t;
    r.object_point = h.object_point;
    const glm::dvec3 dir = view_.ray(x, y);
    const glm::dvec3& p = h.object_point;
    const int cf = mapping_.coord_frac_bits();
    r.hit.coord = {quantise_object_coord(p.x, cf), quantise_object_coord(p.y, cf),
                   quantise_object_coord(p.z, cf)};
    const double dist = h.t * glm::length(dir);
    const double plane_dist = std::fabs(glm::dot(h.normal_world, h.world - view_.eye));
    r.hit.dist2 = quantise_distance(dist * dist);
    r.hit.plane_dist = quantise_distance(plane_dist);

    const MappingIn& q = r.hit.coord;
    r.map = mapping_.map(ob.mapping, q);
    if (goldens) {
        r.map_local = mapping_golden(ob.mapping, q.x.to_double(), q.y.to_double(), q.z.to_double());
        r.map_e2e = mapping_golden(ob.mapping, p.x, p.y, p.z);
    }

    if (f.texture) {
        const FreeformBinding& b = *f.texture;
        // A chain's links first, each a lookup at the same (U, V) in its own texels.
        const bool chained = !f.chain.empty();
        if (chained) {
            px.chain_count = int(f.chain.size());
            for (std::size_t k = 0; k < f.chain.size(); ++k) {
                px.chain[k] = {}; // no perspective stage; nothing left from another pixel
                SampleResult& ls = px.chain[k].sample;
                look_up(f.chain[k], r, lod_.compute(f.chain[k].lod, r.hit).lod, nullptr, ls, px);
                if (goldens) {
                    FreeformResult scratch = r; // the study fields are the texture's
                    add_goldens(f.chain[k], f, ob, h, scratch, ls, px, {0, 0});
                }
            }
            const MipLevel& l0 = b.chain->levels[0];
            set_chain_offsets(f.links.data(), l0.width, l0.height, goldens, px);
        }
        SampleResult& s = px.texture.emplace();
        r.lod = lod_.compute(b.lod, r.hit);
        look_up(b, r, r.lod.lod, chained ? &px.offset : nullptr, s, px);
        px.color = s.tri.color;
        if (goldens) {
            add_goldens(b, f, ob, h, r, s, px, px.offset_e2e);
            px.color_e2e = s.color_e2e;
        }
    }
    px.freeform = r;
    if (volume_ && volume_->handles(h.object)) { // chains, Phong, ray march (volume_path.hpp)
        px.volume = volume_->evaluate(primary_ray(x, y), h, geometry_,
                                      VolumePath::Base{px.color, px.color_e2e});
        px.color = px.volume->color;
        px.color_e2e = px.volume->color_e2e;
    }
}

void FreeformPath::look_up(const FreeformBinding& b, const FreeformResult& r, const LodOut& lod,
                           const ChainOffset* moved, SampleResult& s, PixelResult& px) const {
    const MipLevel& l0 = b.chain->levels[0];
    s.lod = lod;
    TexCoord u = mapped_to_texel(r.map.u, l0.width);
    TexCoord v = mapped_to_texel(r.map.v, l0.height);
    if (moved) {
        u = px.moved_u = offset_coord(u, moved->du);
        v = px.moved_v = offset_coord(v, moved->dv);
    }
    s.addr = address_.compute(b.address, u, v, s.lod);
    s.tri = b.filter(trilinear_, *b.image, b.binding.border, s.addr, s.lod.gamma);
}

void FreeformPath::add_goldens(const FreeformBinding& b, const FreeformSetup& f, const Object& ob,
                               const Hit& h, FreeformResult& r, SampleResult& s,
                               const PixelResult& px,
                               const std::array<double, 2>& moved_e2e) const {
    const MipLevel& l0 = b.chain->levels[0];
    const MappingIn& q = r.hit.coord;
    const glm::dvec3 dir = view_.ray(px.x, px.y);
    const glm::dvec3& p = h.object_point;
    const double dist = h.t * glm::length(dir);
    const double plane_dist = std::fabs(glm::dot(h.normal_world, h.world - view_.eye));
    s.lambda_local =
        surface_lod_formula(b.lod, q.x.to_double(), q.y.to_double(), q.z.to_double(),
                            r.hit.dist2.to_double(), r.hit.plane_dist.to_double(), false)
            .select.lambda;
    s.color_local = b.local_filter(*b.image, b.binding.border, s.addr, s.lod.gamma);

    // End to end: the exact hit → exact mapping → the LOD formula on exact values → double
    // address and blend.
    const SurfaceLodGolden g =
        surface_lod_formula(b.lod, p.x, p.y, p.z, dist * dist, plane_dist, true);
    s.lambda_e2e = g.select.lambda;
    r.lambda_paper = g.log2_footprint + std::max(g.log2_su, g.log2_sv);
    // Ray differentials on the tangent plane: ∂P/∂x = t·(r_x − (n·r_x)/(n·r)·r), with
    // r_x = a·right and r_y = −up (the pixel grid's steps, a = camera.pixel_aspect), then into
    // object space.
    const glm::dvec3& n = h.normal_world;
    const double nr = glm::dot(n, dir);
    if (nr != 0) {
        const glm::dvec3 rx = view_.pixel_aspect * view_.right, ry = -view_.up;
        const glm::dvec3 dx = h.t * (rx - (glm::dot(n, rx) / nr) * dir);
        const glm::dvec3 dy = h.t * (ry - (glm::dot(n, ry) / nr) * dir);
        const glm::dmat3 to_object(f.transform.to_object);
        r.lambda_ellipse = surface_lod_ellipse(ob.mapping, p, to_object * dx, to_object * dy,
                                               l0.width, l0.height, scene_.hardware);
    } else {
        r.lambda_ellipse = std::numeric_limits<double>::infinity();
    }
    r.last_level = b.lod.select.levels - 1;
    s.study = {r.lambda_paper, r.lambda_paper, r.lambda_ellipse};
    const double ue = r.map_e2e.u * l0.width + moved_e2e[0];
    const double ve = r.map_e2e.v * l0.height + moved_e2e[1];
    s.color_e2e = golden_level(b, ue, ve, g.select.fine);
    if (g.select.coarse != g.select.fine && g.select.gamma > 0) {
        const auto c = golden_level(b, ue, ve, g.select.coarse);
        for (int k = 0; k < 4; ++k) s.color_e2e[k] += g.select.gamma * (c[k] - s.color_e2e[k]);
    }
}

} // namespace texsim
