// Tests of the contour texture stage (include/texsim/contour.hpp, SPEC §4.5).
//
// Inputs are built directly as Blend / Lambda raw values (no trilinear or LOD unit needed).
// Expectations are derived here from the formulas in double or plain integer arithmetic:
// the shift-add and exact goldens are checked against closed forms, the unit against the
// goldens with error bounds argued in each test, and the layer blend against an integer
// formula written out in the test.

#include <texsim/contour.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <vector>

namespace {

using namespace texsim;

constexpr int kLambdaMin = -16 * 256; // s5.8 raw of λ = −16
constexpr int kLambdaMax = 256;       // λ = +1

HardwareConfig config(int frac_bits = 12, int guard_bits = 4) {
    HardwareConfig c;
    c.contour_frac_bits = frac_bits;
    c.trilinear_guard_bits = guard_bits;
    return c;
}

// The k-th value of the Blend grid with G guard bits (k = 0 … 2^(8+G) − 1), and its t = Blend/256.
Blend grid_blend(int k, int guard_bits) {
    return Blend::from_raw(i128(k) << (8 - guard_bits));
}
double grid_t(int k, int guard_bits) {
    return std::ldexp(double(k), -(8 + guard_bits));
}

Lambda lambda_raw(int raw) {
    return Lambda::from_raw(raw);
}
double lambda_value(int raw) {
    return raw / 256.0;
}

double value(const ContourT& t) {
    return t.to_double();
}

// min(255, round half up (T·256)), in double (exact: T has ≤ 16 fraction bits).
int expected_t8(double T) {
    return std::min(255, int(std::floor(T * 256 + 0.5)));
}

} // namespace

TEST_CASE("contour goldens: closed forms") {
    // λ ≥ 0: an ordinary texture.
    for (double t : {0.0, 0.25, 0.5, 0.7, 0.99}) {
        CHECK(contour_golden_exact(t, 0.0) == t);
        CHECK(contour_golden_exact(t, 3.5) == t);
        CHECK(contour_golden_shift_add(t, 0.0) == t);
        CHECK(contour_golden_shift_add(t, 1.0) == t);
    }
    // Integer λ < 0: 1 + γ' = 2^γ' = 1, both are (t − 0.5)·2^n + 0.5.
    CHECK(contour_golden_exact(0.55, -2.0) == doctest::Approx(0.7));
    CHECK(contour_golden_shift_add(0.55, -2.0) == doctest::Approx(0.7));
    CHECK(contour_golden_exact(0.45, -3.0) == doctest::Approx(0.1));
    // λ = −1.5: exact slope 2^1.5 = 2.828…, shift-add 2·1.5 = 3.
    CHECK(contour_golden_exact(0.55, -1.5) == doctest::Approx(0.5 + 0.05 * std::sqrt(8.0)));
    CHECK(contour_golden_shift_add(0.55, -1.5) == doctest::Approx(0.65));
    // Clamping.
    CHECK(contour_golden_exact(0.9, -4.0) == 1.0);
    CHECK(contour_golden_shift_add(0.1, -4.0) == 0.0);
    CHECK(contour_golden_shift_add(0.5, -16.0) == 0.5);
    // Layers.
    const auto c = contour_golden_layers(0.25, Rgba8{200, 0, 100, 255}, Rgba8{0, 200, 100, 0});
    CHECK(c[0] == 50.0);
    CHECK(c[1] == 150.0);
    CHECK(c[2] == 100.0);
    CHECK(c[3] == doctest::Approx(63.75));
}

