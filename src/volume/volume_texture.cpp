// 3D textures and object-arrays (SPEC §4.6): the Volume, its per-axis address, the 8-voxel
// interpolation (the trilinear datapath with slices as levels) and the transfer-function
// texture. Integer arithmetic only outside the goldens.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "texsim/volume_texture.hpp"

namespace texsim {
namespace {

constexpr int kCoordFrac = MappedCoord::frac_bits;  // 24
constexpr int kWeightBits = BlendWeight::frac_bits; // 8

std::int32_t wrap_index(std::int64_t i, int n, VolumeWrap w) {
    if (w == VolumeWrap::Repeat) return std::int32_t(((i % n) + n) % n);
    return std::int32_t(std::clamp<std::int64_t>(i, 0, n - 1));
}

Quad slice(const Voxels8& v, std::size_t first) {
    return {v[first], v[first + 1], v[first + 2], v[first + 3]};
}

} // namespace

Volume::Volume(int nx, int ny, int nz, Rgba8 fill) : size_{nx, ny, nz} {
    for (int n : size_)
        if (n < 1 || n > kMaxSize)
            throw std::invalid_argument("volume size " + std::to_string(n) + " not in 1…" +
                                        std::to_string(kMaxSize));
    voxels_.assign(std::size_t(nx) * std::size_t(ny) * std::size_t(nz), fill);
}

int Volume::dimensions() const {
    return size_[2] > 1 ? 3 : size_[1] > 1 ? 2 : 1;
}

std::size_t Volume::index(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= size_[0] || y >= size_[1] || z >= size_[2])
        throw std::out_of_range("voxel index outside the volume");
    return std::size_t(x) +
           std::size_t(size_[0]) * (std::size_t(y) + std::size_t(size_[1]) * std::size_t(z));
}

VolumeSampler::VolumeSampler(const HardwareConfig& cfg)
    : guard_bits_(int(cfg.trilinear_guard_bits)), subtexel_bits_(int(cfg.address_subtexel_bits)) {
    if (guard_bits_ < 0 || guard_bits_ > kWeightBits || subtexel_bits_ < 1 ||
        subtexel_bits_ > kWeightBits)
        throw std::invalid_argument("volume sampler: guard bits 0…8, subtexel bits 1…8");
}

VolumeAddress VolumeSampler::address(const Volume& v, const std::array<MappedCoord, 3>& uvw,
                                     const std::array<VolumeWrap, 3>& wrap) const {
    VolumeAddress a;
    const std::int64_t frac_mask = (std::int64_t(1) << kCoordFrac) - 1;
    const int weight_mask = (0xff << (kWeightBits - subtexel_bits_)) & 0xff;
    for (std::size_t k = 0; k < 3; ++k) {
        const int n = v.size(int(k));
        if (n == 1) continue; // unused dimension: voxel 0, weight 0
        // s = c·n − 1/2 in units of 2^−24: |c_raw| < 2^27, n ≤ 2^12, well inside int64.
        const std::int64_t s =
            std::int64_t(uvw[k].raw()) * n - (std::int64_t(1) << (kCoordFrac - 1));
        const std::int64_t i0 = s >> kCoordFrac; // floor
        const int w = int((s & frac_mask) >> (kCoordFrac - kWeightBits)) & weight_mask;
        a.axis[k] = {wrap_index(i0, n, wrap[k]), wrap_index(i0 + 1, n, wrap[k]),
                     BlendWeight::from_raw(w)};
    }
    return a;
}

Voxels8 VolumeSampler::fetch(const Volume& v, const VolumeAddress& a) {
    Voxels8 out;
    for (std::size_t corner = 0; corner < 8; ++corner) {
        const auto pick = [&](std::size_t axis) {
            const VolumeAxisAddress& ax = a.axis[axis];
            return (corner >> axis) & 1 ? ax.i1 : ax.i0;
        };
        out[corner] = v.at(pick(0), pick(1), pick(2));
    }
    return out;
}

VolumeSampleOut VolumeSampler::interpolate(const Voxels8& voxels, BlendWeight a, BlendWeight b,
                                           BlendWeight g) const {
    // α and β are shared by both W slices, so the U and V lerps are exact (flooring each
    // slice's V lerp apart lets the W lerp step back as β grows); only the last, W, lerp is
    // floored to the guard bits, then one rounding half up.
    const std::int64_t wa = a.raw(), wb = b.raw(), wg = g.raw();
    VolumeSampleOut out;
    for (std::size_t c = 0; c < 4; ++c) {
        std::array<std::int64_t, 2> slab{}; // u8.16: 0 … 255·2^16
        for (std::size_t k = 0; k < 2; ++k) {
            std::array<std::int64_t, 2> row{}; // u8.8: 0 … 255·2^8
            for (std::size_t j = 0; j < 2; ++j) {
                const std::int64_t v0 = voxels[4 * k + 2 * j][c], v1 = voxels[4 * k + 2 * j + 1][c];
                row[j] = (v0 << kWeightBits) + wa * (v1 - v0);
            }
            slab[k] = (row[0] << kWeightBits) + wb * (row[1] - row[0]);
        }
        // u8.24 exact (< 2^32), floored to G fraction bits in the u8.8 container.
        const std::int64_t exact = (slab[0] << kWeightBits) + wg * (slab[1] - slab[0]);
        const std::int64_t floored = exact >> (3 * kWeightBits - guard_bits_);
        out.unrounded[c] = Blend::from_raw(floored << (kWeightBits - guard_bits_));
        out.color[c] = std::uint8_t((out.unrounded[c].raw() + 128) >> 8);
    }
    return out;
}

