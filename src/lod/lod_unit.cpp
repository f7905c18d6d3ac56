// The LOD stage's per-pixel datapath: integers only (SPEC §3). The arithmetic is the lane code
// of lod-inl.h, run here on one pixel (the fast path runs it on batches).
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "lod/lod_unit.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

#include "lod/lod-inl.h"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// The LOD of one pixel: every lane holds it, lane 0 is read.
void lod_one(const LodConstants& c, const LodIn& in, LodOut& out) {
    const DI di;
    const LodLanes l = lod_lanes(c, hn::Set(di, std::int64_t(in.w_mant.raw())),
                                 hn::Set(di, in.w_exp), hn::Set(di, in.x), in.y);
    store_lod(l, 1, [&](std::size_t) -> LodOut& { return out; });
}

// The select of one λ (before the bias, Log2Value fraction bits).
void select_one(const LodConstants& c, std::int64_t lambda, LodOut& out) {
    const DI di;
    const LodLanes l = select_lanes(c, hn::Set(di, lambda), hn::Lt(hn::Zero(di), hn::Zero(di)));
    store_lod(l, 1, [&](std::size_t) -> LodOut& { return out; });
}

// log2 of a normalised mantissa (bit 39 set), raw with Log2Value::frac_bits fraction bits.
std::int64_t log2_normalised_one(const LodConstants& c, std::uint64_t mant) {
    return hn::GetLane(log2_mantissa_lanes(c, hn::Set(DU(), mant)));
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <cmath>

namespace texsim {

HWY_EXPORT(lod_one);
HWY_EXPORT(select_one);
HWY_EXPORT(log2_normalised_one);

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
    for (std::size_t i = 0; i + 1 < n; ++i) pairs_.push_back(table_[i] | table_[i + 1] << 32);
}

LodConstants LodUnit::constants(const LodSetup& s) const {
    constexpr int up = Log2Value::frac_bits - Lambda::frac_bits;
    LodConstants c;
    c.log2_pairs = pairs_.data();
    c.log2_table_bits = table_bits_;
    c.log2_frac_bits = log2_frac_bits_;
    c.lambda_frac_bits = lambda_frac_bits_;
    c.interpolate = interpolate_;
    c.exact_distance = exact_distance_;
    c.k_plane = std::int64_t(s.k_plane.raw());
    c.bias = std::int64_t(s.bias.raw()) << up;
    c.min_lod = std::int64_t(s.min_lod.raw()) << up;
    c.max_lod = std::int64_t(s.max_lod.raw()) << up;
    c.inv_focal2 = std::uint64_t(s.inv_focal2.raw());
    c.inv_focal2_x = std::uint64_t(s.inv_focal2_x.raw());
    c.width = s.width;
    c.height = s.height;
    c.trilinear = s.filter == Filter::Trilinear;
    c.last_level = s.levels - 1;
    return c;
}

Log2Value LodUnit::log2_mantissa(WMantissa m) const {
    if (m.raw() == 0) return Log2Value::lowest();
    // Normalise (callers hand in m ∈ [0.5, 1) already; the shift is then 0):
    // log2 m = log2(m·2^lz) − lz.
    const int lz = m.leading_zeros();
    LodConstants c = constants(LodSetup{});
    const std::int64_t normalised =
        HWY_DYNAMIC_DISPATCH(log2_normalised_one)(c, std::uint64_t(m.raw()) << lz);
    return Log2Value::from_raw(normalised -
                               std::int64_t(lz) * (std::int64_t(1) << Log2Value::frac_bits));
}

LodOut LodUnit::select(const LodSetup& s, std::int64_t lambda) const {
    LodOut out;
    HWY_DYNAMIC_DISPATCH(select_one)(constants(s), lambda, out);
    return out;
}

LodOut LodUnit::compute(const LodSetup& s, const LodIn& in) const {
    LodOut out;
    HWY_DYNAMIC_DISPATCH(lod_one)(constants(s), in, out);
    return out;
}

} // namespace texsim
#endif // HWY_ONCE