// Every t of the Blend grid (G = 4: 4096 values) × every λ of s5.8 in [−16, +1] (4353 values)
// at the default knobs (frac_bits 12, guard_bits 4).
//
// Bound: at these knobs d = t − 0.5 has 12 = 8 + G fraction bits, so it is exact; the shift
// is exact unless it saturates, and a saturated |D| = 2 > 0.5 gives the same clamped T (0 or
// 1) as the exact one since (1 + γ')·2 ≥ 1; D + γ'·D + 0.5 is exact in s4.24 and rounded once
// to 12 bits. So |T − shift_add_golden| ≤ ½ LSB = 2^-13, inside the target of 1 LSB.
TEST_CASE("contour: exhaustive stage-local sweep at the default knobs") {
    const HardwareConfig cfg = config();
    const ContourUnit unit(cfg);
    const int g = 4;
    const double lsb = std::ldexp(1.0, -12);
    const int nt = 1 << (8 + g);
    double max_err = 0, max_err_exact = 0;
    long bad_lsb = 0, bad_t8 = 0, bad_mono = 0, bad_sign = 0, bad_half = 0, bad_range = 0;
    long samples = 0;
    for (int lr = kLambdaMin; lr <= kLambdaMax; ++lr) {
        const Lambda lam = lambda_raw(lr);
        const double lv = lambda_value(lr);
        double prev = -1;
        for (int k = 0; k < nt; ++k) {
            const double t = grid_t(k, g);
            const ContourOut o = unit.sharpen(grid_blend(k, g), lam);
            const double T = value(o.t);
            ++samples;
            const double err = std::abs(T - contour_golden_shift_add(t, lv));
            max_err = std::max(max_err, err);
            max_err_exact = std::max(max_err_exact, std::abs(T - contour_golden_exact(t, lv)));
            if (err > lsb) ++bad_lsb;
            if (o.t8 != expected_t8(T)) ++bad_t8;
            if (T < prev) ++bad_mono;
            prev = T;
            if (T < 0 || T > 1) ++bad_range;
            // Never wrapped: T is on the same side of 0.5 as t.
            if ((t < 0.5 && T > 0.5) || (t > 0.5 && T < 0.5)) ++bad_sign;
            if (t == 0.5 && T != 0.5) ++bad_half;
        }
    }
    MESSAGE("contour stage-local: " << samples
                                    << " samples, max |T - shift_add golden| = " << max_err / lsb
                                    << " LSB (2^-12); max |T - exact| = " << max_err_exact);
    CHECK(samples == 4096L * 4353L);
    CHECK(bad_lsb == 0);
    CHECK(max_err <= lsb / 2); // the derived bound
    CHECK(bad_t8 == 0);
    CHECK(bad_mono == 0);
    CHECK(bad_range == 0);
    CHECK(bad_sign == 0);
    CHECK(bad_half == 0);
    // The hardware is at most the approximation's gap away from the exact division (plus
    // rounding): (1 + γ')/2^γ' − 1 ≤ 6.15% of |T − 0.5| ≤ 0.5, i.e. ≤ 0.031.
    CHECK(max_err_exact <= 0.5 * (2 / (std::exp(1.0) * std::log(2.0)) - 1) + lsb);
}

// The 1 + γ' ≈ 2^γ' approximation. Where neither golden clamps, (T_sa − 0.5)/(T_ex − 0.5) =
// (1 + γ')·2^-γ'; its maximum over real γ' is at γ' = 1/ln 2 − 1, value 2/(e·ln 2) = 1.0615.
TEST_CASE("contour: shift-add vs exact division, the ~6% approximation") {
    const int g = 4, nt = 1 << (8 + g);
    double max_rel = 0, worst_gamma = 0;
    for (int lr = kLambdaMin; lr < 0; ++lr) {
        const double lv = lambda_value(lr);
        for (int k = 0; k < nt; ++k) {
            const double t = grid_t(k, g);
            if (t == 0.5) continue;
            const double sa = contour_golden_shift_add(t, lv), ex = contour_golden_exact(t, lv);
            if (sa <= 0 || sa >= 1 || ex <= 0 || ex >= 1) continue;
            const double rel = std::abs((sa - 0.5) / (ex - 0.5) - 1);
            if (rel > max_rel) {
                max_rel = rel;
                worst_gamma = -lv - std::floor(-lv);
            }
        }
    }
    const double bound = 2 / (std::exp(1.0) * std::log(2.0)) - 1;           // continuous maximum
    const double at_grid = (1 + 113 / 256.0) * std::exp2(-113 / 256.0) - 1; // γ' = 113/256
    MESSAGE("contour: max relative difference shift-add vs exact division = "
            << 100 * max_rel << "% at gamma' = " << worst_gamma << " (continuous max "
            << 100 * bound << "% at gamma' = " << 1 / std::log(2.0) - 1 << ")");
    CHECK(max_rel < 0.062);
    CHECK(max_rel <= bound + 1e-12);
    CHECK(max_rel == doctest::Approx(at_grid).epsilon(1e-9));
    CHECK(worst_gamma == 113 / 256.0);
    // Integer λ: no approximation at all.
    for (int lr = kLambdaMin; lr < 0; lr += 256)
        for (int k = 0; k < nt; k += 7)
            CHECK(contour_golden_shift_add(grid_t(k, g), lambda_value(lr)) ==
                  contour_golden_exact(grid_t(k, g), lambda_value(lr)));
}

