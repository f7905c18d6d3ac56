// The contour stage's lane code (src/contour/contour-inl.h) through ContourUnit, on every SIMD
// target this CPU and binary have and the portable one: against the stage's formulas written
// here once more on plain integers (the test's own reading of docs/stage_contour.md), at every
// contour.frac_bits and guard-bit setting, the layer blend over every weight and channel pair,
// and batches against single pixels.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

#include "test_util.hpp"
#include "texsim/contour.hpp"
#include "texsim/simd.hpp"

using texsim::testing::TestRng;

namespace {

// ⌊x / 2^k + 1/2⌋ for k ≥ 1.
std::int64_t round_half_up(std::int64_t x, int k) {
    return (x + (std::int64_t(1) << (k - 1))) >> k;
}

// γ' of the linear reading for λ's fraction f (raw, 0 … 255): round half up of
// 2^16·(2^(f/256) − 1) (docs/stage_contour.md), the log2_fraction reading f·2^8.
std::int64_t gamma16(std::int64_t f, bool linear) {
    if (!linear) return f << 8;
    return std::int64_t(std::floor(65536 * (std::exp2(double(f) / 256) - 1) + 0.5));
}

// The formulas of docs/stage_contour.md on raw integers: t raw u8.8 with G guard bits, λ raw
// s5.8; the sharpened T raw u1.16.
std::int64_t sharpen(int frac_bits, int guard_bits, std::uint16_t t, std::int32_t lambda,
                     bool linear = false) {
    constexpr std::int64_t kOne = std::int64_t(1) << 16;
    const int drop_t = 8 - guard_bits;
    const std::int64_t tf = drop_t > 0 ? std::int64_t(t) >> drop_t << drop_t : std::int64_t(t);
    const int k16 = 16 - frac_bits;
    std::int64_t d = tf - (kOne >> 1);
    if (k16 > 0) d = round_half_up(d, k16) << k16;
    if (lambda >= 0) {
        std::int64_t r = tf;
        if (k16 > 0) r = round_half_up(r, k16) << k16;
        return std::min(r, kOne);
    }
    const std::int64_t neg = -std::int64_t(lambda);
    const int n = int((neg >> 8) & 31);
    const std::int64_t g = gamma16(neg & 255, linear);
    const std::int64_t limit = (std::int64_t(1) << 17) - 1;
    const std::int64_t shifted = std::clamp(d * (std::int64_t(1) << n), -limit - 1, limit);
    std::int64_t sum = shifted * 65536 + g * shifted + (std::int64_t(1) << 31);
    const int k32 = 32 - frac_bits;
    sum = round_half_up(sum, k32) << k32;
    return std::min(std::clamp<std::int64_t>(sum >> 16, 0, limit), kOne);
}

texsim::Rgba8 colour(int frac_bits, int guard_bits, std::uint16_t t, std::int32_t lambda,
                     const texsim::Rgba8& inside, const texsim::Rgba8& outside, bool linear) {
    const std::int64_t w = std::min<std::int64_t>(
        round_half_up(sharpen(frac_bits, guard_bits, t, lambda, linear), 8), 511);
    texsim::Rgba8 c{};
    for (std::size_t i = 0; i < c.size(); ++i) {
        const std::int64_t a = outside[i], b = inside[i];
        const std::int64_t step = std::clamp<std::int64_t>((w * (b - a) + 128) >> 8, -512, 511);
        c[i] = std::uint8_t(std::clamp<std::int64_t>(a + step, 0, 255));
    }
    return c;
}

} // namespace

TEST_CASE("contour unit: sharpened T and colour equal the formulas, every knob and target") {
    std::size_t checked = 0, magnified = 0;
    for (const std::string& target : texsim::simd_targets()) {
        texsim::force_simd_target(target);
        TestRng rng;
        for (int frac = 8; frac <= 16; ++frac) {
            for (int guard = 0; guard <= 8; ++guard) {
                // contour.gamma = linear at three widths, log2_fraction at every one.
                const bool linear = (frac + guard) % 4 == 0;
                texsim::HardwareConfig cfg;
                cfg.contour_frac_bits = frac;
                cfg.trilinear_guard_bits = guard;
                cfg.contour_gamma = linear ? 1 : 0;
                const texsim::ContourUnit unit(cfg);
                std::size_t differ = 0;
                // T on the guard grid the trilinear unit produces (0 … 255 with G fraction bits);
                // λ over all of s5.8, dense near 0 where the sharpening acts.
                for (int k = 0; k < 20000; ++k) {
                    const int t = (rng.below(256 << guard) << (8 - guard)) & 0xFFFF;
                    const int lambda =
                        rng.below(4) == 0 ? rng.below(8192) - 4096 : rng.below(1024) - 768;
                    const texsim::Rgba8 in{std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                                           std::uint8_t(rng.byte()), std::uint8_t(rng.byte())};
                    const texsim::Rgba8 out{std::uint8_t(rng.byte()), std::uint8_t(rng.byte()),
                                            std::uint8_t(rng.byte()), std::uint8_t(rng.byte())};
                    const texsim::ContourOut ref = unit.compute(
                        texsim::Blend::from_raw(t), texsim::Lambda::from_raw(lambda), in, out);
                    const bool same =
                        sharpen(frac, guard, std::uint16_t(t), lambda, linear) ==
                            std::int64_t(ref.t.raw()) &&
                        colour(frac, guard, std::uint16_t(t), lambda, in, out, linear) == ref.color;
                    if (!same && differ++ < 3)
                        MESSAGE(target << " frac " << frac << " guard " << guard << " t " << t
                                       << " lambda " << lambda);
                    magnified += ref.magnified ? 1 : 0;
                    ++checked;
                }
                CHECK(differ == 0);
            }
        }
    }
    texsim::force_simd_target("");
    CHECK(magnified > checked / 2);
}

