// 3D textures, transfer functions, the Shepp–Logan phantom and ray marching
// (include/texsim/volume_texture.hpp, SPEC §4.4 properties carried to 8 voxels, §4.6).
// Expectations come from exact double arithmetic (8-bit voxels and 8-bit weights make every
// intermediate of the interpolation exact in double) or from first principles.

#include <texsim/volume_texture.hpp>

#include <doctest/doctest.h>

#include "test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

namespace {

using namespace texsim;

constexpr std::array<VolumeWrap, 3> kClamp{VolumeWrap::ClampToEdge, VolumeWrap::ClampToEdge,
                                           VolumeWrap::ClampToEdge};
constexpr std::array<VolumeWrap, 3> kRepeat{VolumeWrap::Repeat, VolumeWrap::Repeat,
                                            VolumeWrap::Repeat};

using Rng = texsim::testing::TestRng;

BlendWeight wt(int raw) {
    return BlendWeight::from_raw(raw);
}
MappedCoord mc(double v) {
    return MappedCoord::from_double(v);
}

Volume random_volume(Rng& rng, int nx, int ny, int nz) {
    Volume v(nx, ny, nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                v.at(i, j, k) = {std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                                 std::uint8_t(rng.byte()), std::uint8_t(rng.byte())};
    return v;
}

TEST_CASE("volume: sizes, dimensions, bounds") {
    CHECK(Volume(8, 1, 1).dimensions() == 1);
    CHECK(Volume(8, 4, 1).dimensions() == 2);
    CHECK(Volume(8, 1, 2).dimensions() == 3);
    CHECK_THROWS(Volume(0, 1, 1));
    CHECK_THROWS(Volume(1, Volume::kMaxSize + 1, 1));
    Volume v(2, 2, 2, {1, 2, 3, 4});
    CHECK(v.at(1, 1, 1) == Rgba8{1, 2, 3, 4});
    CHECK_THROWS(v.at(2, 0, 0));
}

TEST_CASE("8-voxel interpolation: <= 1 LSB stage-local, between min and max, constants exact") {
    Rng rng;
    for (int guard : {2, 4, 8}) {
        HardwareConfig cfg;
        cfg.trilinear_guard_bits = guard;
        const VolumeSampler sampler(cfg);
        double max_err = 0, sum_err = 0;
        int count = 0;
        for (int i = 0; i < (guard == 4 ? 300000 : 60000); ++i) {
            const Voxels8 v = rng.texels<8>();
            const int a = rng.weight(), b = rng.weight(), g = rng.weight();
            const VolumeSampleOut out = sampler.interpolate(v, wt(a), wt(b), wt(g));
            const auto gold = volume_interpolate_golden(v, a / 256.0, b / 256.0, g / 256.0);
            for (std::size_t c = 0; c < 4; ++c) {
                int lo = 255, hi = 0;
                for (const Rgba8& x : v) lo = std::min<int>(lo, x[c]), hi = std::max<int>(hi, x[c]);
                REQUIRE(out.color[c] >= lo);
                REQUIRE(out.color[c] <= hi);
                REQUIRE(out.unrounded[c].to_double() >= lo);
                REQUIRE(out.unrounded[c].to_double() <= hi);
                if (lo == hi) REQUIRE(out.unrounded[c].raw() == lo * 256);
                // Floor to G ≥ 1 bits then round half up is round half up of the exact value
                // (x + 1/2 lies on the G grid): the colour is the correctly rounded golden.
                REQUIRE(out.color[c] == int(std::floor(gold[c] + 0.5)));
                const double e = std::fabs(out.color[c] - gold[c]);
                max_err = std::max(max_err, e);
                sum_err += e;
                ++count;
            }
        }
        MESSAGE("guard bits " << guard << ": max |color − golden| " << max_err << ", mean "
                              << sum_err / count);
        CHECK(max_err <= 0.5);
    }
}

TEST_CASE("8-voxel interpolation: weight 0 exact, monotonic in every weight") {
    const VolumeSampler sampler{HardwareConfig{}};
    Rng rng;
    for (int i = 0; i < 2000; ++i) {
        const Voxels8 v = rng.texels<8>();
        // All weights 0: voxel (i0, j0, k0) bit for bit, on the guard grid too.
        const VolumeSampleOut zero = sampler.interpolate(v, wt(0), wt(0), wt(0));
        CHECK(zero.color == v[0]);
        for (std::size_t c = 0; c < 4; ++c) CHECK(zero.unrounded[c].raw() == v[0][c] * 256);
        // γ = 0 gives the k0 slice's bilinear result exactly.
        const int a = rng.weight(), b = rng.weight();
        const auto slice0 = bilinear_golden({v[0], v[1], v[2], v[3]}, a / 256.0, b / 256.0);
        const VolumeSampleOut g0 = sampler.interpolate(v, wt(a), wt(b), wt(0));
        for (std::size_t c = 0; c < 4; ++c) CHECK(std::fabs(g0.color[c] - slice0[c]) <= 1.0);
    }
    // Sweep each weight through all 256 values with the other two fixed.
    int violations = 0;
    for (int i = 0; i < 600; ++i) {
        const Voxels8 v = rng.texels<8>();
        const std::array<int, 3> fixed{rng.weight(), rng.weight(), rng.weight()};
        for (int axis = 0; axis < 3; ++axis) {
            std::array<int, 4> prev_raw{}, prev{};
            std::array<int, 4> dir{}; // +1 rising, −1 falling, 0 not yet known: one direction
            for (int w = 0; w < 256; ++w) {
                std::array<int, 3> ws = fixed;
                ws[std::size_t(axis)] = w;
                const VolumeSampleOut o = sampler.interpolate(v, wt(ws[0]), wt(ws[1]), wt(ws[2]));
                for (std::size_t c = 0; c < 4; ++c) {
                    const int raw = int(o.unrounded[c].raw()), col = o.color[c];
                    if (w > 0) {
                        const int d = raw - prev_raw[c];
                        if (d != 0 && dir[c] == 0) dir[c] = d > 0 ? 1 : -1;
                        if (d != 0 && (d > 0 ? 1 : -1) != dir[c]) ++violations;
                        if (dir[c] != 0 && (col - prev[c]) * dir[c] < 0) ++violations;
                    }
                    prev_raw[c] = raw;
                    prev[c] = col;
                }
            }
        }
    }
    CHECK(violations == 0);
}

TEST_CASE("addresses: voxel centres exact, clamp and repeat at the edges, unused axes ignored") {
    Rng rng;
    const VolumeSampler sampler{HardwareConfig{}};
    const Volume v = random_volume(rng, 8, 4, 2);
    // At a voxel centre (i + 1/2)/n every weight is 0: the voxel itself.
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 2; ++k) {
                const std::array<MappedCoord, 3> p{mc((i + 0.5) / 8), mc((j + 0.5) / 4),
                                                   mc((k + 0.5) / 2)};
                CHECK(sampler.sample(v, p, kClamp).color == v.at(i, j, k));
                CHECK(sampler.sample(v, p, kRepeat).color == v.at(i, j, k));
            }
    // U = 0: clamp gives voxel 0, repeat blends voxel n−1 and voxel 0 half and half.
    const std::array<MappedCoord, 3> edge{mc(0), mc(0.125), mc(0.25)};
    CHECK(sampler.sample(v, edge, kClamp).color == v.at(0, 0, 0));
    const VolumeAddress ra = sampler.address(v, edge, kRepeat);
    CHECK(ra.axis[0].i0 == 7);
    CHECK(ra.axis[0].i1 == 0);
    CHECK(ra.axis[0].weight.raw() == 128);
    // Far outside: clamp sticks to the edge, repeat wraps (U = 1.5 + 1/16 is voxel 4's centre + ½).
    CHECK(sampler.address(v, {mc(-3), mc(0), mc(0)}, kClamp).axis[0].i0 == 0);
    CHECK(sampler.address(v, {mc(7.5), mc(0), mc(0)}, kClamp).axis[0].i1 == 7);
    CHECK(sampler.address(v, {mc(1.5625), mc(0), mc(0)}, kRepeat).axis[0].i0 == 4);
    // 1D and 2D arrays: the unused coordinates change nothing.
    const Volume line = random_volume(rng, 16, 1, 1), plane = random_volume(rng, 16, 8, 1);
    for (int i = 0; i < 200; ++i) {
        const double u = rng.unit(), vv = rng.unit();
        const Rgba8 l0 = sampler.sample(line, {mc(u), mc(0), mc(0)}, kClamp).color;
        const Rgba8 p0 = sampler.sample(plane, {mc(u), mc(vv), mc(0)}, kRepeat).color;
        for (double junk : {-5.0, 0.3, 0.99, 7.0}) {
            CHECK(sampler.sample(line, {mc(u), mc(junk), mc(-junk)}, kClamp).color == l0);
            CHECK(sampler.sample(plane, {mc(u), mc(vv), mc(junk)}, kRepeat).color == p0);
        }
    }
}

TEST_CASE("sampling end-to-end against exact coordinates") {
    Rng rng;
    const VolumeSampler sampler{HardwareConfig{}};
    const Volume v = random_volume(rng, 16, 8, 4);
    double max_err = 0;
    for (int i = 0; i < 100000; ++i) {
        const std::array<double, 3> p{rng.unit() * 1.2 - 0.1, rng.unit(), rng.unit()};
        const auto wrap = i & 1 ? kClamp : kRepeat;
        const Rgba8 got = sampler.sample(v, {mc(p[0]), mc(p[1]), mc(p[2])}, wrap).color;
        const auto want = volume_sample_golden(v, p, wrap);
        for (std::size_t c = 0; c < 4; ++c)
            max_err = std::max(max_err, std::fabs(got[c] - want[c]));
    }
    // Weights are truncated to 8 bits (< 1/256 each): ≤ 3·255/256 + 1/2 + guard loss.
    MESSAGE("end-to-end max |color − golden| " << max_err);
    CHECK(max_err <= 3.0);
}

TEST_CASE("transfer function: entries exact at integer scalars, <= 1/2 LSB between") {
    std::array<Rgba8, 256> e{};
    Rng rng;
    for (auto& x : e)
        for (auto& c : x) c = std::uint8_t(rng.byte());
    const TransferFunction tf(e);
    for (int s = 0; s < 256; ++s) CHECK(tf.lookup(Blend::from_raw(s * 256)) == e[std::size_t(s)]);
    double max_err = 0;
    for (int raw = 0; raw < 65536; ++raw) {
        const Rgba8 got = tf.lookup(Blend::from_raw(raw));
        const auto want = transfer_lookup_golden(tf, raw / 256.0);
        for (std::size_t c = 0; c < 4; ++c)
            max_err = std::max(max_err, std::fabs(got[c] - want[c]));
    }
    CHECK(max_err <= 0.5);
    // Control points: exact at the points, constant outside, rounded linear between.
    const auto ramp = TransferFunction::from_control_points(
        {{20, {0, 0, 0, 0}}, {120, {255, 100, 10, 200}}, {220, {255, 255, 255, 255}}});
    CHECK(ramp.entries()[0] == Rgba8{0, 0, 0, 0});
    CHECK(ramp.entries()[20] == Rgba8{0, 0, 0, 0});
    CHECK(ramp.entries()[120] == Rgba8{255, 100, 10, 200});
    CHECK(ramp.entries()[255] == Rgba8{255, 255, 255, 255});
    CHECK(ramp.entries()[70] == Rgba8{128, 50, 5, 100}); // 127.5 rounds up
    CHECK_THROWS(TransferFunction::from_control_points({{5, {}}, {5, {}}}));
    CHECK_THROWS(TransferFunction::from_control_points({}));
}

std::uint64_t fnv1a(const Volume& v) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (int k = 0; k < v.size(2); ++k)
        for (int j = 0; j < v.size(1); ++j)
            for (int i = 0; i < v.size(0); ++i) h = (h ^ v.at(i, j, k)[0]) * 0x100000001b3ULL;
    return h;
}