// λ = −1/256 against λ = 0. At λ = 0, T = t exactly (12 = 8 + G bits). At λ = −1/256, n = 0,
// γ' = 1/256: T = round(d·(1 + 1/256) + 0.5) clamped, so |ΔT| ≤ |d|/256 + ½ LSB (clamping to
// [0, 1] only moves T toward t ∈ [0, 1]); with |d| ≤ 0.5, |ΔT| ≤ 2^-9 + 2^-13 ≈ 0.00208.
TEST_CASE("contour: continuity at lambda = 0") {
    const ContourUnit unit(config());
    const int g = 4, nt = 1 << (8 + g);
    const double half_lsb = std::ldexp(1.0, -13);
    double max_d = 0;
    int max_dt8 = 0;
    for (int k = 0; k < nt; ++k) {
        const double t = grid_t(k, g);
        const ContourOut a = unit.sharpen(grid_blend(k, g), lambda_raw(-1));
        const ContourOut b = unit.sharpen(grid_blend(k, g), lambda_raw(0));
        const ContourOut c = unit.sharpen(grid_blend(k, g), lambda_raw(1));
        CHECK(value(b.t) == t);
        CHECK(value(c.t) == t);
        CHECK(!b.magnified);
        CHECK(a.magnified);
        const double d = std::abs(value(a.t) - value(b.t));
        CHECK(d <= std::abs(t - 0.5) / 256 + half_lsb);
        max_d = std::max(max_d, d);
        max_dt8 = std::max(max_dt8, std::abs(int(a.t8) - int(b.t8)));
    }
    MESSAGE("contour: max |T(-1/256) - T(0)| = " << max_d << ", max |dT8| = " << max_dt8);
    CHECK(max_d <= std::ldexp(1.0, -9) + half_lsb);
    CHECK(max_dt8 <= 1);
}

TEST_CASE("contour: lambda >= 0 is an ordinary texture") {
    const ContourUnit unit(config());
    for (int lr : {0, 1, 128, 256, 1000, int(Lambda::highest().raw())})
        for (int k = 0; k < 4096; k += 13) {
            const ContourOut o = unit.sharpen(grid_blend(k, 4), lambda_raw(lr));
            CHECK(value(o.t) == grid_t(k, 4));
            CHECK(o.shift == 0);
        }
}

