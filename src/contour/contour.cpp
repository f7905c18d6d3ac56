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

void sharpen_one(const ContourConstants& k, Blend t, Lambda lambda, ContourOut& out) {
    const DI di;
    const ContourLanes c = sharpen_lanes(k, hn::Set(di, std::int64_t(t.raw())),
                                         hn::Set(di, std::int64_t(lambda.raw())));
    out.lambda = lambda;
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
void colour_batch(const ContourConstants& k, const std::uint16_t* t, const std::int32_t* lambda,
                  const Rgba8* inside, const Rgba8* outside, int count, Rgba8* dst) {
    const DI di;
    const DU du;
    constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(std::int64_t);
    constexpr std::size_t kPadded = std::size_t(ContourUnit::kBatch) + kMaxLanes;
    HWY_ALIGN std::int64_t ts[kPadded] = {}, ls[kPadded] = {};
    HWY_ALIGN std::uint64_t in[kPadded] = {}, out[kPadded] = {}, colour[kPadded];
    for (int p = 0; p < count; ++p) {
        ts[p] = t[p];
        ls[p] = lambda[p];
        in[p] = pack_rgba8(inside[p]);
        out[p] = pack_rgba8(outside[p]);
    }
    const std::size_t lanes = hn::Lanes(di);
    for (std::size_t at = 0; at < std::size_t(count); at += lanes) {
        const ContourLanes c = sharpen_lanes(k, hn::Load(di, ts + at), hn::Load(di, ls + at));
        hn::Store(blend_layers_lanes(c.t, hn::Load(du, in + at), hn::Load(du, out + at)), du,
                  colour + at);
    }
    for (int p = 0; p < count; ++p) dst[p] = unpack_rgba8(colour[p]);
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <algorithm>
#include <cmath>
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

Lambda contour_input_offset(const HardwareConfig& cfg) {
    const int footprint_levels = cfg.lod_footprint == 1 ? 1 : 0; // log2 F
    const int rule_levels = cfg.contour_rule == 1 ? 1 : 0;       // footprint: Ps = Ø/2
    return Lambda::from_int(footprint_levels - 1 + rule_levels);
}

ContourUnit::ContourUnit(const HardwareConfig& cfg)
    : reading_(ContourGammaReading(checked(cfg.contour_gamma, 0, 1, "contour.gamma"))) {
    constants_.frac_bits =
        checked(cfg.contour_frac_bits, 1, ContourDelta::frac_bits, "contour.frac_bits");
    constants_.guard_bits =
        checked(cfg.trilinear_guard_bits, 0, Blend::frac_bits, "trilinear.guard_bits");
    if (reading_ == ContourGammaReading::Linear) {
        // 2^(k/256) − 1 rounded half up to 16 bits (a ROM; every entry < 2^16).
        constexpr int kEntries = 1 << Lambda::frac_bits;
        gamma_table_.resize(kEntries);
        for (int k = 0; k < kEntries; ++k)
            gamma_table_[std::size_t(k)] = std::int64_t(std::floor(
                std::ldexp(std::exp2(double(k) / kEntries) - 1, ContourGamma::frac_bits) + 0.5));
    }
}

ContourConstants ContourUnit::constants() const {
    ContourConstants k = constants_;
    k.gamma_table =
        gamma_table_.empty() ? nullptr : gamma_table_.data(); // this unit's, copied or not
    return k;
}

ContourOut ContourUnit::sharpen(Blend t, Lambda lambda) const {
    ContourOut out;
    HWY_DYNAMIC_DISPATCH(sharpen_one)(constants(), t, lambda, out);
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
    HWY_DYNAMIC_DISPATCH(colour_batch)(constants(), t, log2_ps, inside, outside, count, dst);
}

ContourOut ContourUnit::compute(Blend t, Lambda lambda, const Rgba8& inside,
                                const Rgba8& outside) const {
    ContourOut out = sharpen(t, lambda);
    out.color = blend_layers(out.t, inside, outside);
    return out;
}

} // namespace texsim
#endif // HWY_ONCE
