#include "testbench/fast_sampler.hpp"

#include <algorithm>
#include <bit>

#include "testbench/pipeline.hpp"
#include "texsim/address.hpp"

namespace texsim {

namespace {

constexpr int kLogFrac = Log2Value::frac_bits;  // 16: the LOD's internal λ
constexpr int kLambdaFrac = Lambda::frac_bits;  // 8
constexpr int kMantFrac = WMantissa::frac_bits; // 40
constexpr int kInvF2Frac = 40;                  // LodSetup::inv_focal2

bool power_of_two(int n) {
    return n > 0 && (n & (n - 1)) == 0;
}

// ⌊x / 2^k + 1/2⌋ for 0 < k < 63 and |x| < 2^62 (round half up, as detail::drop_bits).
std::int64_t round_shift(std::int64_t x, int k) {
    return (x + (std::int64_t(1) << (k - 1))) >> k;
}

} // namespace

FastSampler::FastSampler(const BoundTexture& t, const PerspectiveUnit& persp, const LodUnit& lod,
                         const HardwareConfig& cfg, bool allow_vector)
    : recip_frac_(int(cfg.persp_recip_frac_bits)),
      seed_below_(int(cfg.persp_recip_frac_bits) - 1 - int(cfg.persp_seed_index_bits)),
      newton_steps_(int(cfg.persp_newton_steps)), uv_frac_(int(cfg.persp_uv_frac_bits)),
      seed_mask_((std::uint64_t(1) << cfg.persp_seed_index_bits) - 1), exp_(t.persp.exp),
      scale_exp_(t.persp.scale_exp), log2_table_(lod.log2_table().data()),
      log2_table_bits_(int(cfg.lod_log2_table_bits)), log2_frac_(int(cfg.lod_log2_frac_bits)),
      lambda_frac_(int(cfg.lod_lambda_frac_bits)), interpolate_(cfg.lod_log2_interpolate != 0),
      exact_distance_(cfg.lod_distance == 1), filter_(t.binding.filter),
      wrap_mode_s_(t.address.wrap_s), wrap_mode_t_(t.address.wrap_t),
      subtexel_(int(cfg.address_subtexel_bits)), guard_(int(cfg.trilinear_guard_bits)),
      border_(t.binding.border) {
    // The seed table in the Newton steps' fraction bits (PerspectiveUnit::divide shifts it so).
    const int seed_bits = int(cfg.persp_seed_bits);
    for (std::uint64_t s : persp.seed_table())
        seeds_.push_back(recip_frac_ >= seed_bits ? s << (recip_frac_ - seed_bits)
                                                  : s >> (seed_bits - recip_frac_));
    const std::vector<std::int64_t>& table = lod.log2_table(); // 0 … 2^log2_frac_bits
    for (std::size_t k = 0; k + 1 < table.size(); ++k)
        log2_pairs_.push_back(table[k] | table[k + 1] << 32);
    k_plane_ = std::int64_t(t.lod.k_plane.raw());
    bias_ = std::int64_t(t.lod.bias.raw()) << (kLogFrac - kLambdaFrac);
    lo_ = std::int64_t(t.lod.min_lod.raw()) << (kLogFrac - kLambdaFrac);
    hi_ = std::int64_t(t.lod.max_lod.raw()) << (kLogFrac - kLambdaFrac);
    inv_focal2_ = std::uint64_t(t.lod.inv_focal2.raw());
    screen_w_ = t.lod.width;
    screen_h_ = t.lod.height;
    last_level_ = t.lod.levels - 1;
    for (const MipLevel& l : t.chain->levels) {
        Level f;
        f.texels = l.texels.data();
        f.width = l.width;
        f.height = l.height;
        if (wrap_mode_s_ == Wrap::Repeat && power_of_two(l.width)) f.mask_s = l.width - 1;
        if (wrap_mode_t_ == Wrap::Repeat && power_of_two(l.height)) f.mask_t = l.height - 1;
        levels_.push_back(f);
    }
    pow2_s_ =
        std::all_of(levels_.begin(), levels_.end(), [](const Level& l) { return l.mask_s >= 0; });
    pow2_t_ =
        std::all_of(levels_.begin(), levels_.end(), [](const Level& l) { return l.mask_t >= 0; });
    vector_ = allow_vector && cpu_has_avx512() && filter_ != Filter::Nearest && !exact_distance_ &&
              levels_.size() <= 16;
    for (std::size_t k = 0; k < 16; ++k) {
        const Level& l = levels_[std::min(k, levels_.size() - 1)];
        v_texels_[k] = std::int64_t(reinterpret_cast<std::uintptr_t>(l.texels));
        v_width_[k] = l.width;
        v_height_[k] = l.height;
        v_mask_s_[k] = l.mask_s;
        v_mask_t_[k] = l.mask_t;
    }
}

bool FastSampler::cpu_has_avx512() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512ifma") &&
           __builtin_cpu_supports("avx512vbmi");
#else
    return false;
#endif
}