// λ = −16: n = 16, so any d ≠ 0 (|d| ≥ 2^-12) is shifted to ≥ 16 and must saturate: T exactly
// 0 below the edge, exactly 1 above; a wrapping shifter would scramble the sign.
TEST_CASE("contour: saturation at lambda = -16, never wrapped") {
    const ContourUnit unit(config());
    const Lambda lam = lambda_raw(kLambdaMin);
    CHECK(lam == Lambda::lowest());
    for (int k = 0; k < 4096; ++k) {
        const ContourOut o = unit.sharpen(grid_blend(k, 4), lam);
        CHECK(o.shift == 16);
        CHECK(o.gamma.raw() == 0);
        if (k < 2048) {
            CHECK(o.t.raw() == 0);
            CHECK(o.t8 == 0);
            CHECK(o.delta == ContourDelta::lowest());
        } else if (k > 2048) {
            CHECK(value(o.t) == 1.0);
            CHECK(o.t8 == 255);
            CHECK(o.delta == ContourDelta::highest());
        } else {
            CHECK(value(o.t) == 0.5);
        }
    }
    // Far from the edge at every knob setting and the strongest magnifications; at λ = −16
    // also the nearest t to the edge whose d survives rounding to frac_bits (|d| = 2^-min(f,
    // 8+g) ≥ 2^-16, shifted by 16 to ≥ 1).
    for (int f = 8; f <= 16; ++f)
        for (int g = 0; g <= 8; ++g) {
            CAPTURE(f);
            CAPTURE(g);
            const ContourUnit u(config(f, g));
            for (int lr : {kLambdaMin, kLambdaMin + 1, kLambdaMin + 255, -15 * 256, -12 * 256}) {
                for (int k : {0, 1, 2, 3}) {
                    const int k_lo = k << g, k_hi = (256 << g) - 1 - k;
                    CHECK(u.sharpen(grid_blend(k_lo, g), lambda_raw(lr)).t.raw() == 0);
                    CHECK(value(u.sharpen(grid_blend(k_hi, g), lambda_raw(lr)).t) == 1.0);
                }
                CHECK(value(u.sharpen(grid_blend(128 << g, g), lambda_raw(lr)).t) == 0.5);
            }
            const int step = 1 << (8 + g - std::min(f, 8 + g)); // grid steps per d LSB
            CHECK(u.sharpen(grid_blend((128 << g) - step, g), lam).t.raw() == 0);
            CHECK(value(u.sharpen(grid_blend((128 << g) + step, g), lam).t) == 1.0);
        }
}

// Other knob settings, λ subsampled: monotonic in t, T = 0.5 at t = 0.5, no wrap, and within
// ½ LSB (of frac_bits) of the golden whenever d is exact (frac_bits ≥ 8 + guard_bits).
TEST_CASE("contour: other knob settings") {
    for (int f : {8, 10, 12, 16})
        for (int g : {0, 2, 4, 8}) {
            CAPTURE(f);
            CAPTURE(g);
            const ContourUnit unit(config(f, g));
            const int nt = 1 << (8 + g);
            const int kstep = g == 8 ? 5 : 1;
            const double half_lsb = std::ldexp(1.0, -f - 1);
            long bad_mono = 0, bad_sign = 0, bad_half = 0, bad_err = 0;
            for (int lr = kLambdaMin; lr <= kLambdaMax; lr += 37) {
                double prev = -1;
                for (int k = 0; k < nt; k += kstep) {
                    const double t = grid_t(k, g);
                    const double T = value(unit.sharpen(grid_blend(k, g), lambda_raw(lr)).t);
                    if (T < prev) ++bad_mono;
                    prev = T;
                    if ((t < 0.5 && T > 0.5) || (t > 0.5 && T < 0.5)) ++bad_sign;
                    if (t == 0.5 && T != 0.5) ++bad_half;
                    if (f >= 8 + g &&
                        std::abs(T - contour_golden_shift_add(t, lambda_value(lr))) > half_lsb)
                        ++bad_err;
                }
            }
            CHECK(bad_mono == 0);
            CHECK(bad_sign == 0);
            CHECK(bad_half == 0);
            CHECK(bad_err == 0);
        }
}