TEST_CASE("Shepp-Logan 3D phantom: the table, known densities, deterministic voxels") {
    const auto& t = shepp_logan_3d_table();
    CHECK(t.size() == 10);
    for (const PhantomEllipsoid& e : t) {
        CHECK(e.cos_phi == doctest::Approx(std::cos(e.phi_deg * M_PI / 180)));
        CHECK(e.sin_phi == doctest::Approx(std::sin(e.phi_deg * M_PI / 180)));
    }
    using D = PhantomDensities;
    CHECK(shepp_logan_3d_density(0, 0, 0, D::KakSlaney) == doctest::Approx(1.02));
    CHECK(shepp_logan_3d_density(0, 0, 0, D::YuYeWang) == doctest::Approx(0.2));
    CHECK(shepp_logan_3d_density(0, 0.9, 0, D::KakSlaney) == doctest::Approx(2.0)); // skull
    CHECK(shepp_logan_3d_density(0.95, 0.95, 0.95, D::YuYeWang) == 0);              // outside
    CHECK(shepp_logan_3d_density(0, 0.35, -0.25, D::YuYeWang) == doctest::Approx(0.4));
    CHECK(shepp_logan_3d_density(-0.22, 0, -0.25, D::YuYeWang) ==
          doctest::Approx(0.0)); // ventricle
    const Volume v = make_shepp_logan_3d(64, 64, 64);
    std::map<int, int> histogram;
    for (int k = 0; k < 64; ++k)
        for (int j = 0; j < 64; ++j)
            for (int i = 0; i < 64; ++i) {
                const Rgba8 x = v.at(i, j, k);
                CHECK(x[0] == x[3]);
                ++histogram[x[0]];
            }
    // Yu–Ye–Wang levels: 0, 0.2, 0.3, 0.4, 0.6 (ellipsoids 5 and 6 overlap), 1.0.
    for (const auto& [value, count] : histogram) {
        CHECK((value == 0 || value == 51 || value == 77 || value == 102 || value == 153 ||
               value == 255));
        (void)count;
    }
    CHECK(histogram.size() == 6);
    MESSAGE("phantom 64³ FNV-1a " << fnv1a(v));
    CHECK(fnv1a(v) == fnv1a(make_shepp_logan_3d(64, 64, 64)));
}

