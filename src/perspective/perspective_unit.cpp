// The perspective stage's per-pixel datapath: integers only (SPEC §3).
#include <bit>

#include "texsim/perspective.hpp"

namespace texsim {

namespace {

// Raw of Wn ∈ [0.5, 1) and of 1/Wn live in their containers with this many fraction bits.
constexpr int kMantFrac = WMantissa::frac_bits;   // 40
constexpr int kRecipFrac = Reciprocal::frac_bits; // 40

// round(2^seed_bits / m) for the midpoint m = (2^(k+1) + 2i + 1) / 2^(k+2) of interval i.
std::uint64_t seed_entry(int i, int index_bits, int seed_bits) {
    const std::uint64_t num = std::uint64_t(1) << (seed_bits + index_bits + 2);
    const std::uint64_t den = (std::uint64_t(1) << (index_bits + 1)) + 2 * std::uint64_t(i) + 1;
    return (2 * num + den) / (2 * den); // round half up
}

// One texture coordinate: prod = N·r as a fixed-point value with `frac` fraction bits (frac
// may be negative), rounded once to uv_frac_bits and saturated to s16.8.
TexCoord to_texcoord(i128 prod, int frac, int uv_frac_bits, bool& saturated) {
    constexpr int kWide = 120; // holds any rounded quotient without overflow (saturates beyond)
    const i128 r = detail::convert(prod, frac, kWide, uv_frac_bits, true, Quant::RoundHalfUp,
                                   Overflow::Saturate);
    const int up = TexCoord::frac_bits - uv_frac_bits;
    saturated = r > (TexCoord::raw_max >> up) || r < (TexCoord::raw_min >> up);
    if (saturated) return r < 0 ? TexCoord::lowest() : TexCoord::highest();
    return TexCoord::from_raw(r * (i128(1) << up));
}

} // namespace

PerspectiveUnit::PerspectiveUnit(const HardwareConfig& cfg)
    : seed_index_bits_(int(cfg.persp_seed_index_bits)), seed_bits_(int(cfg.persp_seed_bits)),
      newton_steps_(int(cfg.persp_newton_steps)), recip_frac_bits_(int(cfg.persp_recip_frac_bits)),
      uv_frac_bits_(int(cfg.persp_uv_frac_bits)) {
    seeds_.resize(std::size_t(1) << seed_index_bits_);
    for (std::size_t i = 0; i < seeds_.size(); ++i)
        seeds_[i] = seed_entry(int(i), seed_index_bits_, seed_bits_);
}

PerspectiveNumerators PerspectiveUnit::evaluate(const PerspectiveSetup& s, int x, int y) {
    PerspectiveNumerators n;
    for (int r = 0; r < 3; ++r)
        n.n[r] = std::int64_t(i128(s.a[r]) * x + i128(s.b[r]) * y + i128(s.c[r]));
    return n;
}

void PerspectiveUnit::step_x(const PerspectiveSetup& s, PerspectiveNumerators& n) {
    for (int r = 0; r < 3; ++r) n.n[r] += s.a[r];
}

PerspectiveOut PerspectiveUnit::divide(const PerspectiveSetup& s,
                                       const PerspectiveNumerators& n) const {
    PerspectiveOut out;
    const std::int64_t w = n.n[2];
    if (w <= 0) {
        out.flags = kBehindEye;
        return out;
    }
    const int R = recip_frac_bits_;
    // Normalise: w = Wn · 2^(msb+1), Wn ∈ [0.5, 1) kept with R fraction bits (truncated).
    const int msb = 63 - std::countl_zero(std::uint64_t(w));
    const int drop = msb + 1 - R;
    const i128 wn = drop >= 0 ? i128(w) >> drop : i128(w) << -drop;
    // Seed: indexed by the k bits after the leading one.
    const int k = seed_index_bits_;
    const int below = R - 1 - k;
    const i128 index_bits = below >= 0 ? wn >> below : wn << -below;
    const std::size_t index = std::size_t(index_bits & ((i128(1) << k) - 1));
    i128 r = i128(seeds_[index]);
    r = R >= seed_bits_ ? r << (R - seed_bits_) : r >> (seed_bits_ - R);
    // Newton–Raphson: r ← r·(2 − Wn·r), each product truncated to R fraction bits. Wn·r stays
    // below 2 (the seeds are ≤ 2 and Newton approaches 1/Wn from below), so 2 − Wn·r > 0.
    const i128 two = i128(2) << R;
    for (int i = 0; i < newton_steps_; ++i) {
        const i128 t = (wn * r) >> R;
        r = (r * (two - t)) >> R;
    }
    out.w_mant = WMantissa::from_raw(wn << (kMantFrac - R));
    out.recip = Reciprocal::from_raw(r << (kRecipFrac - R));
    // True W = Wn·2^(msb+1−exp_w)·2^−scale_exp.
    out.w_exp = msb + 1 - s.exp[2] - s.scale_exp;
    // u = N_u·2^−exp_u / (Wn·2^(msb+1−exp_w)) = (N_u·r) · 2^−(R + exp_u + msb + 1 − exp_w).
    const int shift_common = R + msb + 1 - s.exp[2];
    bool sat = false;
    out.u = to_texcoord(i128(n.n[0]) * r, shift_common + s.exp[0], uv_frac_bits_, sat);
    if (sat) out.flags |= kSaturatedU;
    out.v = to_texcoord(i128(n.n[1]) * r, shift_common + s.exp[1], uv_frac_bits_, sat);
    if (sat) out.flags |= kSaturatedV;
    return out;
}

} // namespace texsim