TEST_CASE("contour: weights") {
    // round(T·256) with the ninth bit, and T8 = min(255, ·).
    CHECK(ContourUnit::weight(ContourT::from_int(1)).raw() == 256);
    CHECK(ContourUnit::weight8(ContourT::from_int(1)) == 255);
    CHECK(ContourUnit::weight8(ContourT::from_double(0.5)) == 128);
    CHECK(ContourUnit::weight8(ContourT::from_double(0.5 / 256)) == 1); // tie: up
    CHECK(ContourUnit::weight8(ContourT::from_double(0.5 / 256 - 1.0 / 65536)) == 0);
    CHECK(ContourUnit::weight(ContourT::from_double(255.5 / 256)).raw() == 256);
    CHECK(ContourUnit::weight(ContourT::from_double(255.5 / 256 - 1.0 / 65536)).raw() == 255);
    for (int r = 0; r <= 65536; ++r) {
        const ContourT T = ContourT::from_raw(r);
        const int w = int(std::floor(value(T) * 256 + 0.5));
        if (ContourUnit::weight(T).raw() != w) CHECK(ContourUnit::weight(T).raw() == w);
        if (ContourUnit::weight8(T) != std::min(w, 255)) CHECK(ContourUnit::weight8(T) == w);
    }
}

// color = outside + round_half_up(w·(inside − outside)/256), w = round(T·256) ∈ [0, 256].
TEST_CASE("contour: double-layer blend") {
    auto expected = [](int out, int in, int w) {
        return int(std::floor(out + w * (in - out) / 256.0 + 0.5)); // exact in double
    };
    const ContourT zero = ContourT::from_raw(0), one = ContourT::from_int(1);
    std::vector<ContourT> ts;
    for (int w = 0; w <= 256; w += 8) ts.push_back(ContourT::from_raw(w << 8));
    for (int r : {1, 127, 128, 129, 255, 32768, 65279, 65280, 65407, 65408, 65409, 65535})
        ts.push_back(ContourT::from_raw(r));
    long bad_between = 0, bad_formula = 0, bad_golden = 0, bad_ends = 0;
    for (int a = 0; a < 256; ++a)
        for (int b = 0; b < 256; b += 4) {
            const Rgba8 outside{std::uint8_t(a), std::uint8_t(a), std::uint8_t(255 - a),
                                std::uint8_t(a)};
            const Rgba8 inside{std::uint8_t(b), std::uint8_t(b + 1), std::uint8_t(b + 2),
                               std::uint8_t(b + 3)};
            if (ContourUnit::blend_layers(zero, inside, outside) != outside) ++bad_ends;
            if (ContourUnit::blend_layers(one, inside, outside) != inside) ++bad_ends;
            for (const ContourT& T : ts) {
                const Rgba8 c = ContourUnit::blend_layers(T, inside, outside);
                const int w = int(std::floor(value(T) * 256 + 0.5));
                const auto gold = contour_golden_layers(value(T), inside, outside);
                for (int i = 0; i < 4; ++i) {
                    const int lo = std::min(inside[i], outside[i]);
                    const int hi = std::max(inside[i], outside[i]);
                    if (c[i] < lo || c[i] > hi) ++bad_between;
                    if (c[i] != expected(outside[i], inside[i], w)) ++bad_formula;
                    // Rounding ½ plus the weight's rounding ½/256 times |in − out| ≤ 255.
                    if (std::abs(c[i] - gold[i]) > 0.5 + 0.5 * 255 / 256.0) ++bad_golden;
                }
            }
        }
    CHECK(bad_ends == 0);
    CHECK(bad_between == 0);
    CHECK(bad_formula == 0);
    CHECK(bad_golden == 0);
    // The largest weight below saturation must not overshoot: w = 255 of 0 → 255 gives 254.
    const ContourT w255 = ContourT::from_raw(255 << 8);
    CHECK(ContourUnit::blend_layers(w255, Rgba8{255, 255, 255, 255}, Rgba8{0, 0, 0, 0}) ==
          Rgba8{254, 254, 254, 254});
    CHECK(ContourUnit::blend_layers(w255, Rgba8{0, 0, 0, 0}, Rgba8{255, 255, 255, 255}) ==
          Rgba8{1, 1, 1, 1});
    // Through compute(): far inside / outside at λ = −16, and the edge.
    const ContourUnit unit(config());
    const Rgba8 in{10, 200, 30, 255}, out{250, 20, 90, 0};
    CHECK(unit.compute(grid_blend(100, 4), lambda_raw(kLambdaMin), in, out).color == out);
    CHECK(unit.compute(grid_blend(4000, 4), lambda_raw(kLambdaMin), in, out).color == in);
    const ContourOut e = unit.compute(grid_blend(2048, 4), lambda_raw(-700), in, out);
    CHECK(e.t8 == 128);
    CHECK(e.color == Rgba8{130, 110, 60, 128}); // out + (in − out)/2, ties up
}

