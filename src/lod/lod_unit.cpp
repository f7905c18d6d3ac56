// The LOD stage's per-pixel datapath: integers only (SPEC §3).
#include <algorithm>
#include <cmath>

#include "texsim/lod.hpp"

namespace texsim {

namespace {

constexpr int kLogFrac = Log2Value::frac_bits;  // 16: internal λ arithmetic
constexpr int kLambdaFrac = Lambda::frac_bits;  // 8
constexpr int kMantFrac = WMantissa::frac_bits; // 40
constexpr int kInvF2Frac = 40;                  // LodSetup::inv_focal2

} // namespace

LodUnit::LodUnit(const HardwareConfig& cfg)
    : table_bits_(int(cfg.lod_log2_table_bits)), log2_frac_bits_(int(cfg.lod_log2_frac_bits)),
      lambda_frac_bits_(int(cfg.lod_lambda_frac_bits)), interpolate_(cfg.lod_log2_interpolate != 0),
      exact_distance_(cfg.lod_distance == 1) {
    // The ROM contents: log2(1 + i/2^k) rounded to log2_frac_bits (a constant table; the
    // double evaluation happens once, off the per-pixel path).
    const std::size_t n = (std::size_t(1) << table_bits_) + 1;
    table_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double x = 1.0 + std::ldexp(double(i), -table_bits_);
        table_[i] = std::llround(std::ldexp(std::log2(x), log2_frac_bits_));
    }
}

Log2Value LodUnit::log2_mantissa(WMantissa m) const {
    if (m.raw() == 0) return Log2Value::lowest();
    // Normalise (callers hand in m ∈ [0.5, 1) already; the shift is then 0).
    const int lz = m.leading_zeros();
    const std::int64_t mant = std::int64_t(m.raw()) << lz; // bit 39 set: 0.5 ≤ mant < 1
    // m = 0.5·(1 + f), f = the 39 bits below the leading one.
    constexpr int kFBits = kMantFrac - 1;
    const std::int64_t f = mant - (std::int64_t(1) << kFBits);
    const int rem_bits = kFBits - table_bits_;
    const std::size_t index = std::size_t(f >> rem_bits);
    std::int64_t l = table_[index]; // log2(1 + f) with log2_frac_bits fraction bits
    if (interpolate_) {
        const std::int64_t rem = f & ((std::int64_t(1) << rem_bits) - 1);
        const i128 slope = table_[index + 1] - table_[index];
        l += std::int64_t(detail::drop_bits(slope * rem, rem_bits, Quant::RoundHalfUp));
    }
    // log2 m = log2(1 + f) − 1 − lz.
    const std::int64_t raw = (l - (std::int64_t(1) + lz) * (std::int64_t(1) << log2_frac_bits_)) *
                             (std::int64_t(1) << (kLogFrac - log2_frac_bits_));
    return Log2Value::from_raw(raw);
}

LodOut LodUnit::compute(const LodSetup& s, const LodIn& in) const {
    LodOut out;
    if (in.w_mant.raw() == 0) {
        out.flags = kNoW;
        return out;
    }
    constexpr std::int64_t kOne = std::int64_t(1) << kLogFrac;
    // log2 W = log2(w_mant) + w_exp, with 16 fraction bits.
    const std::int64_t log2_w = std::int64_t(log2_mantissa(in.w_mant).raw()) + in.w_exp * kOne;
    std::int64_t lam = std::int64_t(s.k_plane.raw()) - 2 * log2_w;
    if (exact_distance_) {
        // 1 + (Xs² + Ys²)/f² with Xs = (2x + 1 − width)/2: S = (2Xs)² + (2Ys)² is an integer,
        // t = 1 + S·(1/f²)/4 has 42 fraction bits.
        const std::int64_t dx = 2 * std::int64_t(in.x) + 1 - s.width;
        const std::int64_t dy = 2 * std::int64_t(in.y) + 1 - s.height;
        const i128 t = (i128(1) << (kInvF2Frac + 2)) + i128(dx * dx + dy * dy) * s.inv_focal2.raw();
        const int msb = 127 - (std::uint64_t(t >> 64) ? std::countl_zero(std::uint64_t(t >> 64))
                                                      : 64 + std::countl_zero(std::uint64_t(t)));
        const int exponent = msb + 1 - (kInvF2Frac + 2); // t = m·2^exponent, m ∈ [0.5, 1)
        const WMantissa m = WMantissa::from_raw(t >> (msb + 1 - kMantFrac)); // truncated
        lam += std::int64_t(log2_mantissa(m).raw()) + exponent * kOne;
    }
    lam += std::int64_t(s.bias.raw()) << (kLogFrac - kLambdaFrac);
    const std::int64_t lo = std::int64_t(s.min_lod.raw()) << (kLogFrac - kLambdaFrac);
    const std::int64_t hi = std::int64_t(s.max_lod.raw()) << (kLogFrac - kLambdaFrac);
    if (lam < lo) {
        lam = lo;
        out.flags |= kClampedLow;
    } else if (lam > hi) {
        lam = hi;
        out.flags |= kClampedHigh;
    }
    // One rounding to lambda_frac_bits, then into s5.8 (saturating).
    const int up = kLambdaFrac - lambda_frac_bits_;
    const i128 rounded = detail::drop_bits(lam, kLogFrac - lambda_frac_bits_, Quant::RoundHalfUp);
    out.lambda = Lambda::from_raw(rounded * (i128(1) << up));
    const std::int64_t lr = out.lambda.raw();
    constexpr std::int64_t kLevel = std::int64_t(1) << kLambdaFrac;
    const std::int64_t last = s.levels - 1;
    if (lr < 0) out.flags |= kMagnified;
    if (s.filter == Filter::Trilinear) {
        const std::int64_t fl = lr >> kLambdaFrac; // ⌊λ⌋
        const std::int64_t fine = std::clamp<std::int64_t>(fl, 0, last);
        out.fine = std::uint8_t(fine);
        out.coarse = std::uint8_t(std::min(fine + 1, last));
        if (lr >= 0 && out.coarse != out.fine) out.gamma = LodWeight::from_raw(lr & (kLevel - 1));
        if (lr > last * kLevel) out.flags |= kClampedHigh;
    } else {
        // Vulkan's nearest level ⌈λ + 0.5⌉ − 1 = ⌊(λ·256 + 128 − 1) / 256⌋.
        const std::int64_t level = (lr + kLevel / 2 - 1) >> kLambdaFrac;
        out.fine = out.coarse = std::uint8_t(std::clamp<std::int64_t>(level, 0, last));
        if (level > last) out.flags |= kClampedHigh;
    }
    return out;
}

} // namespace texsim