std::int64_t FastSampler::texcoord(__int128 prod, int frac) const {
    // PerspectiveUnit's to_texcoord: one rounding (half up) to uv_frac bits, then s16.8
    // saturation. |prod| < 2^106, so the common case fits a 128-bit add and shift.
    const int k = frac - uv_frac_;
    i128 r;
    if (k > 0 && k < 120)
        r = (prod + (i128(1) << (k - 1))) >> k;
    else
        r = detail::convert(prod, frac, 120, uv_frac_, true, Quant::RoundHalfUp,
                            Overflow::Saturate);
    const int up = TexCoord::frac_bits - uv_frac_;
    if (r > (i128(TexCoord::raw_max) >> up)) return TexCoord::raw_max;
    if (r < (i128(TexCoord::raw_min) >> up)) return TexCoord::raw_min;
    return std::int64_t(r) << up;
}

FastSampler::Divided FastSampler::divide(const PerspectiveNumerators& n) const {
    Divided d;
    const std::int64_t w = n.n[2];
    if (w <= 0) return d; // behind the eye: u = v = 0, no W (the units' kBehindEye outputs)
    const int R = recip_frac_;
    const int msb = 63 - std::countl_zero(std::uint64_t(w));
    const int drop = msb + 1 - R;
    const std::int64_t wn = drop >= 0 ? w >> drop : w << -drop; // Wn ∈ [0.5, 1), R bits
    const std::uint64_t index =
        std::uint64_t(seed_below_ >= 0 ? wn >> seed_below_ : wn << -seed_below_) & seed_mask_;
    // Every value below stays under 2^42 (PerspectiveUnit::divide: the seeds are ≤ 2 and Newton
    // approaches 1/Wn from below), so each product is one 64 × 64 → 128-bit multiply.
    std::int64_t r = std::int64_t(seeds_[index]);
    const std::int64_t two = std::int64_t(2) << R;
    for (int i = 0; i < newton_steps_; ++i) {
        const std::int64_t t = std::int64_t((i128(wn) * r) >> R);
        r = std::int64_t((i128(r) * (two - t)) >> R);
    }
    d.w_mant = std::uint64_t(wn) << (kMantFrac - R);
    d.w_exp = msb + 1 - exp_[2] - scale_exp_;
    const int shift_common = R + msb + 1 - exp_[2];
    d.u = texcoord(i128(n.n[0]) * r, shift_common + exp_[0]);
    d.v = texcoord(i128(n.n[1]) * r, shift_common + exp_[1]);
    return d;
}

std::int64_t FastSampler::log2_mantissa(std::uint64_t mant) const {
    // LodUnit::log2_mantissa for a normalised mantissa (bit 39 set): log2(1 + f) − 1.
    constexpr int kFBits = kMantFrac - 1;
    const std::int64_t f = std::int64_t(mant) - (std::int64_t(1) << kFBits);
    const int rem_bits = kFBits - log2_table_bits_;
    const std::int64_t index = f >> rem_bits;
    std::int64_t l = log2_table_[index];
    if (interpolate_) {
        const std::int64_t rem = f & ((std::int64_t(1) << rem_bits) - 1);
        l += round_shift((log2_table_[index + 1] - log2_table_[index]) * rem, rem_bits);
    }
    return (l - (std::int64_t(1) << log2_frac_)) * (std::int64_t(1) << (kLogFrac - log2_frac_));
}

std::int32_t FastSampler::wrap_s(std::int64_t i, const Level& l) const {
    if (l.mask_s >= 0) return std::int32_t(i & l.mask_s);
    return wrap_index(wrap_mode_s_, i, l.width);
}

std::int32_t FastSampler::wrap_t(std::int64_t i, const Level& l) const {
    if (l.mask_t >= 0) return std::int32_t(i & l.mask_t);
    return wrap_index(wrap_mode_t_, i, l.height);
}

void FastSampler::footprint(std::int64_t u, std::int64_t v, int level, FastFootprint& f) const {
    // AddressUnit::level without the split and the addresses.
    level = std::clamp(level, 0, int(levels_.size()) - 1);
    const Level& l = levels_[std::size_t(level)];
    const bool nearest = filter_ == Filter::Nearest;
    const int frac_bits = TexCoord::frac_bits + level;
    const std::int64_t frac_mask = (std::int64_t(1) << frac_bits) - 1;
    const int drop_bits = frac_bits - subtexel_;
    const std::int64_t half = nearest ? 0 : std::int64_t(1) << (frac_bits - 1);
    f.level = std::uint8_t(level);
    const std::int64_t su = u - half, sv = v - half;
    const std::int64_t i0 = su >> frac_bits, j0 = sv >> frac_bits;
    if (nearest) {
        f.i = {wrap_s(i0, l), wrap_s(i0, l)};
        f.j = {wrap_t(j0, l), wrap_t(j0, l)};
        return;
    }
    f.alpha = std::uint8_t(((su & frac_mask) >> drop_bits) << (8 - subtexel_));
    f.beta = std::uint8_t(((sv & frac_mask) >> drop_bits) << (8 - subtexel_));
    f.i = {wrap_s(i0, l), wrap_s(i0 + 1, l)};
    f.j = {wrap_t(j0, l), wrap_t(j0 + 1, l)};
}