// A 1D distance-like glyph profile: t(x) = clamp(0.5 + dist/1.5, 0, 1) at texel centres
// i + 0.5 (dist = i + 0.5 − x_edge, in texels), stored as 8-bit texels min(255, round(t·256)),
// linearly interpolated at magnification M (Ps = 1/M texels per pixel, λ = −log2 M) and
// passed through the unit, for 32 sub-texel edge positions.
//
// Width, measured on the profile T(q) sampled every 1/32 pixel (q in pixels, x = q/M; the
// interpolated t truncated to the Blend grid): the distance from the first sample with T > 0
// to the first with T = 1 (the 0 → 1 width), and (q(T = 0.95) − q(T = 0.05))/0.9.
// Expected: across the edge the interpolated t has slope 1/1.5 per texel when both texels next
// to the edge lie on the ramp (edge 0.25 … 0.75 texel from the texel centre before it), down to
// 1/2 when the edge sits on a texel centre and the neighbours are clamped; the unit steepens it
// by M (exactly, M a power of two), so T's ramp is 1.5 … 2 pixels at every M. For M not a power
// of two the shift-add gain exceeds M by up to 6.15%: down to 1.5/1.0615 = 1.41 pixels.
// Slack 0.1 px: the 1/32 px sampling; the Blend LSB 2^-12 (T moves by M·2^-12 per LSB at a
// slope ≥ 1/2 per pixel, so ≤ 2^-11·M ≤ 0.031 px per crossing at M = 64); 8-bit texels.
// Also at the pixel centres themselves, with an 8-bit interpolation weight and guard bits
// truncated as the trilinear unit does: the number of pixels with 0 < T < 1 is 1 or 2.
TEST_CASE("contour: edge width on a synthetic 1D profile") {
    const ContourUnit unit(config());
    const int g = 4, ntex = 40, sub = 32;
    std::ostringstream report;
    for (int M : {2, 3, 4, 5, 8, 12, 16, 32, 48, 64}) {
        const Lambda lam = Lambda::from_double(-std::log2(double(M)));
        double w_min = 1e9, w_max = 0, w90_min = 1e9, w90_max = 0, plain_min = 1e9;
        int c_min = 1 << 30, c_max = 0;
        for (int phase = 0; phase < 32; ++phase) {
            const double xe = 20 + phase / 32.0; // the edge, in texels
            std::vector<int> texel(ntex);
            for (int i = 0; i < ntex; ++i) {
                const double t = std::clamp(0.5 + (i + 0.5 - xe) / 1.5, 0.0, 1.0);
                texel[i] = std::min(255, int(std::floor(t * 256 + 0.5)));
            }
            // Blend raw (u8.8) at texel coordinate x, with weight α in 1/256 units (≤ 256).
            auto blend_at = [&](double u, double alpha256) {
                const int i0 = int(std::floor(u));
                const int a = texel[i0], b = texel[i0 + 1];
                const double v = a * 256 + alpha256 * (b - a); // 1/256 units
                return Blend::from_raw(i128(std::floor(v / (1 << (8 - g)))) << (8 - g));
            };
            // Dense profile around the edge, q in pixels.
            std::vector<double> T, plain;
            const int q0 = int((xe - 3) * M * sub), q1 = int((xe + 3) * M * sub);
            for (int q = q0; q <= q1; ++q) {
                const double u = double(q) / (M * sub) - 0.5;
                const Blend b = blend_at(u, (u - std::floor(u)) * 256);
                T.push_back(value(unit.sharpen(b, lam).t));
                plain.push_back(b.to_double() / 256);
            }
            auto first = [&](const std::vector<double>& f, auto pred) {
                for (std::size_t i = 0; i < f.size(); ++i)
                    if (pred(f[i])) return double(i) / sub;
                return -1e9;
            };
            auto crossing = [&](const std::vector<double>& f, double level) {
                for (std::size_t i = 1; i < f.size(); ++i)
                    if (f[i - 1] < level && f[i] >= level)
                        return (double(i - 1) + (level - f[i - 1]) / (f[i] - f[i - 1])) / sub;
                return -1e9;
            };
            const double w = first(T, [](double x) { return x >= 1; }) -
                             first(T, [](double x) { return x > 0; });
            const double w90 = (crossing(T, 0.95) - crossing(T, 0.05)) / 0.9;
            const double wp = (crossing(plain, 0.95) - crossing(plain, 0.05)) / 0.9;
            // Pixel centres, 8-bit weight.
            int count = 0;
            for (int p = 0; p < (ntex - 2) * M; ++p) {
                const double u = (p + 0.5) / M;
                const int alpha = int(std::floor((u - std::floor(u)) * 256));
                const double T_p = value(unit.sharpen(blend_at(u, alpha), lam).t);
                count += T_p > 0 && T_p < 1;
            }
            w_min = std::min(w_min, w);
            w_max = std::max(w_max, w);
            w90_min = std::min(w90_min, w90);
            w90_max = std::max(w90_max, w90);
            plain_min = std::min(plain_min, wp);
            c_min = std::min(c_min, count);
            c_max = std::max(c_max, count);
        }
        report << "  M=" << M << ": 0->1 width " << w_min << " .. " << w_max << " px, "
               << "(5%..95%)/0.9 width " << w90_min << " .. " << w90_max
               << " px, pixels with 0<T<1: " << c_min << " .. " << c_max
               << "; without the unit >= " << plain_min << " px\n";
        CAPTURE(M);
        const bool pow2 = (M & (M - 1)) == 0;
        const double lo = (pow2 ? 1.5 : 1.5 / 1.0615) - 0.1, hi = 2.0 + 0.1;
        CHECK(w_min >= lo);
        CHECK(w_max <= hi);
        CHECK(w90_min >= lo);
        CHECK(w90_max <= hi);
        CHECK(c_min >= 1);
        CHECK(c_max <= 2);
        CHECK(plain_min >= 1.4 * M); // without the unit the edge blurs with M: 1.5…2 texels
    }
    MESSAGE("contour edge width (1D profile, ramp 1.5 texels, 32 edge positions):\n"
            << report.str());
}

