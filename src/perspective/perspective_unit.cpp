// The perspective stage's per-pixel datapath: integers only (SPEC §3). The divide itself is the
// lane code of divide-inl.h, run here on one pixel (the fast path runs it on batches).
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "perspective/perspective_unit.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

#include "perspective/divide-inl.h"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// The divide of one pixel: every lane holds it, lane 0 is read.
void divide_one(const DivideConstants& c, const PerspectiveNumerators& n, PerspectiveOut& out) {
    const DI di;
    const DividedLanes d =
        divide_lanes(c, hn::Set(di, n.n[0]), hn::Set(di, n.n[1]), hn::Set(di, n.n[2]));
    store_divided(d, 1, [&](std::size_t) -> PerspectiveOut& { return out; });
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace texsim {

HWY_EXPORT(divide_one);

namespace {

// round(2^seed_bits / m) for the midpoint m = (2^(k+1) + 2i + 1) / 2^(k+2) of interval i.
std::uint64_t seed_entry(int i, int index_bits, int seed_bits) {
    const std::uint64_t num = std::uint64_t(1) << (seed_bits + index_bits + 2);
    const std::uint64_t den = (std::uint64_t(1) << (index_bits + 1)) + 2 * std::uint64_t(i) + 1;
    return (2 * num + den) / (2 * den); // round half up
}

} // namespace

PerspectiveUnit::PerspectiveUnit(const HardwareConfig& cfg)
    : seed_index_bits_(int(cfg.persp_seed_index_bits)), seed_bits_(int(cfg.persp_seed_bits)),
      newton_steps_(int(cfg.persp_newton_steps)), recip_frac_bits_(int(cfg.persp_recip_frac_bits)),
      uv_frac_bits_(int(cfg.persp_uv_frac_bits)) {
    seeds_.resize(std::size_t(1) << seed_index_bits_);
    for (std::size_t i = 0; i < seeds_.size(); ++i)
        seeds_[i] = seed_entry(int(i), seed_index_bits_, seed_bits_);
    // The seeds in the Newton steps' R fraction bits (truncated when R < seed_bits).
    const int R = recip_frac_bits_;
    for (std::uint64_t s : seeds_)
        seeds_recip_.push_back(
            std::int64_t(R >= seed_bits_ ? s << (R - seed_bits_) : s >> (seed_bits_ - R)));
}

DivideConstants PerspectiveUnit::constants(const PerspectiveSetup& s) const {
    DivideConstants c;
    c.recip_frac_bits = recip_frac_bits_;
    c.seed_below = recip_frac_bits_ - 1 - seed_index_bits_;
    c.seed_mask = (std::uint64_t(1) << seed_index_bits_) - 1;
    c.newton_steps = newton_steps_;
    c.uv_frac_bits = uv_frac_bits_;
    c.seeds = seeds_recip_.data();
    c.exp = s.exp;
    c.scale_exp = s.scale_exp;
    return c;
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
    HWY_DYNAMIC_DISPATCH(divide_one)(constants(s), n, out);
    return out;
}

} // namespace texsim
#endif // HWY_ONCE
