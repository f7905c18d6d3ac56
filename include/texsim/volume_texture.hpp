// 3D textures and object-arrays (SPEC §4.6): a Volume of 8-bit RGBT voxels (1D, 2D or 3D; an
// unused dimension has size 1 and its coordinate is ignored), sampled at (U, V, W) with the
// 8-voxel interpolation; a 1D transfer function (scalar → RGBT); the 3D Shepp–Logan phantom; and
// front-to-back ray marching with early termination.
//
// The 8-voxel interpolation mirrors the trilinear stage (SPEC §4.4) with slice W = k0 and
// k1 in the roles of the fine and coarse levels, except that α and β are shared by both
// slices: so the U (α) and V (β) lerps are exact (u8.8, u8.16) and only the W (γ) lerp is
// floored to trilinear.guard_bits before one rounding half up. Then the result lies between
// the voxels' min and max, is monotonic in every weight, a constant volume is exact, weight 0
// gives the first voxel exactly, and |color − golden| < 1/2 + 2^−G (docs/stage_volume.md).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "texsim/config.hpp"
#include "texsim/texel.hpp"
#include "texsim/trilinear.hpp"
#include "texsim/volume.hpp"

namespace texsim {

enum class VolumeWrap : std::uint8_t { ClampToEdge, Repeat };

class Volume {
public:
    static constexpr int kMaxSize = 4096; // per axis: U·n stays far inside int64
    Volume(int nx, int ny, int nz, Rgba8 fill = {0, 0, 0, 0});
    int size(int axis) const { return size_[std::size_t(axis)]; }
    int dimensions() const; // 1, 2 or 3: the highest axis with size > 1 (+1), at least 1
    Rgba8& at(int x, int y, int z) { return voxels_[index(x, y, z)]; }
    const Rgba8& at(int x, int y, int z) const { return voxels_[index(x, y, z)]; }

private:
    std::size_t index(int x, int y, int z) const;
    std::array<int, 3> size_;
    std::vector<Rgba8> voxels_;
};

// Per axis: s = c·n − 1/2 on the 24-bit grid of the coordinate, i0 = ⌊s⌋, i1 = i0 + 1 through
// the wrap mode, weight = frac(s) truncated to address.subtexel_bits (u0.8). An axis of size 1
// gives i0 = i1 = 0 and weight 0 (its coordinate is ignored).
struct VolumeAxisAddress {
    std::int32_t i0 = 0, i1 = 0; // 0 … n−1
    BlendWeight weight;          // u0.8, 0 … 255/256
};
struct VolumeAddress {
    std::array<VolumeAxisAddress, 3> axis; // U, V, W
};
// The eight voxels: index bit 0 = U (i0/i1), bit 1 = V, bit 2 = W.
using Voxels8 = std::array<Rgba8, 8>;

struct VolumeSampleOut {
    Rgba8 color;                    // rounded half up to 8 bits
    std::array<Blend, 4> unrounded; // u8.G in u8.8 before the final rounding (a TF's scalar)
};

class VolumeSampler {
public:
    explicit VolumeSampler(const HardwareConfig& cfg);
    VolumeAddress address(const Volume& v, const std::array<MappedCoord, 3>& uvw,
                          const std::array<VolumeWrap, 3>& wrap) const;
    static Voxels8 fetch(const Volume& v, const VolumeAddress& a);
    VolumeSampleOut interpolate(const Voxels8& voxels, BlendWeight a, BlendWeight b,
                                BlendWeight g) const;
    VolumeSampleOut sample(const Volume& v, const std::array<MappedCoord, 3>& uvw,
                           const std::array<VolumeWrap, 3>& wrap) const;

private:
    int guard_bits_, subtexel_bits_;
};

// Golden, stage-local: the same eight voxels and quantised weights, exact lerps in double.
std::array<double, 4> volume_interpolate_golden(const Voxels8& voxels, double a, double b,
                                                double g);
// Golden, end-to-end: exact addresses and weights from double coordinates (same wrap rules).
std::array<double, 4> volume_sample_golden(const Volume& v, const std::array<double, 3>& uvw,
                                           const std::array<VolumeWrap, 3>& wrap);

// A 1D transfer-function texture: 256 RGBT entries, entry i at scalar i. Lookup of a scalar
// s in u8.G (a sample's `unrounded` channel): entries ⌊s⌋ and min(⌊s⌋ + 1, 255), weight frac(s),
// the exact lerp a·2^8 + w·(b − a) and one rounding half up — ≤ 1/2 LSB from the golden.
class TransferFunction {
public:
    explicit TransferFunction(const std::array<Rgba8, 256>& entries) : entries_(entries) {}
    // Piecewise linear through control points (scalar 0 … 255, strictly increasing), constant
    // beyond the first and last; each entry rounded half up (integer arithmetic, setup).
    struct ControlPoint {
        int scalar;
        Rgba8 value;
    };
    static TransferFunction from_control_points(const std::vector<ControlPoint>& points);
    Rgba8 lookup(Blend scalar) const;
    const std::array<Rgba8, 256>& entries() const { return entries_; }

private:
    std::array<Rgba8, 256> entries_;
};
std::array<double, 4> transfer_lookup_golden(const TransferFunction& tf, double scalar);

// The 3D Shepp–Logan head phantom of Kak & Slaney (1988, p. 102): ten ellipsoids, each
// ((x−x0)', (y−y0)', z−z0) rotated by −φ about Z, inside where (x'/a)² + (y'/b)² + (z'/c)² ≤ 1,
// adding its density. Densities: Kak–Slaney's (skull 2.0, brain 1.02, details ±0.01…0.02) or
// Yu–Ye–Wang's higher-contrast set (skull 1.0, brain 0.2, details ±0.1…0.2).
enum class PhantomDensities : std::uint8_t { KakSlaney, YuYeWang };
struct PhantomEllipsoid {
    double a, b, c;                         // half axes
    double x0, y0, z0;                      // centre, in the cube [−1, 1]³
    double phi_deg;                         // rotation about Z
    double cos_phi, sin_phi;                // exact table constants (no libm at run time)
    int kak_slaney_centi, yu_ye_wang_centi; // densities in hundredths
};
const std::array<PhantomEllipsoid, 10>& shepp_logan_3d_table();
double shepp_logan_3d_density(double x, double y, double z, PhantomDensities d);
// n_x × n_y × n_z voxels over [−1, 1]³ (voxel centres at −1 + (2i + 1)/n), each point-sampled
// and mapped to 8 bits as round(255 · clamp(density / max density, 0, 1)) in integer
// hundredths (max: 2.0 for Kak–Slaney, 1.0 for Yu–Ye–Wang); the value goes into all four
// channels.
Volume make_shepp_logan_3d(int nx, int ny, int nz, PhantomDensities d = PhantomDensities::YuYeWang);

// Measured object-arrays from files, read by OpenImageIO (any format it reads): `files` is one
// 3D image (an OpenVDB grid: its first grid, the active voxels' bounding box), or with
// `slices` one 2D image per W slice, in order (a DICOM series), all of one size. The first
// channel, converted to 8 bits by OpenImageIO as for 2D image textures (floats 0 … 1 → 0 …
// 255 rounded, integer formats rescaled), goes into all four channels. volume_file_size reads
// the headers only (the scene loader's check); both throw InputError naming `where` and the
// file, for a missing or unreadable file, a 2D image given as a volume (or a volume as a
// slice), slices of different sizes, or more than kMaxVolumeFileAxis voxels along an axis.
constexpr int kMaxVolumeFileAxis = 512;
std::array<int, 3> volume_file_size(const std::vector<std::string>& files, bool slices,
                                    const std::string& where);
Volume load_volume_file(const std::vector<std::string>& files, bool slices,
                        const std::string& where);

// Front-to-back compositing of premultiplied RGBA in u8.8 (raw 0 … 255·256). Per sample with
// colour c and opacity a (8 bits, 255 = opaque), transmittance T = 255·256 − A:
//   A += round(T·a / 255),   C += round(T·a·c / 255²)      (round half up, integer division)
// Early termination once A ≥ 255·256 − 128 (the 8-bit alpha reads 255). Finally
// out = round8(C + round(T·background / 255)) per channel (the background's alpha included).
struct CompositeState {
    std::array<std::int32_t, 4> premultiplied{}; // R, G, B, A raw u8.8
    bool terminated = false;
};
constexpr std::int32_t kCompositeOpaque = 255 * 256 - 128;
void composite_step(CompositeState& s, const Rgba8& sample);
Rgba8 composite_finish(const CompositeState& s, const Rgba8& background);
// Golden, stage-local: the same samples in double (the same termination threshold).
std::array<double, 4> composite_golden(const std::vector<Rgba8>& samples, const Rgba8& background);

struct RayMarchIn {
    std::array<MappedCoord, 3> entry, exit; // texture space, [0, 1]³ over the volume
    int steps = 1;                          // 1 … 65536 samples at the midpoints of equal steps
    Rgba8 background{0, 0, 0, 0};
    std::array<VolumeWrap, 3> wrap{VolumeWrap::ClampToEdge, VolumeWrap::ClampToEdge,
                                   VolumeWrap::ClampToEdge};
};
struct RayMarchOut {
    Rgba8 color;
    int samples = 0; // samples taken before early termination (the cycles a unit spends)
    std::vector<Rgba8> classified; // each sample after the transfer function (for goldens)
};

// Per ray (setup, integer division): step d = round((exit − entry)/steps) per axis on the
// 24-bit grid; positions by forward differences p0 = entry + d/2, p(k+1) = p(k) + d. Per
// sample: the volume's channel R interpolated (u8.G, unrounded) → transfer function →
// composite_step.
class RayMarcher {
public:
    explicit RayMarcher(const HardwareConfig& cfg) : sampler_(cfg) {}
    RayMarchOut march(const Volume& scalar, const TransferFunction& tf, const RayMarchIn& in) const;

private:
    VolumeSampler sampler_;
};
// Golden, end-to-end: exact midpoint positions, the exact 8-voxel interpolation of channel R,
// the TF's golden lookup, compositing in double. Values 0 … 255.
std::array<double, 4> ray_march_golden(const Volume& scalar, const TransferFunction& tf,
                                       const std::array<double, 3>& entry,
                                       const std::array<double, 3>& exit, int steps,
                                       const Rgba8& background,
                                       const std::array<VolumeWrap, 3>& wrap);

} // namespace texsim
