// Per-pixel evaluation of solid textures, characteristic chains, Phong shading and ray-marched
// volumes (docs/stage_volume.md, "In the pipeline"). Bit-exact parts: the mappings, the 3D
// texture lookups, the offsets of a chain and the characteristic arithmetic (integers); the
// shading is the testbench's (double, shading.hpp).
#include "unit/volume_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "unit/shading.hpp"

namespace texsim {

namespace {

std::array<double, 4> to_double4(const Rgba8& c) {
    return {double(c[0]), double(c[1]), double(c[2]), double(c[3])};
}

std::array<VolumeWrap, 3> wraps(const VolumeBinding& b) {
    std::array<VolumeWrap, 3> w{};
    for (std::size_t k = 0; k < 3; ++k)
        w[k] = b.repeat[k] ? VolumeWrap::Repeat : VolumeWrap::ClampToEdge;
    return w;
}

std::size_t lookups_of(const VolumeBinding& b) {
    std::size_t n = 1;
    for (const Modulation& m : b.modulate) n += lookups_of(m.texture);
    return n;
}

// A 32-bit integer hash (the finaliser of MurmurHash3): voxel noise, identical everywhere.
std::uint32_t hash32(std::uint32_t h) {
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

// The field a modulation targets, in the bit-exact characteristics or their golden.
template <class C>
auto& characteristic(C& c, ModTarget t) {
    switch (t) {
    case ModTarget::Ambient:
        return c.ambient;
    case ModTarget::Diffuse:
        return c.diffuse;
    case ModTarget::Specular:
        return c.specular;
    default:
        return c.color[3]; // transparency
    }
}

} // namespace

std::uint8_t multiply8(std::uint8_t c, std::uint8_t s) {
    return std::uint8_t((2 * int(c) * int(s) + 255) / 510); // ⌊c·s/255 + 1/2⌋
}

Volume make_volume_texture(const VolumeTextureDesc& d) {
    const int nx = d.size[0], ny = d.size[1], nz = d.size[2];
    switch (d.kind) {
    case VolumeTextureKind::Phantom:
        return make_shepp_logan_3d(nx, ny, nz,
                                   d.densities == PhantomSet::KakSlaney
                                       ? PhantomDensities::KakSlaney
                                       : PhantomDensities::YuYeWang);
    case VolumeTextureKind::VolumeChecker: {
        Volume v(nx, ny, nz);
        // Cell of voxel i along an axis of n voxels: ⌊i·squares/n⌋ (axes of size 1: cell 0).
        const auto cell = [&](int i, int n) { return n > 1 ? i * d.squares / n : 0; };
        for (int z = 0; z < nz; ++z)
            for (int y = 0; y < ny; ++y)
                for (int x = 0; x < nx; ++x)
                    v.at(x, y, z) =
                        d.colors[std::size_t((cell(x, nx) + cell(y, ny) + cell(z, nz)) & 1)];
        return v;
    }
    case VolumeTextureKind::VolumeNoise: {
        Volume v(nx, ny, nz);
        for (int z = 0; z < nz; ++z)
            for (int y = 0; y < ny; ++y)
                for (int x = 0; x < nx; ++x) {
                    std::uint32_t h = hash32(d.seed ^ 0x9e3779b9u);
                    h = hash32(h ^ std::uint32_t(x));
                    h = hash32(h ^ std::uint32_t(y) * 0x632be5abu);
                    h = hash32(h ^ std::uint32_t(z) * 0x85157af5u);
                    const std::uint8_t g = std::uint8_t(h >> 24);
                    v.at(x, y, z) = {g, g, g, g};
                }
        return v;
    }
    case VolumeTextureKind::File:
        return load_volume_file(d.files, d.slices, d.where);
    }
    throw std::logic_error("unknown volume texture kind");
}

int march_steps(const Volume& v, const std::array<MappedCoord, 3>& entry,
                const std::array<MappedCoord, 3>& exit, int samples_per_voxel) {
    std::int64_t longest = 0; // in 2^−24 voxels·samples: < 2^28 · 2^9 · 2^4
    for (int k = 0; k < 3; ++k) {
        const int n = v.size(k);
        if (n == 1) continue;
        const std::int64_t d =
            std::int64_t(exit[std::size_t(k)].raw()) - std::int64_t(entry[std::size_t(k)].raw());
        longest = std::max(longest, (d < 0 ? -d : d) * n * samples_per_voxel);
    }
    const std::int64_t one = std::int64_t(1) << MappedCoord::frac_bits;
    return int(std::clamp<std::int64_t>((longest + one - 1) / one, 1, 65536));
}

VolumePath::VolumePath(const Scene& scene)
    : scene_(&scene), mapping_(scene.hardware), sampler_(scene.hardware), marcher_(scene.hardware),
      coord_frac_(int(scene.hardware.volume_coord_frac_bits)) {
    volumes_.reserve(scene.volume.textures.size());
    for (const VolumeTextureDesc& d : scene.volume.textures)
        volumes_.push_back(make_volume_texture(d));
    for (const TransferFunctionDesc& d : scene.volume.transfer_functions) {
        std::vector<TransferFunction::ControlPoint> pts;
        for (const TransferPointDesc& p : d.points) pts.push_back({p.scalar, p.value});
        tfs_.push_back(TransferFunction::from_control_points(pts));
    }
    for (const Object& o : scene.objects) {
        if (!o.shading.used()) continue;
        any_ = true;
        has_march_ = has_march_ || o.shading.volume.has_value();
        std::size_t n = 0;
        for (const Modulation& m : o.shading.modulate) n += lookups_of(m.texture);
        max_lookups_ = std::max(max_lookups_, n);
    }
}

bool VolumePath::handles(int object) const {
    return object >= 0 && std::size_t(object) < scene_->objects.size() &&
           scene_->objects[std::size_t(object)].shading.used();
}

VolumePath::Sampled VolumePath::sample(const VolumeBinding& b, const std::array<ObjectCoord, 3>& p,
                                       const glm::dvec3& exact,
                                       std::vector<VolumeLookup>& out) const {
    const Volume& vol = volumes_[b.texture];
    const std::array<VolumeWrap, 3> wrap = wraps(b);
    VolumeLookup l;
    l.texture = b.texture;
    l.mapping = mapping_.map(b.mapping, MappingIn{p[0], p[1], p[2]});
    const MappingGolden g = mapping_golden(b.mapping, exact.x, exact.y, exact.z);
    // The chain: this texture's own modulations move the coordinates it is read at.
    // |(s − 128)·amount_raw| ≤ 128·2^17 = 2^24 per modulation (one texture unit).
    std::array<std::int64_t, 3> offset{};
    std::array<double, 3> offset_e2e{};
    for (const Modulation& m : b.modulate) {
        const Sampled s = sample(m.texture, p, exact, out);
        const std::size_t axis = std::size_t(m.target) - std::size_t(ModTarget::OffsetU);
        const std::size_t ch = std::size_t(m.channel);
        offset[axis] += (std::int64_t(s.color[ch]) - 128) * m.amount_raw;
        offset_e2e[axis] += (s.golden[ch] - 128) * std::ldexp(double(m.amount_raw), -24);
    }
    const std::array<MappedCoord, 3> mapped{l.mapping.u, l.mapping.v, l.mapping.w};
    const std::array<double, 3> mapped_e2e{g.u, g.v, g.w};
    for (std::size_t k = 0; k < 3; ++k) {
        l.uvw[k] = MappedCoord::from_raw(std::int64_t(mapped[k].raw()) + offset[k]); // saturates
        l.uvw_e2e[k] = mapped_e2e[k] + offset_e2e[k];
    }
    l.addr = sampler_.address(vol, l.uvw, wrap);
    const Voxels8 voxels = VolumeSampler::fetch(vol, l.addr);
    const auto& ax = l.addr.axis;
    l.out = sampler_.interpolate(voxels, ax[0].weight, ax[1].weight, ax[2].weight);
    l.color_local = volume_interpolate_golden(voxels, ax[0].weight.to_double(),
                                              ax[1].weight.to_double(), ax[2].weight.to_double());
    l.color_e2e = volume_sample_golden(vol, l.uvw_e2e, wrap);
    out.push_back(l);
    return {l.out.color, l.color_e2e};
}

VolumePixel VolumePath::evaluate_surface(const Ray& ray, const Hit& hit,
                                         const std::optional<Base>& base) const {
    const Object& o = scene_->objects.at(std::size_t(hit.object));
    const ObjectShading& sh = o.shading;
    const MaterialDesc mat = sh.material.value_or(MaterialDesc{});
    VolumePixel px;
    // The defaults the object answers with when no texture changes them.
    px.chars = {o.color, mat.ambient, mat.diffuse, mat.specular};
    px.chars_e2e = {to_double4(o.color), double(mat.ambient), double(mat.diffuse),
                    double(mat.specular)};
    if (base) {
        px.chars.color = base->color;
        px.chars_e2e.color = base->color_e2e;
    }
    const glm::dvec3 exact = hit.object_point;
    const std::array<ObjectCoord, 3> p{quantise_object_coord(exact.x, coord_frac_),
                                       quantise_object_coord(exact.y, coord_frac_),
                                       quantise_object_coord(exact.z, coord_frac_)};
    for (const Modulation& m : sh.modulate) {
        const Sampled s = sample(m.texture, p, exact, px.lookups);
        if (m.target == ModTarget::Color) {
            for (std::size_t c = 0; c < 4; ++c) {
                if (m.op == ModOp::Replace) {
                    px.chars.color[c] = s.color[c];
                    px.chars_e2e.color[c] = s.golden[c];
                } else {
                    px.chars.color[c] = multiply8(px.chars.color[c], s.color[c]);
                    px.chars_e2e.color[c] = px.chars_e2e.color[c] * s.golden[c] / 255;
                }
            }
            continue;
        }
        const std::size_t ch = std::size_t(m.channel);
        std::uint8_t& v = characteristic(px.chars, m.target);
        double& vg = characteristic(px.chars_e2e, m.target);
        v = m.op == ModOp::Replace ? s.color[ch] : multiply8(v, s.color[ch]);
        vg = m.op == ModOp::Replace ? s.golden[ch] : vg * s.golden[ch] / 255;
    }
    std::array<double, 4> shaded = to_double4(px.chars.color), shaded_e2e = px.chars_e2e.color;
    if (sh.material) {
        px.lit = true;
        PhongIn in;
        in.shininess = mat.shininess;
        in.normal = hit.shading_normal_world;
        in.to_eye = glm::normalize(-ray.dir);
        in.color = shaded;
        in.ambient = px.chars.ambient / 255.0;
        in.diffuse = px.chars.diffuse / 255.0;
        in.specular = px.chars.specular / 255.0;
        shaded = phong(in, scene_->volume.lights);
        in.color = shaded_e2e;
        in.ambient = px.chars_e2e.ambient / 255;
        in.diffuse = px.chars_e2e.diffuse / 255;
        in.specular = px.chars_e2e.specular / 255;
        shaded_e2e = phong(in, scene_->volume.lights);
    }
    px.color = to_rgba8(over_background(shaded, scene_->background));
    px.color_e2e = over_background(shaded_e2e, scene_->background);
    return px;
}

VolumePixel VolumePath::evaluate_march(const Hit& entry, const Hit& exit) const {
    const Object& o = scene_->objects.at(std::size_t(entry.object));
    const MarchDesc& d = o.shading.volume.value();
    const Volume& vol = volumes_[d.texture];
    const TransferFunction& tf = tfs_[d.transfer_function];
    const auto mapped = [&](const glm::dvec3& q) {
        const MappingOut m =
            mapping_.map(VolumeMapping::Linear, MappingIn{quantise_object_coord(q.x, coord_frac_),
                                                          quantise_object_coord(q.y, coord_frac_),
                                                          quantise_object_coord(q.z, coord_frac_)});
        return std::array<MappedCoord, 3>{m.u, m.v, m.w};
    };
    const auto mapped_e2e = [](const glm::dvec3& q) {
        const MappingGolden g = mapping_golden(VolumeMapping::Linear, q.x, q.y, q.z);
        return std::array<double, 3>{g.u, g.v, g.w};
    };
    VolumePixel px;
    MarchResult m;
    m.entry = mapped(entry.object_point);
    m.exit = mapped(exit.object_point);
    m.steps = march_steps(vol, m.entry, m.exit, d.samples_per_voxel);
    RayMarchIn in;
    in.entry = m.entry;
    in.exit = m.exit;
    in.steps = m.steps;
    in.background = scene_->background;
    m.out = marcher_.march(vol, tf, in);
    m.color_local = composite_golden(m.out.classified, in.background);
    m.color_e2e = ray_march_golden(vol, tf, mapped_e2e(entry.object_point),
                                   mapped_e2e(exit.object_point), m.steps, in.background, in.wrap);
    px.chars.color = m.out.color;
    px.chars_e2e.color = m.color_e2e;
    px.color = m.out.color;
    px.color_e2e = m.color_e2e;
    px.march = std::move(m);
    return px;
}

VolumePixel VolumePath::evaluate(const Ray& ray, const Hit& hit, const Geometry& geometry,
                                 const std::optional<Base>& base) const {
    const Object& o = scene_->objects.at(std::size_t(hit.object));
    if (!o.shading.volume) return evaluate_surface(ray, hit, base);
    // The exit: the next hit along the same ray beyond the entry (the box's far face, or an
    // object inside the box, where the march then stops). None (the ray grazes an edge): a
    // march of zero length.
    Ray beyond = ray;
    beyond.t_min = hit.t;
    Hit exit = geometry.intersect(beyond);
    if (exit.object < 0) exit = hit;
    if (exit.object != hit.object) {
        // Another object's hit: its point in this box's object space.
        const glm::dvec4 q = object_transform(o.placement).to_object * glm::dvec4(exit.world, 1.0);
        exit.object_point = glm::dvec3(q);
        exit.object = hit.object;
    }
    return evaluate_march(hit, exit);
}

} // namespace texsim
