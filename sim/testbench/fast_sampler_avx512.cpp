// FastSampler's vector kernel: eight lookups at once in AVX-512, one pixel per 64-bit lane,
// the same integer arithmetic as the scalar path (fast_sampler.cpp) step for step, so the bits
// are the same on any CPU. Compiled for AVX-512 by function attribute only; FastSampler uses it
// when the CPU reports the features (vectorized()). tests/test_fast_sampler.cpp holds it equal
// to the scalar path and to the units.
//
// Products wider than 64 bits (the Newton steps, N·r) are built from four 32 × 32-bit
// multiplies. A lane the kernel does not finish — behind the eye, or a rounding shift outside
// 1 … 126 — is reported in the returned mask and redone by the scalar path.
#include "testbench/fast_sampler.hpp"

#include <bit>

#include "testbench/avx512.hpp"

namespace texsim {

#if defined(__x86_64__)

#define TEXSIM_AVX512                                                                              \
    __attribute__((target("avx512f,avx512dq,avx512cd,avx512bw,avx512vl,avx512ifma,avx512vbmi")))
// The per-level helpers, forced inline into the kernel: left to the compiler they stay calls
// (and a split of them changed the kernel's speed by 10 % either way on this machine).
#define TEXSIM_AVX512_INLINE TEXSIM_AVX512 __attribute__((always_inline)) inline

namespace {

using V = __m512i;

TEXSIM_AVX512 inline V splat(std::int64_t x) {
    return _mm512_set1_epi64(x);
}

// (a·b) >> s for a, b < 2^52 and a uniform 0 < s ≤ 52, when the result fits 64 bits: from
// IFMA's halves, hi·2^(52−s) + ⌊lo / 2^s⌋ (2^52 is a multiple of 2^s).
TEXSIM_AVX512 inline V mul_shift(V a, V b, int s) {
    const V zero = _mm512_setzero_si512();
    const V lo52 = _mm512_madd52lo_epu64(zero, a, b), hi52 = _mm512_madd52hi_epu64(zero, a, b);
    return _mm512_add_epi64(_mm512_sllv_epi64(hi52, splat(52 - s)),
                            _mm512_srlv_epi64(lo52, splat(s)));
}

// The 128-bit (lo, hi) shifted right by k per lane (0 ≤ k < 128): the low word of the result,
// and in `over` the lanes whose result does not fit 64 bits. AVX-512's variable shifts give 0
// for counts ≥ 64 (a negative count is a huge unsigned one).
TEXSIM_AVX512 inline V shift_right_128(V lo, V hi, V k, __mmask8& over) {
    const V k64 = _mm512_sub_epi64(k, splat(64));
    const V q =
        _mm512_or_si512(_mm512_or_si512(_mm512_srlv_epi64(lo, k),
                                        _mm512_sllv_epi64(hi, _mm512_sub_epi64(splat(64), k))),
                        _mm512_srlv_epi64(hi, k64));
    over = _mm512_test_epi64_mask(_mm512_srlv_epi64(hi, k), _mm512_srlv_epi64(hi, k));
    return q;
}

// A texture coordinate (FastSampler::texcoord): |N|·r rounded half up by k per lane, signed,
// saturated to s16.8 (raw, `up` = 8 − persp.uv_frac_bits). Lanes with k outside 1 … 126 are
// added to `skip`.
TEXSIM_AVX512 inline V vector_texcoord(V num, V r, V k, int up, __mmask8& skip) {
    const V zero = _mm512_setzero_si512(), one = splat(1);
    const std::int64_t pos_limit = TexCoord::raw_max >> up, neg_limit = -(TexCoord::raw_min >> up);
    const __mmask8 neg = _mm512_cmplt_epi64_mask(num, zero);
    const V magnitude = _mm512_abs_epi64(num);
    const V lo52 = _mm512_madd52lo_epu64(zero, magnitude, r);
    const V hi52 = _mm512_madd52hi_epu64(zero, magnitude, r);
    // P = hi·2^52 + lo (IFMA's halves), rounded by the constant h = 2^(k−1) (h − 1 for a
    // negative product, see below) and shifted by k, without a 128-bit add:
    //   k ≤ 52: h sits in the low half:  q = hi·2^(52−k) + ⌊(lo + h) / 2^k⌋  (2^52 is a multiple
    //           of 2^k); hi ≥ 2^(k+11) makes q ≥ 2^63, far past s16.8: saturated (q, possibly
    //           wrapped, is not used).
    //   k ≥ 53: h sits in the high half: q = ⌊(hi + 2^(k−53)) / 2^(k−52)⌋ (lo < 2^52 cannot
    //           carry past the bits shifted out); for a negative product with lo = 0 the − 1
    //           borrows from the high half, so such a lane takes the general path.
    const __mmask8 high = _mm512_cmpge_epi64_mask(k, splat(53));
    const __mmask8 in_range =
        _mm512_cmpge_epi64_mask(k, one) & _mm512_cmple_epi64_mask(k, splat(126));
    if (in_range == 0xFF && (neg & high & _mm512_cmpeq_epi64_mask(lo52, zero)) == 0) {
        const V km1 = _mm512_sub_epi64(k, one);
        const V h = _mm512_mask_sub_epi64(_mm512_sllv_epi64(one, km1), neg,
                                          _mm512_sllv_epi64(one, km1), one);
        const V q_low = _mm512_add_epi64(_mm512_sllv_epi64(hi52, _mm512_sub_epi64(splat(52), k)),
                                         _mm512_srlv_epi64(_mm512_add_epi64(lo52, h), k));
        V q = q_low;
        if (high) { // (k ≤ 52 in every lane is the usual case)
            const V k52 = _mm512_sub_epi64(k, splat(52));
            const V q_high = _mm512_srlv_epi64(
                _mm512_add_epi64(hi52, _mm512_sllv_epi64(one, _mm512_sub_epi64(k52, one))), k52);
            q = _mm512_mask_mov_epi64(q_low, high, q_high);
        }
        const __mmask8 over =
            __mmask8(~high) &
            _mm512_test_epi64_mask(_mm512_srlv_epi64(hi52, _mm512_add_epi64(k, splat(11))),
                                   _mm512_srlv_epi64(hi52, _mm512_add_epi64(k, splat(11))));
        const __mmask8 sat_pos =
            __mmask8(~neg) & (over | _mm512_cmpgt_epu64_mask(q, splat(pos_limit)));
        const __mmask8 sat_neg = neg & (over | _mm512_cmpgt_epu64_mask(q, splat(neg_limit)));
        V c = _mm512_sllv_epi64(_mm512_mask_sub_epi64(q, neg, zero, q), splat(up));
        c = _mm512_mask_mov_epi64(c, sat_pos, splat(TexCoord::raw_max));
        return _mm512_mask_mov_epi64(c, sat_neg, splat(TexCoord::raw_min));
    }
    // The general case: the 128-bit product, any k in 1 … 126.
    const V hi = _mm512_srli_epi64(hi52, 12);
    const V lo = _mm512_or_si512(lo52, _mm512_slli_epi64(hi52, 52));
    skip |= _mm512_cmplt_epi64_mask(k, one) | _mm512_cmpgt_epi64_mask(k, splat(126));
    // The rounding constant: 2^(k−1) for a positive product, 2^(k−1) − 1 for a negative one
    // (−⌊(P + 2^(k−1) − 1) / 2^k⌋ = ⌊(−P + 2^(k−1)) / 2^k⌋).
    const V km1 = _mm512_sub_epi64(k, one);
    V half_lo = _mm512_sllv_epi64(one, km1);
    V half_hi = _mm512_sllv_epi64(one, _mm512_sub_epi64(km1, splat(64)));
    const __mmask8 borrow = neg & _mm512_cmpeq_epi64_mask(half_lo, zero);
    half_lo = _mm512_mask_sub_epi64(half_lo, neg, half_lo, one);
    half_hi = _mm512_mask_sub_epi64(half_hi, borrow, half_hi, one);
    const V sum_lo = _mm512_add_epi64(lo, half_lo);
    const __mmask8 carry = _mm512_cmplt_epu64_mask(sum_lo, lo);
    const V hi_half = _mm512_add_epi64(hi, half_hi);
    const V sum_hi = _mm512_mask_add_epi64(hi_half, carry, hi_half, one);
    __mmask8 over;
    const V q = shift_right_128(sum_lo, sum_hi, k, over);
    const __mmask8 sat_pos = ~neg & (over | _mm512_cmpgt_epu64_mask(q, splat(pos_limit)));
    const __mmask8 sat_neg = neg & (over | _mm512_cmpgt_epu64_mask(q, splat(neg_limit)));
    V c = _mm512_mask_sub_epi64(q, neg, zero, q);
    c = _mm512_sllv_epi64(c, splat(up));
    c = _mm512_mask_mov_epi64(c, sat_pos, splat(TexCoord::raw_max));
    return _mm512_mask_mov_epi64(c, sat_neg, splat(TexCoord::raw_min));
}

// a + w·(b − a) dropped to the guard bits (TrilinearUnit::lerp) on two channels in the 32-bit
// lanes of each 64-bit lane: a·(256 − w) + b·w.
TEXSIM_AVX512 inline V lerp(V a, V b, V wt, int drop, int up) {
    // The weight in both 32-bit halves of each lane; each product is below 2^24.
    const V w2 = _mm512_or_si512(wt, _mm512_slli_epi64(wt, 32));
    const V s =
        _mm512_add_epi32(_mm512_mullo_epi32(a, _mm512_sub_epi32(_mm512_set1_epi32(256), w2)),
                         _mm512_mullo_epi32(b, w2));
    return _mm512_slli_epi64(
        _mm512_and_si512(_mm512_srli_epi64(s, drop), splat(0x0000FFFF0000FFFFll)), up);
}

// Entry `level` of a 16-entry table per lane.
TEXSIM_AVX512 inline V table16(const std::array<std::int64_t, 16>& t, V level) {
    return _mm512_permutex2var_epi64(_mm512_loadu_si512(t.data()), level,
                                     _mm512_loadu_si512(t.data() + 8));
}

// i mod m in [0, m) for m > 0 and |i| < 2^51, exactly: the quotient from a double division
// may be one off either way, and one correction step makes the remainder exact (the same
// integer on every CPU, whatever the division rounded to).
TEXSIM_AVX512 inline V mod_positive(V i, V m) {
    const __m512d q = _mm512_roundscale_pd(
        _mm512_div_pd(_mm512_cvtepi64_pd(i), _mm512_cvtepi64_pd(m)), _MM_FROUND_TO_NEG_INF);
    V r = _mm512_sub_epi64(i, _mm512_mullo_epi64(_mm512_cvtpd_epi64(q), m));
    r = _mm512_mask_add_epi64(r, _mm512_cmplt_epi64_mask(r, _mm512_setzero_si512()), r, m);
    return _mm512_mask_sub_epi64(r, _mm512_cmpge_epi64_mask(r, m), r, m);
}

// A texel index through the axis's wrap mode (AddressUnit's Vulkan formulas; `pow2`: every
// level's size is a power of two, and `mask` is size − 1); `outside` gets the lanes whose
// texel is the border colour.
TEXSIM_AVX512 inline V wrap(V i, Wrap mode, bool pow2, V size, V mask, __mmask8& outside) {
    const V zero = _mm512_setzero_si512(), one = splat(1);
    outside = 0;
    switch (mode) {
    case Wrap::Repeat:
        return pow2 ? _mm512_and_si512(i, mask) : mod_positive(i, size);
    case Wrap::MirroredRepeat: {
        const V n = _mm512_sub_epi64(mod_positive(i, _mm512_add_epi64(size, size)), size);
        const V mirror = _mm512_mask_sub_epi64(n, _mm512_cmplt_epi64_mask(n, zero),
                                               _mm512_sub_epi64(zero, one), n); // −(1 + n)
        return _mm512_sub_epi64(_mm512_sub_epi64(size, one), mirror);
    }
    case Wrap::ClampToEdge:
        return _mm512_min_epi64(_mm512_max_epi64(i, zero), _mm512_sub_epi64(size, one));
    case Wrap::ClampToBorder:
        break;
    }
    outside = _mm512_cmplt_epi64_mask(i, zero) | _mm512_cmpge_epi64_mask(i, size);
    return _mm512_mask_mov_epi64(i, outside, zero);
}

// One row j of a level's 2 × 2 footprint per lane: texels (i0, j) in `t0`, (i1, j) in `t1`,
// the four channels in the 16-bit lanes of each 64-bit lane, the border colour where a texel
// is outside. Where i1 = i0 + 1 (`pair`: all but the wrapped edge) one 64-bit gather reads
// both texels; the other lanes read them one by one.
// vpermb indices that spread the texel in the low (`high` false) or high half of each 64-bit
// lane into that lane's four 16-bit lanes (the odd bytes zeroed by the mask).
constexpr std::array<std::uint8_t, 64> spread_index(bool high) {
    std::array<std::uint8_t, 64> idx{};
    for (int lane = 0; lane < 8; ++lane)
        for (int c = 0; c < 4; ++c)
            idx[std::size_t(8 * lane + 2 * c)] = std::uint8_t(8 * lane + (high ? 4 : 0) + c);
    return idx;
}
alignas(64) constexpr std::array<std::uint8_t, 64> kSpreadLow = spread_index(false);
alignas(64) constexpr std::array<std::uint8_t, 64> kSpreadHigh = spread_index(true);
constexpr __mmask64 kEvenBytes = 0x5555555555555555ull;

TEXSIM_AVX512 inline void fetch_row(V texels, V width, V i0, V i1, V j, __mmask8 out0,
                                    __mmask8 out1, __mmask8 out_j, V border2, V& t0, V& t1) {
    const __mmask8 pair =
        _mm512_cmpeq_epi64_mask(i1, _mm512_add_epi64(i0, splat(1))) & __mmask8(~(out0 | out1));
    const V row = _mm512_mul_epu32(j, width); // both ≥ 0 and below 2^31
    const V addr0 = _mm512_add_epi64(texels, _mm512_slli_epi64(_mm512_add_epi64(row, i0), 2));
    V q = _mm512_mask_i64gather_epi64(border2, pair & __mmask8(~out_j), addr0, nullptr, 1);
    const __mmask8 single = __mmask8(~pair);
    if (single) {
        const V addr1 = _mm512_add_epi64(texels, _mm512_slli_epi64(_mm512_add_epi64(row, i1), 2));
        const __m256i border = _mm512_cvtepi64_epi32(border2);
        const __m256i a = _mm512_mask_i64gather_epi32(border, single & __mmask8(~(out0 | out_j)),
                                                      addr0, nullptr, 1);
        const __m256i b = _mm512_mask_i64gather_epi32(border, single & __mmask8(~(out1 | out_j)),
                                                      addr1, nullptr, 1);
        q = _mm512_mask_mov_epi64(q, single,
                                  _mm512_or_si512(_mm512_cvtepu32_epi64(a),
                                                  _mm512_slli_epi64(_mm512_cvtepu32_epi64(b), 32)));
    }
    t0 = _mm512_maskz_permutexvar_epi8(kEvenBytes, _mm512_load_si512(kSpreadLow.data()), q);
    t1 = _mm512_maskz_permutexvar_epi8(kEvenBytes, _mm512_load_si512(kSpreadHigh.data()), q);
}

struct LevelTables {
    const std::array<std::int64_t, 16>&texels, &width, &height, &mask_s, &mask_t;
    Wrap wrap_s, wrap_t;
    bool pow2_s, pow2_t;    // every level's width (height) a power of two
    int subtexel, drop, up; // address.subtexel_bits; the β lerp's drop and up shifts
    V border2;              // the border colour in both halves of each lane
};

// One level's bilinear footprint per lane (FastSampler::footprint): the wrapped indices (0 in
// a border lane, whose `out` bit is set), the weights α, β (raw u0.8), and the level's texel
// base and width for the fetch.
struct LevelFootprint {
    V i0, i1, j0, j1, a, b, texels, width;
    __mmask8 out_i0, out_i1, out_j0, out_j1;
};

TEXSIM_AVX512_INLINE LevelFootprint level_address(const LevelTables& t, V u, V v, V level) {
    const V one = splat(1);
    const V fb = _mm512_add_epi64(level, splat(8));
    const V half = _mm512_sllv_epi64(one, _mm512_sub_epi64(fb, one));
    const V su = _mm512_sub_epi64(u, half), sv = _mm512_sub_epi64(v, half);
    const V i0 = _mm512_srav_epi64(su, fb), j0 = _mm512_srav_epi64(sv, fb);
    const V frac_mask = _mm512_sub_epi64(_mm512_sllv_epi64(one, fb), one);
    const V dropb = _mm512_sub_epi64(fb, splat(t.subtexel));
    LevelFootprint f;
    f.a = _mm512_sllv_epi64(_mm512_srlv_epi64(_mm512_and_si512(su, frac_mask), dropb),
                            splat(8 - t.subtexel));
    f.b = _mm512_sllv_epi64(_mm512_srlv_epi64(_mm512_and_si512(sv, frac_mask), dropb),
                            splat(8 - t.subtexel));
    // Only the tables the wrap modes read (the modes are the binding's, the same every call).
    f.width = table16(t.width, level);
    const bool mask_s_used = t.wrap_s == Wrap::Repeat && t.pow2_s;
    const bool mask_t_used = t.wrap_t == Wrap::Repeat && t.pow2_t;
    const V height = mask_t_used ? f.width : table16(t.height, level);
    const V mask_s = mask_s_used ? table16(t.mask_s, level) : f.width;
    const V mask_t = mask_t_used ? table16(t.mask_t, level) : f.width;
    f.i0 = wrap(i0, t.wrap_s, t.pow2_s, f.width, mask_s, f.out_i0);
    f.i1 = wrap(_mm512_add_epi64(i0, one), t.wrap_s, t.pow2_s, f.width, mask_s, f.out_i1);
    f.j0 = wrap(j0, t.wrap_t, t.pow2_t, height, mask_t, f.out_j0);
    f.j1 = wrap(_mm512_add_epi64(j0, one), t.wrap_t, t.pow2_t, height, mask_t, f.out_j1);
    f.texels = table16(t.texels, level);
    return f;
}

// One level's address and bilinear blend per lane (FastSampler::footprint, blend_level): the
// unrounded channels 0, 2 in `even`, 1, 3 in `odd` (32-bit lanes).
TEXSIM_AVX512_INLINE void level_blend(const LevelTables& t, V u, V v, V level, V& even, V& odd) {
    const V lanes32 = splat(0x0000FFFF0000FFFFll);
    const LevelFootprint f = level_address(t, u, v, level);
    V t0, t1, t2, t3;
    fetch_row(f.texels, f.width, f.i0, f.i1, f.j0, f.out_i0, f.out_i1, f.out_j0, t.border2, t0, t1);
    fetch_row(f.texels, f.width, f.i0, f.i1, f.j1, f.out_i0, f.out_i1, f.out_j1, t.border2, t2, t3);
    // TrilinearUnit::bilinear: the row lerps exact in u8.8 (16-bit lanes), then β.
    // The weights in every 16-bit lane: each product is below 2^16.
    const V a2 = _mm512_or_si512(f.a, _mm512_slli_epi64(f.a, 16));
    const V a16 = _mm512_or_si512(a2, _mm512_slli_epi64(a2, 32));
    const V na16 = _mm512_sub_epi16(_mm512_set1_epi16(256), a16);
    const V bottom = _mm512_add_epi16(_mm512_mullo_epi16(t0, na16), _mm512_mullo_epi16(t1, a16));
    const V top = _mm512_add_epi16(_mm512_mullo_epi16(t2, na16), _mm512_mullo_epi16(t3, a16));
    even =
        lerp(_mm512_and_si512(bottom, lanes32), _mm512_and_si512(top, lanes32), f.b, t.drop, t.up);
    odd = lerp(_mm512_and_si512(_mm512_srli_epi64(bottom, 16), lanes32),
               _mm512_and_si512(_mm512_srli_epi64(top, 16), lanes32), f.b, t.drop, t.up);
}

// A level's footprints into lanes `used` of out[0 … 7] (FastSample::fine or ::coarse):
// −1 for a border texel, as FastSampler::footprint gives it.
TEXSIM_AVX512 inline void store_footprints(const LevelFootprint& f, V level, __mmask8 used,
                                           FastFootprint FastSample::*which, FastSample* out) {
    const V border = splat(-1);
    alignas(64) std::int64_t i0[8], i1[8], j0[8], j1[8], a[8], b[8], l[8];
    _mm512_store_si512(i0, _mm512_mask_mov_epi64(f.i0, f.out_i0, border));
    _mm512_store_si512(i1, _mm512_mask_mov_epi64(f.i1, f.out_i1, border));
    _mm512_store_si512(j0, _mm512_mask_mov_epi64(f.j0, f.out_j0, border));
    _mm512_store_si512(j1, _mm512_mask_mov_epi64(f.j1, f.out_j1, border));
    _mm512_store_si512(a, f.a);
    _mm512_store_si512(b, f.b);
    _mm512_store_si512(l, level);
    for (unsigned m = used; m != 0; m &= m - 1) {
        const int k = std::countr_zero(m);
        FastFootprint& fp = out[k].*which;
        fp.level = std::uint8_t(l[k]);
        fp.i = {std::int32_t(i0[k]), std::int32_t(i1[k])};
        fp.j = {std::int32_t(j0[k]), std::int32_t(j1[k])};
        fp.alpha = std::uint8_t(a[k]);
        fp.beta = std::uint8_t(b[k]);
    }
}

} // namespace

TEXSIM_AVX512 std::uint64_t FastSampler::kernel_avx512(const Numerators& n, int count,
                                                       const Results& out,
                                                       FastSample* footprints) const {
    // Stage by stage over the batch's groups of eight: within a group every step waits on the
    // one before (a gather on an index, a multiply on a gather), so the groups' steps sit side
    // by side to overlap.
    constexpr int kGroups = kBatch / 8;
    const int groups = (count + 7) / 8;
    const V zero = _mm512_setzero_si512(), one = splat(1);
    __mmask8 used[kGroups], skip[kGroups];
    V u[kGroups], v[kGroups], w_mant[kGroups], w_exp[kGroups];

    // Perspective divide (PerspectiveUnit::divide) and u, v (FastSampler::texcoord).
    const int R = recip_frac_;
    const int up = TexCoord::frac_bits - uv_frac_;
    const V two = splat(std::int64_t(2) << R);
    const long long* seeds = reinterpret_cast<const long long*>(seeds_.data());
    // Forward differences: the first group's lanes N + k·step, then eight steps a group.
    V a_n0 = zero, a_n1 = zero, a_w = zero, a_step0 = zero, a_step1 = zero, a_step2 = zero;
    if (n.affine) {
        const V k = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
        a_n0 = _mm512_add_epi64(splat(n.start[0]), _mm512_mullo_epi64(k, splat(n.step[0])));
        a_n1 = _mm512_add_epi64(splat(n.start[1]), _mm512_mullo_epi64(k, splat(n.step[1])));
        a_w = _mm512_add_epi64(splat(n.start[2]), _mm512_mullo_epi64(k, splat(n.step[2])));
        a_step0 = splat(8 * n.step[0]);
        a_step1 = splat(8 * n.step[1]);
        a_step2 = splat(8 * n.step[2]);
    }
    for (int g = 0; g < groups; ++g) {
        const int first = 8 * g;
        used[g] = __mmask8((1u << std::min(8, count - first)) - 1);
        V n0, n1, w;
        if (n.affine) {
            n0 = a_n0;
            n1 = a_n1;
            w = _mm512_maskz_mov_epi64(used[g], a_w);
            a_n0 = _mm512_add_epi64(a_n0, a_step0);
            a_n1 = _mm512_add_epi64(a_n1, a_step1);
            a_w = _mm512_add_epi64(a_w, a_step2);
        } else {
            n0 = _mm512_maskz_loadu_epi64(used[g], n.u + first);
            n1 = _mm512_maskz_loadu_epi64(used[g], n.v + first);
            w = _mm512_maskz_loadu_epi64(used[g], n.w + first);
        }
        skip[g] = _mm512_cmple_epi64_mask(w, zero); // behind the eye: the scalar path
        const V w_safe = _mm512_mask_mov_epi64(w, skip[g], one);
        const V msb = _mm512_sub_epi64(splat(63), _mm512_lzcnt_epi64(w_safe));
        const V drop = _mm512_sub_epi64(_mm512_add_epi64(msb, one), splat(R));
        const __mmask8 down = _mm512_cmpge_epi64_mask(drop, zero);
        // Normalise W to R bits: shifted left unless some lane's W is longer than R bits.
        V wn = _mm512_sllv_epi64(w_safe, _mm512_sub_epi64(zero, drop));
        if (down) wn = _mm512_mask_mov_epi64(wn, down, _mm512_srlv_epi64(w_safe, drop));
        const V index_bits = seed_below_ >= 0 ? _mm512_srlv_epi64(wn, splat(seed_below_))
                                              : _mm512_sllv_epi64(wn, splat(-seed_below_));
        V r = _mm512_i64gather_epi64(_mm512_and_si512(index_bits, splat(std::int64_t(seed_mask_))),
                                     seeds, 8);
        for (int i = 0; i < newton_steps_; ++i) {
            const V t = mul_shift(wn, r, R);
            r = mul_shift(r, _mm512_sub_epi64(two, t), R);
        }
        w_mant[g] = _mm512_sllv_epi64(wn, splat(40 - R));
        w_exp[g] = _mm512_sub_epi64(_mm512_add_epi64(msb, one), splat(exp_[2] + scale_exp_));
        const V shift_common = _mm512_add_epi64(msb, splat(R + 1 - exp_[2]));
        u[g] = vector_texcoord(n0, r, _mm512_add_epi64(shift_common, splat(exp_[0] - uv_frac_)), up,
                               skip[g]);
        v[g] = vector_texcoord(n1, r, _mm512_add_epi64(shift_common, splat(exp_[1] - uv_frac_)), up,
                               skip[g]);
    }

    // LOD (LodUnit::compute, lod.distance = z); log2 table entries k and k + 1 in one word.
    V lr[kGroups], fine[kGroups], coarse[kGroups], gamma[kGroups];
    const int rem_bits = 39 - log2_table_bits_;
    const int kl = 16 - lambda_frac_;
    const long long* pairs = reinterpret_cast<const long long*>(log2_pairs_.data());
    const V last = splat(last_level_);
    for (int g = 0; g < groups; ++g) {
        const V f = _mm512_sub_epi64(w_mant[g], splat(std::int64_t(1) << 39));
        const V pair = _mm512_i64gather_epi64(_mm512_srlv_epi64(f, splat(rem_bits)), pairs, 8);
        V l = _mm512_and_si512(pair, splat(0xFFFFFFFF));
        if (interpolate_) {
            const V rem = _mm512_and_si512(f, splat((std::int64_t(1) << rem_bits) - 1));
            const V prod =
                _mm512_mullo_epi64(_mm512_sub_epi64(_mm512_srli_epi64(pair, 32), l), rem);
            l = _mm512_add_epi64(
                l,
                _mm512_srav_epi64(_mm512_add_epi64(prod, splat(std::int64_t(1) << (rem_bits - 1))),
                                  splat(rem_bits)));
        }
        const V log2_m = _mm512_sllv_epi64(
            _mm512_sub_epi64(l, splat(std::int64_t(1) << log2_frac_)), splat(16 - log2_frac_));
        const V log2_w = _mm512_add_epi64(log2_m, _mm512_slli_epi64(w_exp[g], 16));
        V lam = _mm512_sub_epi64(splat(k_plane_ + bias_), _mm512_slli_epi64(log2_w, 1));
        lam = _mm512_min_epi64(_mm512_max_epi64(lam, splat(lo_)), splat(hi_));
        V l8 = _mm512_sllv_epi64(
            _mm512_srav_epi64(_mm512_add_epi64(lam, splat(std::int64_t(1) << (kl - 1))), splat(kl)),
            splat(8 - lambda_frac_));
        l8 = _mm512_min_epi64(_mm512_max_epi64(l8, splat(Lambda::raw_min)), splat(Lambda::raw_max));
        lr[g] = l8;
        if (filter_ == Filter::Trilinear) {
            fine[g] = _mm512_min_epi64(_mm512_max_epi64(_mm512_srai_epi64(l8, 8), zero), last);
            coarse[g] = _mm512_min_epi64(_mm512_add_epi64(fine[g], one), last);
            const __mmask8 blend =
                _mm512_cmpge_epi64_mask(l8, zero) & _mm512_cmpneq_epi64_mask(coarse[g], fine[g]);
            gamma[g] = _mm512_maskz_and_epi64(blend, l8, splat(255));
        } else {
            fine[g] = _mm512_min_epi64(
                _mm512_max_epi64(_mm512_srai_epi64(_mm512_add_epi64(l8, splat(127)), 8), zero),
                last);
            coarse[g] = fine[g];
            gamma[g] = zero;
        }
    }

    // Address, fetch and blend (FastSampler::footprint, blend_level): the fine level of every
    // group, then the coarse level where γ > 0.
    const int drop_g = 16 - guard_, up_g = 8 - guard_;
    const V border = splat(std::int64_t(border_[0]) | std::int64_t(border_[1]) << 8 |
                           std::int64_t(border_[2]) << 16 | std::int64_t(border_[3]) << 24);
    const LevelTables tables{v_texels_,
                             v_width_,
                             v_height_,
                             v_mask_s_,
                             v_mask_t_,
                             wrap_mode_s_,
                             wrap_mode_t_,
                             pow2_s_,
                             pow2_t_,
                             subtexel_,
                             drop_g,
                             up_g,
                             _mm512_or_si512(border, _mm512_slli_epi64(border, 32))};
    const bool trilinear = filter_ == Filter::Trilinear;
    if (footprints) {
        // FastSampler::footprints: λ, both levels' footprints (the coarse one of every
        // trilinear lookup, as the scalar path computes it) and two_levels; no fetch or blend.
        std::uint64_t rest = 0;
        for (int g = 0; g < groups; ++g) {
            FastSample* group = footprints + 8 * g;
            store_footprints(level_address(tables, u[g], v[g], fine[g]), fine[g], used[g],
                             &FastSample::fine, group);
            alignas(64) std::int64_t lambda[8];
            _mm512_store_si512(lambda, lr[g]);
            __mmask8 two = 0;
            if (trilinear) {
                store_footprints(level_address(tables, u[g], v[g], coarse[g]), coarse[g], used[g],
                                 &FastSample::coarse, group);
                two = _mm512_cmpgt_epi64_mask(gamma[g], zero) &
                      _mm512_cmpneq_epi64_mask(coarse[g], fine[g]);
            }
            for (unsigned m = used[g]; m != 0; m &= m - 1) {
                const int k = std::countr_zero(m);
                group[k].lambda = std::int32_t(lambda[k]);
                group[k].two_levels = (two >> k & 1) != 0;
            }
            rest |= std::uint64_t(skip[g] & used[g]) << (8 * g);
        }
        return rest;
    }
    V even[kGroups], odd[kGroups];
    for (int g = 0; g < groups; ++g) {
        level_blend(tables, u[g], v[g], fine[g], even[g], odd[g]);
        if (!trilinear) continue;
        // The coarse level beside the fine one: the two chains are independent.
        const __mmask8 two =
            _mm512_cmpgt_epi64_mask(gamma[g], zero) & _mm512_cmpneq_epi64_mask(coarse[g], fine[g]);
        if (two) {
            V ce, co;
            level_blend(tables, u[g], v[g], coarse[g], ce, co);
            even[g] =
                _mm512_mask_mov_epi64(even[g], two, lerp(even[g], ce, gamma[g], drop_g, up_g));
            odd[g] = _mm512_mask_mov_epi64(odd[g], two, lerp(odd[g], co, gamma[g], drop_g, up_g));
        }
    }
    std::uint64_t rest = 0;
    for (int g = 0; g < groups; ++g) {
        // The final rounding, half up, and the colour's four bytes.
        const V round = splat(0x0000008000000080ll);
        const V e = _mm512_srli_epi64(_mm512_add_epi64(even[g], round), 8);
        const V o = _mm512_srli_epi64(_mm512_add_epi64(odd[g], round), 8);
        // Channels 0 | 1 << 8 in each lane's low 32 bits, 2 | 3 << 8 in its high 32 bits (the
        // 32-bit lanes hold at most 255 after the rounding shift, but bits of the high lane
        // shift into the low one's top byte: masked off), then each 32-bit lane's low 16 bits.
        const V bytes = splat(0x000000FF000000FFll);
        const V pairs = _mm512_or_si512(_mm512_and_si512(e, bytes),
                                        _mm512_slli_epi64(_mm512_and_si512(o, bytes), 8));
        const int first = 8 * g;
        _mm256_mask_storeu_epi32(out.color + first, used[g], _mm512_cvtepi32_epi16(pairs));
        if (out.t_unrounded)
            _mm512_mask_cvtepi64_storeu_epi16(out.t_unrounded + first, used[g],
                                              _mm512_srli_epi64(odd[g], 32));
        if (out.lambda) _mm512_mask_cvtepi64_storeu_epi32(out.lambda + first, used[g], lr[g]);
        rest |= std::uint64_t(skip[g] & used[g]) << first;
    }
    return rest;
}

#else

std::uint64_t FastSampler::kernel_avx512(const Numerators&, int count, const Results&,
                                         FastSample*) const {
    // No vector kernel on this architecture: every pixel takes the scalar path.
    return count >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << count) - 1;
}

#endif

} // namespace texsim
