// Trilinear blend (SPEC §4.4): the paper's seven lerps per channel with guard bits and one final
// rounding. The arithmetic is the lane code of blend-inl.h (the formats of trilinear.hpp), run
// here on one quad (the fast path runs it on batches).
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "trilinear/trilinear.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

#include "trilinear/blend-inl.h"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {
namespace {

VU texel_lanes(const Rgba8& t) {
    return spread_texel(hn::Set(DU(), pack_rgba8(t)));
}

BlendLanes quad_lanes(const Quad& q, BlendWeight a, BlendWeight b, int guard_bits) {
    const DU du;
    return bilinear_lanes(texel_lanes(q[0]), texel_lanes(q[1]), texel_lanes(q[2]),
                          texel_lanes(q[3]), hn::Set(du, std::uint64_t(a.raw())),
                          hn::Set(du, std::uint64_t(b.raw())), guard_bits);
}

TrilinearOut out_of(const BlendLanes& b) {
    TrilinearOut out;
    store_blend(b, 1, [&](std::size_t) -> TrilinearOut& { return out; });
    return out;
}

} // namespace

void nearest_one(const Rgba8& texel, TrilinearOut& out) {
    out = out_of(texel_blend(hn::Set(DU(), pack_rgba8(texel))));
}

void bilinear_one(int guard_bits, const Quad& q, BlendWeight a, BlendWeight b, TrilinearOut& out) {
    out = out_of(quad_lanes(q, a, b, guard_bits));
}

void trilinear_one(int guard_bits, const TrilinearIn& in, TrilinearOut& out) {
    const BlendLanes f = quad_lanes(in.fine, in.f_alpha, in.f_beta, guard_bits);
    const BlendLanes c = quad_lanes(in.coarse, in.c_alpha, in.c_beta, guard_bits);
    // f already on the guard grid: γ = 0 gives it back exactly.
    out = out_of(lerp_levels(f, c, hn::Set(DU(), std::uint64_t(in.gamma.raw())), guard_bits));
}

Blend lerp_one(int guard_bits, Blend a, Blend b, BlendWeight w) {
    const DU du;
    return Blend::from_raw(
        hn::GetLane(lerp_parts(hn::Set(du, std::uint64_t(a.raw())),
                               hn::Set(du, std::uint64_t(b.raw())),
                               hn::Set(du, std::uint64_t(w.raw())), guard_bits)) &
        0xFFFFFFFF);
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace texsim {

HWY_EXPORT(nearest_one);
HWY_EXPORT(bilinear_one);
HWY_EXPORT(trilinear_one);
HWY_EXPORT(lerp_one);

TrilinearUnit::TrilinearUnit(const HardwareConfig& cfg)
    : guard_bits_(int(cfg.trilinear_guard_bits)) {}

Blend TrilinearUnit::lerp(Blend a, Blend b, BlendWeight w) const {
    return HWY_DYNAMIC_DISPATCH(lerp_one)(guard_bits_, a, b, w);
}

TrilinearOut TrilinearUnit::nearest(const Quad& fine) const {
    TrilinearOut out;
    HWY_DYNAMIC_DISPATCH(nearest_one)(fine[0], out);
    return out;
}

TrilinearOut TrilinearUnit::bilinear(const Quad& q, BlendWeight a, BlendWeight b) const {
    TrilinearOut out;
    HWY_DYNAMIC_DISPATCH(bilinear_one)(guard_bits_, q, a, b, out);
    return out;
}

TrilinearOut TrilinearUnit::trilinear(const TrilinearIn& in) const {
    TrilinearOut out;
    HWY_DYNAMIC_DISPATCH(trilinear_one)(guard_bits_, in, out);
    return out;
}

std::array<double, 4> bilinear_golden(const QuadD& q, double a, double b) {
    std::array<double, 4> r{};
    for (std::size_t c = 0; c < 4; ++c) {
        const double bottom = q[0][c] + a * (q[1][c] - q[0][c]);
        const double top = q[2][c] + a * (q[3][c] - q[2][c]);
        r[c] = bottom + b * (top - bottom);
    }
    return r;
}

std::array<double, 4> bilinear_golden(const Quad& q, double a, double b) {
    QuadD d;
    for (std::size_t k = 0; k < 4; ++k)
        for (std::size_t c = 0; c < 4; ++c) d[k][c] = q[k][c];
    return bilinear_golden(d, a, b);
}

std::array<double, 4> trilinear_golden(const Quad& fine, const Quad& coarse, double fa, double fb,
                                       double ca, double cb, double gamma) {
    const auto f = bilinear_golden(fine, fa, fb), c = bilinear_golden(coarse, ca, cb);
    std::array<double, 4> r{};
    for (std::size_t k = 0; k < 4; ++k) r[k] = f[k] + gamma * (c[k] - f[k]);
    return r;
}

} // namespace texsim
#endif // HWY_ONCE
