// Contour texture stage, bit-exact model (SPEC §4.5; docs/stage_contour.md). The arithmetic is
// the lane code of contour-inl.h, run here on one pixel or on a batch.
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "contour/contour.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

#include "contour/contour-inl.h"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {
namespace {

VU packed(const Rgba8& c) {
    return hn::Set(DU(), pack_rgba8(c));
}

} // namespace

void sharpen_one(int frac_bits, int guard_bits, Blend t, Lambda lambda, ContourOut& out) {
    const DI di;
    const ContourLanes c = sharpen_lanes(frac_bits, guard_bits, hn::Set(di, std::int64_t(t.raw())),
                                         hn::Set(di, std::int64_t(lambda.raw())));
    out.t = ContourT::from_raw(hn::GetLane(c.t));
    out.t8 = std::uint8_t(hn::GetLane(c.t8));
    out.delta = ContourDelta::from_raw(hn::GetLane(c.delta));
    out.shift = std::uint8_t(hn::GetLane(c.shift));
    out.gamma = ContourGamma::from_raw(hn::GetLane(c.gamma));
    out.magnified = hn::GetLane(hn::VecFromMask(di, c.magnified)) != 0;
}

std::int64_t weight_one(ContourT t) {
    return hn::GetLane(contour_weight(hn::Set(DI(), std::int64_t(t.raw()))));
}

void blend_one(ContourT t, const Rgba8& inside, const Rgba8& outside, Rgba8& out) {
    out = unpack_rgba8(hn::GetLane(
        blend_layers_lanes(hn::Set(DI(), std::int64_t(t.raw())), packed(inside), packed(outside))));
}

// dst[k] = the colour of pixel k (count ≤ ContourUnit::kBatch).
void colour_batch(int frac_bits, int guard_bits, const std::uint16_t* t, const std::int32_t* lambda,
                  const Rgba8* inside, const Rgba8* outside, int count, Rgba8* dst) {
    const DI di;
    const DU du;
    constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(std::int64_t);
    constexpr std::size_t kPadded = std::size_t(ContourUnit::kBatch) + kMaxLanes;
    HWY_ALIGN std::int64_t ts[kPadded] = {}, ls[kPadded] = {};
    HWY_ALIGN std::uint64_t in[kPadded] = {}, out[kPadded] = {}, colour[kPadded];
    for (int k = 0; k < count; ++k) {
        ts[k] = t[k];
        ls[k] = lambda[k];
        in[k] = pack_rgba8(inside[k]);
        out[k] = pack_rgba8(outside[k]);
    }
    const std::size_t lanes = hn::Lanes(di);
    for (std::size_t at = 0; at < std::size_t(count); at += lanes) {
        const ContourLanes c =
            sharpen_lanes(frac_bits, guard_bits, hn::Load(di, ts + at), hn::Load(di, ls + at));
        hn::Store(blend_layers_lanes(c.t, hn::Load(du, in + at), hn::Load(du, out + at)), du,
                  colour + at);
    }
    for (int k = 0; k < count; ++k) dst[k] = unpack_rgba8(colour[k]);
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <algorithm>
#include <stdexcept>
#include <string>

namespace texsim {

HWY_EXPORT(sharpen_one);
HWY_EXPORT(weight_one);
HWY_EXPORT(blend_one);
HWY_EXPORT(colour_batch);

namespace {

int checked(std::int64_t v, std::int64_t lo, std::int64_t hi, const char* name) {
    if (v < lo || v > hi)
        throw std::invalid_argument(std::string("ContourUnit: ") + name + " = " +
                                    std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "]");
    return static_cast<int>(v);
}

} // namespace

ContourUnit::ContourUnit(const HardwareConfig& cfg)
    : frac_bits_(checked(cfg.contour_frac_bits, 1, ContourDelta::frac_bits, "contour.frac_bits")),
      guard_bits_(checked(cfg.trilinear_guard_bits, 0, Blend::frac_bits, "trilinear.guard_bits")) {}

ContourOut ContourUnit::sharpen(Blend t, Lambda lambda) const {
    ContourOut out;
    HWY_DYNAMIC_DISPATCH(sharpen_one)(frac_bits_, guard_bits_, t, lambda, out);
    return out;
}

ContourWeight ContourUnit::weight(ContourT t) {
    return ContourWeight::from_raw(HWY_DYNAMIC_DISPATCH(weight_one)(t));
}

std::uint8_t ContourUnit::weight8(ContourT t) {
    return static_cast<std::uint8_t>(std::min<std::int64_t>(weight(t).raw(), 255));
}

Rgba8 ContourUnit::blend_layers(ContourT t, const Rgba8& inside, const Rgba8& outside) {
    Rgba8 c;
    HWY_DYNAMIC_DISPATCH(blend_one)(t, inside, outside, c);
    return c;
}

void ContourUnit::colour_batch(const std::uint16_t* t, const std::int32_t* log2_ps,
                               const Rgba8* inside, const Rgba8* outside, int count,
                               Rgba8* dst) const {
    HWY_DYNAMIC_DISPATCH(colour_batch)
    (frac_bits_, guard_bits_, t, log2_ps, inside, outside, count, dst);
}

ContourOut ContourUnit::compute(Blend t, Lambda lambda, const Rgba8& inside,
                                const Rgba8& outside) const {
    ContourOut out = sharpen(t, lambda);
    out.color = blend_layers(out.t, inside, outside);
    return out;
}

} // namespace texsim
#endif // HWY_ONCE