VolumeSampleOut VolumeSampler::sample(const Volume& v, const std::array<MappedCoord, 3>& uvw,
                                      const std::array<VolumeWrap, 3>& wrap) const {
    const VolumeAddress a = address(v, uvw, wrap);
    return interpolate(fetch(v, a), a.axis[0].weight, a.axis[1].weight, a.axis[2].weight);
}

std::array<double, 4> volume_interpolate_golden(const Voxels8& voxels, double a, double b,
                                                double g) {
    return trilinear_golden(slice(voxels, 0), slice(voxels, 4), a, b, a, b, g);
}

std::array<double, 4> volume_sample_golden(const Volume& v, const std::array<double, 3>& uvw,
                                           const std::array<VolumeWrap, 3>& wrap) {
    VolumeAddress a;
    std::array<double, 3> w{};
    for (std::size_t k = 0; k < 3; ++k) {
        const int n = v.size(int(k));
        if (n == 1) continue;
        const double s = uvw[k] * n - 0.5;
        const double i0 = std::floor(s);
        w[k] = s - i0;
        a.axis[k].i0 = wrap_index(std::int64_t(i0), n, wrap[k]);
        a.axis[k].i1 = wrap_index(std::int64_t(i0) + 1, n, wrap[k]);
    }
    return volume_interpolate_golden(VolumeSampler::fetch(v, a), w[0], w[1], w[2]);
}

TransferFunction TransferFunction::from_control_points(const std::vector<ControlPoint>& points) {
    if (points.empty()) throw std::invalid_argument("transfer function: no control points");
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (points[i].scalar < 0 || points[i].scalar > 255)
            throw std::invalid_argument("transfer function: scalar outside 0…255");
        if (i > 0 && points[i].scalar <= points[i - 1].scalar)
            throw std::invalid_argument("transfer function: scalars must increase");
    }
    std::array<Rgba8, 256> e{};
    std::size_t seg = 0;
    for (int s = 0; s < 256; ++s) {
        while (seg + 1 < points.size() && points[seg + 1].scalar <= s) ++seg;
        const ControlPoint& p0 = points[seg];
        if (s <= p0.scalar || seg + 1 == points.size()) {
            e[std::size_t(s)] = p0.value;
            continue;
        }
        const ControlPoint& p1 = points[seg + 1];
        const int d = p1.scalar - p0.scalar, t = s - p0.scalar;
        for (std::size_t c = 0; c < 4; ++c) {
            // c0 + (c1 − c0)·t/d rounded half up; the numerator lies in [0, 255·d].
            const int num = p0.value[c] * d + (p1.value[c] - p0.value[c]) * t;
            e[std::size_t(s)][c] = std::uint8_t((2 * num + d) / (2 * d));
        }
    }
    return TransferFunction(e);
}

Rgba8 TransferFunction::lookup(Blend scalar) const {
    static_assert(Blend::frac_bits == 8, "the scalar is u8.8");
    const int raw = int(scalar.raw()); // 0 … 255·256 + 255
    const int i0 = raw >> 8, w = raw & 0xff;
    const int i1 = std::min(i0 + 1, 255);
    Rgba8 out{};
    for (std::size_t c = 0; c < 4; ++c) {
        const int a = entries_[std::size_t(i0)][c], b = entries_[std::size_t(i1)][c];
        out[c] = std::uint8_t(((a << 8) + w * (b - a) + 128) >> 8); // exact lerp ≥ 0, half up
    }
    return out;
}

std::array<double, 4> transfer_lookup_golden(const TransferFunction& tf, double scalar) {
    const double s = std::clamp(scalar, 0.0, 255.0);
    const int i0 = std::min(int(std::floor(s)), 255), i1 = std::min(i0 + 1, 255);
    const double f = s - i0;
    std::array<double, 4> r{};
    for (std::size_t c = 0; c < 4; ++c) {
        const double a = tf.entries()[std::size_t(i0)][c], b = tf.entries()[std::size_t(i1)][c];
        r[c] = a + f * (b - a);
    }
    return r;
}

} // namespace texsim
