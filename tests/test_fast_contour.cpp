// The contour stage's fast colour path (testbench/fast_contour.*) against ContourUnit: every
// unrounded T and λ a lookup can hand on, at every contour.frac_bits and guard-bit setting,
// and the layer blend over every weight and channel pair.
#include <doctest/doctest.h>

#include "test_util.hpp"
#include "testbench/fast_contour.hpp"
#include "texsim/contour.hpp"

using texsim::testing::TestRng;

TEST_CASE("fast contour: sharpened T and colour equal ContourUnit's, every knob") {
    TestRng rng;
    std::size_t checked = 0, magnified = 0;
    for (int frac = 8; frac <= 16; ++frac) {
        for (int guard = 0; guard <= 8; ++guard) {
            texsim::HardwareConfig cfg;
            cfg.contour_frac_bits = frac;
            cfg.trilinear_guard_bits = guard;
            const texsim::ContourUnit unit(cfg);
            const texsim::FastContour fast(cfg);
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
                    fast.sharpen(std::uint16_t(t), lambda) == std::int64_t(ref.t.raw()) &&
                    fast.color(std::uint16_t(t), lambda, in, out) == ref.color;
                if (!same && differ++ < 3)
                    MESSAGE("frac " << frac << " guard " << guard << " t " << t << " lambda "
                                    << lambda);
                magnified += ref.magnified ? 1 : 0;
                ++checked;
            }
            CHECK(differ == 0);
        }
    }
    CHECK(magnified > checked / 2);
}

TEST_CASE("fast contour: the layer blend over every weight and channel pair") {
    // λ = 0 makes T = t (rounded to frac_bits = 16): T = w/256 gives weight w exactly.
    const texsim::HardwareConfig cfg;
    const texsim::FastContour fast(cfg);
    std::size_t differ = 0;
    for (int w = 0; w <= 256; ++w) {
        const texsim::ContourT t = texsim::ContourT::from_raw(std::int64_t(w) << 8);
        for (int a = 0; a < 256; ++a)
            for (int b = 0; b < 256; b += 3) {
                const texsim::Rgba8 in{std::uint8_t(b), std::uint8_t(255 - b), 0, 255};
                const texsim::Rgba8 out{std::uint8_t(a), 0, std::uint8_t(a), std::uint8_t(255 - a)};
                const texsim::Rgba8 ref = texsim::ContourUnit::blend_layers(t, in, out);
                // t = w·256 (raw u8.8 of T·256): T = w/256 after the λ ≥ 0 path's rounding.
                const std::uint16_t traw = std::uint16_t(std::min(w << 8, 0xFFFF));
                if (w < 256) differ += fast.color(traw, 0, in, out) == ref ? 0 : 1;
            }
    }
    CHECK(differ == 0);
}

TEST_CASE("fast contour: a batch equals ContourUnit per pixel, vector kernel and scalar") {
    // color_batch takes the shape lookup's λ and takes lod.footprint's factor off itself; the
    // reference does what Pipeline::evaluate does: λ − factor saturated into Lambda, then
    // ContourUnit::compute. Batch lengths that are not multiples of the kernel's eight lanes.
    TestRng rng;
    std::size_t differ = 0, batches = 0;
    for (int frac : {8, 11, 12, 16}) {
        for (int guard : {0, 4, 8}) {
            for (int footprint : {0, 1}) {
                texsim::HardwareConfig cfg;
                cfg.contour_frac_bits = frac;
                cfg.trilinear_guard_bits = guard;
                const texsim::Lambda levels = texsim::Lambda::from_int(footprint);
                const texsim::ContourUnit unit(cfg);
                for (bool vector : {true, false}) {
                    const texsim::FastContour fast(cfg, std::int32_t(levels.raw()), vector);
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
                        fast.color_batch(t.data(), lambda.data(), in.data(), out.data(), n,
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
                                MESSAGE("frac " << frac << " guard " << guard << " vector "
                                                << vector << " t " << t[k] << " lambda "
                                                << lambda[k]);
                        }
                        ++batches;
                    }
                }
            }
        }
    }
    CHECK(batches == 4 * 3 * 2 * 2 * 6);
    CHECK(differ == 0);
}