// The knobs of point 3: the stage's λ input (contour.rule) and the reading of γ'
// (contour.gamma), on hand-computed values.
TEST_CASE("contour: the stage's λ is the paper's by default, λ − 1 with contour.rule = footprint") {
    // The LOD's λ is log2 of F·(the pixel's footprint), F = 2 (lod.footprint = paper) or 1
    // (vulkan); the paper's λ is log2 of 2·footprint. The offset is what is subtracted.
    const auto offset = [](int footprint, int rule) {
        HardwareConfig c;
        c.lod_footprint = footprint;
        c.contour_rule = rule;
        return contour_input_offset(c).to_double();
    };
    CHECK(offset(1, 0) == 0.0);  // paper diameter, paper rule: λ itself
    CHECK(offset(0, 0) == -1.0); // Vulkan's λ is one level below the paper's
    CHECK(offset(1, 1) == 1.0);  // the footprint rule: Ps = Ø/2
    CHECK(offset(0, 1) == 0.0);
    CHECK(HardwareConfig{}.contour_rule == 0);
    CHECK(HardwareConfig{}.contour_gamma == 0);
}

TEST_CASE("contour: γ' as the fraction of log2 Ps or as the linear mantissa, by hand") {
    // t = 144/256 = 0.5625 (d = 1/16), λ = −1.5: n = 1, f = 0.5.
    //   log2_fraction: γ' = 0.5, T = 0.5 + (1/8)·1.5 = 0.6875 exactly (raw u1.16 45056);
    //   linear: γ' = round(2^16·(√2 − 1)) / 2^16 = 27146/65536, T = 0.5 + (1/8)·(1 + γ') =
    //   0.6767768…, rounded to 12 bits: 2772/4096 (raw 44352); the division gives
    //   0.5 + √2/8 = 0.6767767….
    const Blend t = Blend::from_raw(144 << 8);
    const Lambda lam = Lambda::from_raw(-384);
    HardwareConfig lin = config();
    lin.contour_gamma = 1;
    const ContourUnit log_unit(config()), lin_unit(lin);
    const ContourOut a = log_unit.sharpen(t, lam), b = lin_unit.sharpen(t, lam);
    CHECK(a.t.raw() == 45056);
    CHECK(a.gamma.raw() == 32768);
    CHECK(b.t.raw() == 44352);
    CHECK(b.gamma.raw() == 27146);
    for (const ContourOut& o : {a, b}) {
        CHECK(o.shift == 1);
        CHECK(o.magnified);
        CHECK(o.lambda.raw() == -384);
        CHECK(o.delta.raw() == 2 * 4096); // (t − 0.5) << 1 = 1/8, s2.16
    }
    CHECK(lin_unit.gamma_table().size() == 256);
    CHECK(lin_unit.gamma_table()[0] == 0);
    CHECK(lin_unit.gamma_table()[128] == 27146);
    CHECK(lin_unit.gamma_table()[255] == 65182); // round(2^16·(2^(255/256) − 1)) = 65181.59
    CHECK(log_unit.gamma_table().empty());
    CHECK(contour_golden_shift_add(0.5625, -1.5, ContourGammaReading::Linear) ==
          doctest::Approx(0.5 + std::sqrt(2.0) / 8).epsilon(1e-15));
    CHECK(contour_golden_shift_add(0.5625, -1.5) == 0.6875);
}