TransferFunction constant_tf(Rgba8 c) {
    std::array<Rgba8, 256> e{};
    e.fill(c);
    return TransferFunction(e);
}

TEST_CASE("ray marching: empty volume gives the background, opaque gives its colour") {
    Rng rng;
    const RayMarcher marcher{HardwareConfig{}};
    const Volume phantom = make_shepp_logan_3d(32, 32, 32);
    for (int i = 0; i < 200; ++i) {
        RayMarchIn in;
        in.entry = {mc(rng.unit()), mc(rng.unit()), mc(0)};
        in.exit = {mc(rng.unit()), mc(rng.unit()), mc(1)};
        in.steps = 1 + rng.below(200);
        in.background = {std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                         std::uint8_t(rng.byte()), std::uint8_t(rng.byte())};
        // Alpha 0 everywhere: the background, exactly, after every step.
        const Rgba8 colour{std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                           std::uint8_t(rng.byte()), 0};
        const RayMarchOut empty = marcher.march(phantom, constant_tf(colour), in);
        CHECK(empty.color == in.background);
        CHECK(empty.samples == in.steps);
        // Opaque: the colour (alpha 255) after one sample.
        const Rgba8 opaque{colour[0], colour[1], colour[2], 255};
        const RayMarchOut solid = marcher.march(phantom, constant_tf(opaque), in);
        CHECK(solid.color == opaque);
        CHECK(solid.samples == 1);
    }
}