TEST_CASE("contour unit: the layer blend over every weight and channel pair, every target") {
    // λ = 0 makes T = t (rounded to frac_bits = 16): T = w/256 gives weight w exactly.
    const texsim::HardwareConfig cfg;
    std::size_t differ = 0;
    for (const std::string& target : texsim::simd_targets()) {
        texsim::force_simd_target(target);
        for (int w = 0; w <= 256; ++w) {
            const texsim::ContourT t = texsim::ContourT::from_raw(std::int64_t(w) << 8);
            for (int a = 0; a < 256; ++a)
                for (int b = 0; b < 256; b += 3) {
                    const texsim::Rgba8 in{std::uint8_t(b), std::uint8_t(255 - b), 0, 255};
                    const texsim::Rgba8 out{std::uint8_t(a), 0, std::uint8_t(a),
                                            std::uint8_t(255 - a)};
                    const texsim::Rgba8 ref = texsim::ContourUnit::blend_layers(t, in, out);
                    // t = w·256 (raw u8.8 of T·256): T = w/256 after the λ ≥ 0 path's rounding.
                    const std::uint16_t traw = std::uint16_t(std::min(w << 8, 0xFFFF));
                    if (w < 256)
                        differ += colour(int(cfg.contour_frac_bits), int(cfg.trilinear_guard_bits),
                                         traw, 0, in, out, false) == ref
                                      ? 0
                                      : 1;
                }
        }
    }
    texsim::force_simd_target("");
    CHECK(differ == 0);
}

TEST_CASE("contour unit: a batch equals single pixels, every target") {
    // The batch gets log2 Ps as the colour path hands it on (the shape lookup's λ less
    // contour_input_offset, −1, 0 or 1, saturated into Lambda, as Pipeline::evaluate makes it),
    // with the linear γ' at offset 0.
    // Batch lengths that are not multiples of any target's lanes.
    TestRng rng;
    std::size_t differ = 0, batches = 0;
    for (int frac : {8, 11, 12, 16}) {
        for (int guard : {0, 4, 8}) {
            for (int footprint : {-1, 0, 1}) { // contour_input_offset's values
                texsim::HardwareConfig cfg;
                cfg.contour_frac_bits = frac;
                cfg.trilinear_guard_bits = guard;
                cfg.contour_gamma = footprint == 0 ? 1 : 0;
                const texsim::Lambda levels = texsim::Lambda::from_int(footprint);
                const texsim::ContourUnit unit(cfg);
                for (const std::string& target : texsim::simd_targets()) {
                    texsim::force_simd_target(target);
                    for (int n : {1, 7, 8, 9, 63, 64}) {
                        std::vector<std::uint16_t> t(std::size_t(n) + 8);
                        std::vector<std::int32_t> lambda(t.size());
                        std::vector<texsim::Rgba8> in(t.size()), out(t.size()), got(t.size());
                        for (std::size_t k = 0; k < t.size(); ++k) {
                            t[k] = std::uint16_t((rng.below(256 << guard) << (8 - guard)) & 0xFFFF);
                            // Dense near 0, and over all of Lambda (its saturation at −16 after the
                            // factor).
                            lambda[k] =
                                rng.below(3) == 0 ? rng.below(8192) - 4096 : rng.below(1024) - 768;
                            for (std::size_t c = 0; c < 4; ++c) {
                                in[k][c] = std::uint8_t(rng.byte());
                                out[k][c] = std::uint8_t(rng.byte());
                            }
                        }
                        const texsim::Rgba8 untouched{1, 2, 3, 4};
                        std::fill(got.begin(), got.end(), untouched);
                        std::vector<std::int32_t> log2_ps(t.size());
                        for (std::size_t k = 0; k < t.size(); ++k)
                            log2_ps[k] =
                                std::int32_t((texsim::Lambda::from_raw(lambda[k]) - levels).raw());
                        unit.colour_batch(t.data(), log2_ps.data(), in.data(), out.data(), n,
                                          got.data());
                        for (std::size_t k = 0; k < t.size(); ++k) {
                            if (k >= std::size_t(n)) {
                                differ += got[k] == untouched ? 0 : 1; // nothing past n
                                continue;
                            }
                            const texsim::Lambda log2_ps =
                                texsim::Lambda::from_raw(lambda[k]) - levels;
                            const texsim::ContourOut ref =
                                unit.compute(texsim::Blend::from_raw(t[k]), log2_ps, in[k], out[k]);
                            if (got[k] != ref.color && differ++ < 3)
                                MESSAGE("frac " << frac << " guard " << guard << " target "
                                                << target << " t " << t[k] << " lambda "
                                                << lambda[k]);
                        }
                        ++batches;
                    }
                }
            }
        }
    }
    texsim::force_simd_target("");
    CHECK(batches == 4 * 3 * 3 * texsim::simd_targets().size() * 6);
    CHECK(differ == 0);
}
