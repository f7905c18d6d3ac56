#include "testbench/fast_contour.hpp"

#include <algorithm>

#include "testbench/avx512.hpp"
#include "testbench/fast_sampler.hpp"
#include "texsim/lod.hpp"

namespace texsim {

namespace {

// ⌊x / 2^k + 1/2⌋ for k ≥ 1 (round half up, as detail::drop_bits).
std::int64_t round_half_up(std::int64_t x, int k) {
    return (x + (std::int64_t(1) << (k - 1))) >> k;
}

constexpr std::int64_t kOne = std::int64_t(1) << 16;            // 1.0 in ContourT (u1.16)
constexpr std::int64_t kDeltaMax = (std::int64_t(1) << 17) - 1; // ContourDelta's s2.16 top
constexpr std::int64_t kLambdaMin = std::int64_t(Lambda::raw_min);
constexpr std::int64_t kLambdaMax = std::int64_t(Lambda::raw_max);

} // namespace

FastContour::FastContour(const HardwareConfig& cfg, std::int32_t footprint_levels,
                         bool allow_vector)
    : frac_bits_(int(cfg.contour_frac_bits)), guard_bits_(int(cfg.trilinear_guard_bits)),
      footprint_levels_(footprint_levels), vector_(allow_vector && FastSampler::cpu_has_avx512()) {}

std::int64_t FastContour::sharpen(std::uint16_t t, std::int32_t lambda) const {
    // ContourUnit::sharpen in raw integers; the comments name the Fixed formats it uses.
    const int drop_t = 8 - guard_bits_; // t/256 as u0.16, its 8 + G meaningful bits
    const std::int64_t tf = drop_t > 0 ? std::int64_t(t) >> drop_t << drop_t : std::int64_t(t);
    const int k16 = 16 - frac_bits_;   // ContourDelta, ContourT: 16 fraction bits
    std::int64_t d = tf - (kOne >> 1); // t − 0.5, s2.16
    if (k16 > 0) d = round_half_up(d, k16) << k16;
    if (lambda >= 0) {
        std::int64_t r = tf;
        if (k16 > 0) r = round_half_up(r, k16) << k16;
        return std::min(r, kOne);
    }
    const std::int64_t neg = -std::int64_t(lambda); // −λ, 8 fraction bits
    const int n = int((neg >> 8) & 31);             // ShiftCount: ⌊−λ⌋
    const std::int64_t g = neg & 255;               // ContourGamma: frac(−λ)
    const std::int64_t shifted = std::clamp(d * (std::int64_t(1) << n), -kDeltaMax - 1, kDeltaMax);
    // D + γ'·D + 0.5 in s4.24, rounded half up to frac_bits, into u1.16 saturating.
    std::int64_t sum = shifted * 256 + g * shifted + (std::int64_t(1) << 23);
    const int k24 = 24 - frac_bits_;
    sum = round_half_up(sum, k24) << k24;
    const std::int64_t tt = std::clamp<std::int64_t>(sum >> 8, 0, (std::int64_t(1) << 17) - 1);
    return std::min(tt, kOne);
}

Rgba8 FastContour::color(std::uint16_t t, std::int32_t lambda, const Rgba8& inside,
                         const Rgba8& outside) const {
    // ContourUnit::blend_layers: the weight round(T·256) in u1.8, one rounding per channel.
    const std::int64_t w = std::min<std::int64_t>(round_half_up(sharpen(t, lambda), 8), 511);
    Rgba8 c{};
    for (std::size_t i = 0; i < c.size(); ++i) {
        const std::int64_t a = outside[i], b = inside[i];
        const std::int64_t step = std::clamp<std::int64_t>((w * (b - a) + 128) >> 8, -512, 511);
        c[i] = std::uint8_t(std::clamp<std::int64_t>(a + step, 0, 255));
    }
    return c;
}

std::int32_t FastContour::log2_footprint(std::int32_t lookup_lambda) const {
    return std::int32_t(std::clamp<std::int64_t>(
        std::int64_t(lookup_lambda) - std::int64_t(footprint_levels_), kLambdaMin, kLambdaMax));
}

void FastContour::color_batch(const std::uint16_t* t, const std::int32_t* lookup_lambda,
                              const Rgba8* inside, const Rgba8* outside, int n, Rgba8* dst) const {
    const int done = vector_ ? color_avx512(t, lookup_lambda, inside, outside, n, dst) : 0;
    for (int k = done; k < n; ++k)
        dst[k] = color(t[k], log2_footprint(lookup_lambda[k]), inside[k], outside[k]);
}

#if defined(__x86_64__)

#define TEXSIM_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw,avx512vl")))

namespace {

using V = __m512i;

TEXSIM_AVX512 inline V splat(std::int64_t x) {
    return _mm512_set1_epi64(x);
}

// round_half_up per lane (arithmetic shift), for a uniform 1 ≤ k ≤ 63.
TEXSIM_AVX512 inline V round_half_up(V x, int k) {
    return _mm512_srav_epi64(_mm512_add_epi64(x, splat(std::int64_t(1) << (k - 1))), splat(k));
}

TEXSIM_AVX512 inline V clamp(V x, std::int64_t lo, std::int64_t hi) {
    return _mm512_min_epi64(_mm512_max_epi64(x, splat(lo)), splat(hi));
}

} // namespace

// The scalar sharpen() and color() lane for lane: eight pixels in the 64-bit lanes for the
// sharpening, their 32 channels in two registers of 32-bit lanes for the blend.
TEXSIM_AVX512 int FastContour::color_avx512(const std::uint16_t* t,
                                            const std::int32_t* lookup_lambda, const Rgba8* inside,
                                            const Rgba8* outside, int n, Rgba8* dst) const {
    const int drop_t = 8 - guard_bits_, k16 = 16 - frac_bits_, k24 = 24 - frac_bits_;
    // Pixel p's weight into the four 32-bit lanes of its channels (p = 0 … 3 of a register).
    const V spread = _mm512_set_epi32(3, 3, 3, 3, 2, 2, 2, 2, 1, 1, 1, 1, 0, 0, 0, 0);
    const V four = _mm512_set1_epi32(4);
    const int groups = n / 8;
    for (int g = 0; g < groups; ++g) {
        const int first = 8 * g;
        V tf = _mm512_cvtepu16_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(t + first)));
        if (drop_t > 0) tf = _mm512_sllv_epi64(_mm512_srlv_epi64(tf, splat(drop_t)), splat(drop_t));
        const V lambda =
            clamp(_mm512_sub_epi64(_mm512_cvtepi32_epi64(_mm256_loadu_si256(
                                       reinterpret_cast<const __m256i*>(lookup_lambda + first))),
                                   splat(footprint_levels_)),
                  kLambdaMin, kLambdaMax);
        V d = _mm512_sub_epi64(tf, splat(kOne >> 1));
        V r = tf;
        if (k16 > 0) {
            d = _mm512_sllv_epi64(round_half_up(d, k16), splat(k16));
            r = _mm512_sllv_epi64(round_half_up(r, k16), splat(k16));
        }
        const V at_least_one = _mm512_min_epi64(r, splat(kOne)); // λ ≥ 0
        // λ < 0: shift by ⌊−λ⌋ (a left shift of a negative D multiplies it, |D| < 2^17, n < 32).
        const V neg = _mm512_sub_epi64(_mm512_setzero_si512(), lambda);
        const V count = _mm512_and_si512(_mm512_srai_epi64(neg, 8), splat(31));
        const V gamma = _mm512_and_si512(neg, splat(255));
        const V shifted = clamp(_mm512_sllv_epi64(d, count), -kDeltaMax - 1, kDeltaMax);
        V sum = _mm512_add_epi64(
            _mm512_add_epi64(_mm512_slli_epi64(shifted, 8), _mm512_mullo_epi64(gamma, shifted)),
            splat(std::int64_t(1) << 23));
        sum = _mm512_sllv_epi64(round_half_up(sum, k24), splat(k24));
        const V below_one = _mm512_min_epi64(
            clamp(_mm512_srai_epi64(sum, 8), 0, (std::int64_t(1) << 17) - 1), splat(kOne));
        const __mmask8 minified = _mm512_cmpge_epi64_mask(lambda, _mm512_setzero_si512());
        const V sharp = _mm512_mask_blend_epi64(minified, below_one, at_least_one);
        const V w64 = _mm512_min_epi64(round_half_up(sharp, 8), splat(511));
        const V w32 = _mm512_castsi256_si512(_mm512_cvtepi64_epi32(w64));
        for (int half = 0; half < 2; ++half) {
            const int p = first + 4 * half;
            const V w =
                _mm512_permutexvar_epi32(half ? _mm512_add_epi32(spread, four) : spread, w32);
            const V a = _mm512_cvtepu8_epi32(
                _mm_loadu_si128(reinterpret_cast<const __m128i*>(outside + p)));
            const V b =
                _mm512_cvtepu8_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(inside + p)));
            V step =
                _mm512_srai_epi32(_mm512_add_epi32(_mm512_mullo_epi32(w, _mm512_sub_epi32(b, a)),
                                                   _mm512_set1_epi32(128)),
                                  8);
            step = _mm512_min_epi32(_mm512_max_epi32(step, _mm512_set1_epi32(-512)),
                                    _mm512_set1_epi32(511));
            const V c = _mm512_min_epi32(
                _mm512_max_epi32(_mm512_add_epi32(a, step), _mm512_setzero_si512()),
                _mm512_set1_epi32(255));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + p), _mm512_cvtepi32_epi8(c));
        }
    }
    return 8 * groups;
}

#else

int FastContour::color_avx512(const std::uint16_t*, const std::int32_t*, const Rgba8*, const Rgba8*,
                              int, Rgba8*) const {
    return 0; // no vector kernel on this architecture
}

#endif

} // namespace texsim