TEST_CASE("compositing: monotonic in opacity, early termination, stage-local error") {
    Rng rng;
    int violations = 0, alpha_violations = 0, colour_reversals = 0, max_reversal = 0;
    double max_err = 0;
    for (int i = 0; i < 3000; ++i) {
        std::vector<Rgba8> samples(std::size_t(1 + rng.below(64)));
        for (auto& s : samples)
            s = {std::uint8_t(rng.byte()), std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                 std::uint8_t(rng.below(4) == 0 ? rng.byte() : rng.below(24))};
        const Rgba8 bg{std::uint8_t(rng.byte()), std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                       std::uint8_t(rng.byte())};
        auto run = [&](const std::vector<Rgba8>& ss) {
            CompositeState st;
            for (const Rgba8& s : ss) composite_step(st, s);
            return composite_finish(st, bg);
        };
        const Rgba8 out = run(samples);
        const auto gold = composite_golden(samples, bg);
        for (std::size_t c = 0; c < 4; ++c)
            max_err = std::max(max_err, std::fabs(out[c] - gold[c]));
        // Raise one sample's opacity through all values: the output alpha never drops; with
        // every colour equal to c the output colour moves monotonically toward c.
        const std::size_t k = std::size_t(rng.below(int(samples.size())));
        std::vector<Rgba8> uniform = samples;
        const Rgba8 c{std::uint8_t(rng.byte()), std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                      0};
        for (auto& s : uniform) s = {c[0], c[1], c[2], s[3]};
        int prev_alpha = -1;
        std::array<int, 3> prev_col{};
        for (int a = 0; a < 256; ++a) {
            samples[k][3] = uniform[k][3] = std::uint8_t(a);
            const int alpha = run(samples)[3];
            if (alpha < prev_alpha) ++violations, ++alpha_violations;
            prev_alpha = alpha;
            const Rgba8 u = run(uniform);
            for (std::size_t ch = 0; ch < 3; ++ch) {
                const int toward = c[ch] >= bg[ch] ? 1 : -1;
                const int back = a > 0 ? -(u[ch] - prev_col[ch]) * toward : 0;
                if (back > 0) ++colour_reversals;
                max_reversal = std::max(max_reversal, back);
                prev_col[ch] = u[ch];
            }
        }
    }
    MESSAGE("compositing stage-local max |out − golden| " << max_err << " LSB");
    MESSAGE("uniform-colour sweeps: " << colour_reversals << " colour steps of " << max_reversal
                                      << " LSB away from the sample colour (of 3000·256·3)");
    CHECK(alpha_violations == 0);
    CHECK(violations == 0);
    CHECK(max_reversal <= 1);
    CHECK(max_err <= 1.0);
    // Early termination: once alpha reads 255 no further sample is taken.
    CompositeState st;
    composite_step(st, {10, 20, 30, 254});
    CHECK_FALSE(st.terminated);
    composite_step(st, {10, 20, 30, 200});
    CHECK(st.terminated);
    const auto before = st.premultiplied;
    composite_step(st, {255, 255, 255, 255});
    CHECK(st.premultiplied == before);
}