namespace {

// The four 8-bit channels of a texel in the 16-bit lanes of a word (R in the lowest).
std::uint64_t spread(const Rgba8& t) {
    std::uint64_t x = std::uint64_t(t[0]) | std::uint64_t(t[1]) << 16 | std::uint64_t(t[2]) << 32 |
                      std::uint64_t(t[3]) << 48;
    return x;
}

constexpr std::uint64_t kLanes32 = 0x0000FFFF0000FFFFull; // the low half of each 32-bit lane

// a + w·(b − a) with the drop to the guard bits (TrilinearUnit::lerp), on two channels in the
// 32-bit lanes of a word: a·(256 − w) + b·w is the same integer, below 2^24 in every lane, so
// no lane carries into the next, and every term is non-negative.
std::uint64_t lerp_lanes(std::uint64_t a, std::uint64_t b, std::uint64_t w, int drop, int up) {
    return (((a * (256 - w) + b * w) >> drop) & kLanes32) << up;
}

} // namespace

FastSampler::Blended FastSampler::blend_level(const FastFootprint& f) const {
    const Level& l = levels_[f.level];
    const auto texel = [&](int k) {
        const std::int32_t i = f.i[std::size_t(k & 1)], j = f.j[std::size_t(k >> 1)];
        if (i < 0 || j < 0) return spread(border_);
        return spread(l.texels[std::size_t(j) * std::size_t(l.width) + std::size_t(i)]);
    };
    const std::uint64_t a = f.alpha, b = f.beta;
    // TrilinearUnit::bilinear: the two row lerps are exact in u8.8 (below 2^16 per lane).
    const std::uint64_t bottom = texel(0) * (256 - a) + texel(1) * a;
    const std::uint64_t top = texel(2) * (256 - a) + texel(3) * a;
    const int drop = 16 - guard_, up = 8 - guard_;
    return {lerp_lanes(bottom & kLanes32, top & kLanes32, b, drop, up),
            lerp_lanes(bottom >> 16 & kLanes32, top >> 16 & kLanes32, b, drop, up)};
}

FastSampler::Lod FastSampler::lod(const Divided& d, int x, int y) const {
    // LodUnit::compute: no W behind the eye, λ = 0 and level 0.
    Lod o;
    std::int64_t lr = 0;
    if (d.w_mant != 0) {
        constexpr std::int64_t kOne = std::int64_t(1) << kLogFrac;
        const std::int64_t log2_w = log2_mantissa(d.w_mant) + d.w_exp * kOne;
        std::int64_t lam = k_plane_ - 2 * log2_w;
        if (exact_distance_) {
            const std::int64_t dx = 2 * std::int64_t(x) + 1 - screen_w_;
            const std::int64_t dy = 2 * std::int64_t(y) + 1 - screen_h_;
            const u128 t = (u128(1) << (kInvF2Frac + 2)) +
                           u128(std::uint64_t(dx * dx + dy * dy)) * inv_focal2_;
            const int msb =
                127 - (std::uint64_t(t >> 64) ? std::countl_zero(std::uint64_t(t >> 64))
                                              : 64 + std::countl_zero(std::uint64_t(t)));
            const int exponent = msb + 1 - (kInvF2Frac + 2);
            lam += log2_mantissa(std::uint64_t(t >> (msb + 1 - kMantFrac))) + exponent * kOne;
        }
        lam = std::clamp(lam + bias_, lo_, hi_);
        const int k = kLogFrac - lambda_frac_;
        lr = std::clamp<std::int64_t>(round_shift(lam, k) << (kLambdaFrac - lambda_frac_),
                                      Lambda::raw_min, Lambda::raw_max);
        constexpr std::int64_t kLevel = std::int64_t(1) << kLambdaFrac;
        if (filter_ == Filter::Trilinear) {
            o.fine = int(std::clamp<std::int64_t>(lr >> kLambdaFrac, 0, last_level_));
            o.coarse = std::min(o.fine + 1, last_level_);
            if (lr >= 0 && o.coarse != o.fine) o.gamma = std::uint32_t(lr & (kLevel - 1));
        } else {
            o.fine = o.coarse =
                int(std::clamp<std::int64_t>((lr + kLevel / 2 - 1) >> kLambdaFrac, 0, last_level_));
        }
    }
    o.lambda = std::int32_t(lr);
    return o;
}