// Every t of the Blend grid × every λ in [−16, +1] with γ' = the linear mantissa. Bound: d and
// the shift are exact (as in the sweep above), γ' is 2^f − 1 within half its LSB (2^-17), so
// where T does not clamp |T − 0.5| = |D|·(1 + γ') ≤ 0.5 is off by ≤ |D|·2^-17 ≤ 2^-18 before
// the one rounding to 12 bits (≤ 2^-13): |T − exact division| ≤ 2^-13 + 2^-18 < 1 LSB.
// (A clamp only moves T and the division toward the same bound.) The log2_fraction reading
// is up to 0.031 off (the sweep above); the measured maxima go to docs/stage_contour.md.
TEST_CASE("contour: exhaustive sweep of the linear γ': the shift-add is the division") {
    HardwareConfig cfg = config();
    cfg.contour_gamma = 1;
    const ContourUnit unit(cfg);
    const int g = 4, nt = 1 << (8 + g);
    const double lsb = std::ldexp(1.0, -12);
    double max_exact = 0, max_local = 0;
    long samples = 0, bad_mono = 0;
    for (int lr = kLambdaMin; lr <= kLambdaMax; ++lr) {
        const double lv = lambda_value(lr);
        double prev = -1;
        for (int k = 0; k < nt; ++k) {
            const double t = grid_t(k, g);
            const double T = value(unit.sharpen(grid_blend(k, g), lambda_raw(lr)).t);
            ++samples;
            max_exact = std::max(max_exact, std::abs(T - contour_golden_exact(t, lv)));
            max_local = std::max(max_local, std::abs(T - contour_golden_shift_add(
                                                             t, lv, ContourGammaReading::Linear)));
            if (T < prev) ++bad_mono;
            prev = T;
        }
    }
    MESSAGE("contour linear gamma': " << samples << " samples, max |T - exact division| = "
                                      << max_exact << " (" << max_exact / lsb << " LSB)");
    CHECK(samples == 4096L * 4353L);
    CHECK(max_exact <= std::ldexp(1.0, -13) + std::ldexp(1.0, -18));
    CHECK(std::abs(max_local - max_exact) < 1e-12); // the linear golden is the division
    CHECK(bad_mono == 0);
}