TEST_CASE("ray marching the phantom: end-to-end against the double golden") {
    const RayMarcher marcher{HardwareConfig{}};
    const Volume phantom = make_shepp_logan_3d(48, 48, 48);
    // Bone opaque white, brain faint pink, ventricles (0) clear.
    const auto tf = TransferFunction::from_control_points({{40, {0, 0, 0, 0}},
                                                           {51, {255, 160, 160, 6}},
                                                           {110, {255, 220, 120, 40}},
                                                           {200, {255, 255, 255, 120}},
                                                           {255, {255, 255, 255, 255}}});
    Rng rng;
    double max_err = 0, sum_err = 0;
    int count = 0, terminated = 0;
    for (int i = 0; i < 300; ++i) {
        const std::array<double, 3> e{rng.unit(), rng.unit(), 0}, x{rng.unit(), rng.unit(), 1};
        RayMarchIn in;
        in.entry = {mc(e[0]), mc(e[1]), mc(e[2])};
        in.exit = {mc(x[0]), mc(x[1]), mc(x[2])};
        in.steps = 96;
        in.background = {0, 0, 64, 255};
        const RayMarchOut out = marcher.march(phantom, tf, in);
        terminated += out.samples < in.steps;
        const auto gold = ray_march_golden(phantom, tf, e, x, in.steps, in.background, kClamp);
        for (std::size_t c = 0; c < 4; ++c) {
            const double err = std::fabs(out.color[c] - gold[c]);
            max_err = std::max(max_err, err);
            sum_err += err;
            ++count;
        }
        // Stage-local: the compositing alone against the same classified samples.
        const auto local = composite_golden(out.classified, in.background);
        for (std::size_t c = 0; c < 4; ++c) CHECK(std::fabs(out.color[c] - local[c]) <= 1.0);
    }
    MESSAGE("phantom rays end-to-end: max " << max_err << ", mean " << sum_err / count << " LSB; "
                                            << terminated << "/300 terminated early");
    CHECK(max_err <= 4.0);
}

} // namespace