void FastSampler::footprints(const Divided& d, const Lod& lod, FastSample& s) const {
    s.lambda = lod.lambda;
    footprint(d.u, d.v, lod.fine, s.fine);
    if (filter_ != Filter::Trilinear) return;
    footprint(d.u, d.v, lod.coarse, s.coarse);
    s.two_levels = lod.gamma > 0 && s.coarse.level != s.fine.level;
}

void FastSampler::filter(const Divided& d, const Lod& lod, FastSample& s) const {
    footprints(d, lod, s);
    if (filter_ == Filter::Nearest) {
        const Level& l = levels_[s.fine.level];
        const std::int32_t i = s.fine.i[0], j = s.fine.j[0];
        s.color = i < 0 || j < 0 ? border_
                                 : l.texels[std::size_t(j) * std::size_t(l.width) + std::size_t(i)];
        s.t_unrounded = std::uint16_t(s.color[3] << 8);
        return;
    }
    Blended unrounded = blend_level(s.fine);
    if (s.two_levels) {
        const Blended c = blend_level(s.coarse);
        const int drop = 16 - guard_, up = 8 - guard_;
        const std::uint64_t g = lod.gamma;
        unrounded = {lerp_lanes(unrounded.even, c.even, g, drop, up),
                     lerp_lanes(unrounded.odd, c.odd, g, drop, up)};
    }
    // The final rounding, half up: channels 0, 2 in `even`, 1, 3 in `odd`.
    const std::uint64_t e = (unrounded.even + 0x0000008000000080ull) >> 8;
    const std::uint64_t o = (unrounded.odd + 0x0000008000000080ull) >> 8;
    s.color = {std::uint8_t(e), std::uint8_t(o), std::uint8_t(e >> 32), std::uint8_t(o >> 32)};
    s.t_unrounded = std::uint16_t(unrounded.odd >> 32);
}

PerspectiveNumerators FastSampler::Numerators::at(int k) const {
    if (!affine) return {{u[k], v[k], w[k]}};
    PerspectiveNumerators n;
    for (std::size_t r = 0; r < 3; ++r) n.n[r] = start[r] + std::int64_t(k) * step[r];
    return n;
}

void FastSampler::colour_batch(const Numerators& n, const int* x, int y, int count,
                               const Results& out) const {
    const auto scalar = [&](int k) {
        const FastSample s = sample(n.at(k), x[k], y);
        out.color[k] = s.color;
        if (out.t_unrounded) out.t_unrounded[k] = s.t_unrounded;
        if (out.lambda) out.lambda[k] = s.lambda;
    };
    if (!vector_) {
        for (int k = 0; k < count; ++k) scalar(k);
        return;
    }
    for (std::uint64_t rest = kernel_avx512(n, count, out); rest != 0; rest &= rest - 1)
        scalar(std::countr_zero(rest));
}

FastSample FastSampler::sample(const PerspectiveNumerators& n, int x, int y) const {
    const Divided d = divide(n);
    FastSample s;
    filter(d, lod(d, x, y), s);
    return s;
}

void FastSampler::sample_batch(const PerspectiveNumerators* n, const int* x, int y, int count,
                               FastSample* out, Outputs outputs) const {
    // Stage by stage over the batch: each pixel's divide, LOD and blend are one long chain of
    // dependent multiplies and loads, and separate pixels' chains overlap only when they sit
    // side by side in the instruction stream.
    if (outputs == Outputs::Footprints && vector_) {
        std::int64_t u[kBatch], v[kBatch], w[kBatch];
        for (int k = 0; k < count; ++k) {
            u[k] = n[k].n[0];
            v[k] = n[k].n[1];
            w[k] = n[k].n[2];
        }
        Numerators arrays;
        arrays.u = u;
        arrays.v = v;
        arrays.w = w;
        for (std::uint64_t rest = kernel_avx512(arrays, count, {}, out); rest != 0;
             rest &= rest - 1) {
            const int k = std::countr_zero(rest);
            const Divided d = divide(n[k]);
            footprints(d, lod(d, x[k], y), out[k]);
        }
        return;
    }
    Divided d[kBatch];
    Lod l[kBatch];
    for (int k = 0; k < count; ++k) d[k] = divide(n[k]);
    for (int k = 0; k < count; ++k) l[k] = lod(d[k], x[k], y);
    if (outputs == Outputs::Footprints)
        for (int k = 0; k < count; ++k) footprints(d[k], l[k], out[k]);
    else
        for (int k = 0; k < count; ++k) filter(d[k], l[k], out[k]);
}

} // namespace texsim
