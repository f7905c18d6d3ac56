// The chain's offsets (include/texsim/chain.hpp): the samples' sum per axis, in texels.
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "chain/chain.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

#include "chain/offset-inl.h"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

std::int64_t offset_one(std::int64_t u, std::int64_t du) {
    const DI di;
    return hn::GetLane(offset_lanes(hn::Set(di, u), hn::Set(di, du)));
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <cmath>

#include "texsim/chain.hpp"

namespace texsim {

HWY_EXPORT(offset_one);

TexCoord mapped_to_texel(MappedCoord c, int size) {
    constexpr int kDrop = MappedCoord::frac_bits - TexCoord::frac_bits; // 16
    const i128 p = i128(c.raw()) * size;
    return TexCoord::from_raw((p + (i128(1) << (kDrop - 1))) >> kDrop); // half up, saturated
}

namespace {

constexpr int kSampleMid = 1 << (8 * sizeof(Rgba8::value_type) - 1); // 128: offset 0

} // namespace

ChainOffset chain_offset(const ChainLink* links, const Rgba8* samples, int count, int width,
                         int height) {
    // Per axis in 2^−24 texture units: |Σ| ≤ kMaxChainLinks·2^24, within MappedCoord (s4.24).
    std::array<std::int64_t, 2> sum{};
    for (int k = 0; k < count; ++k) {
        const ChainLink& l = links[k];
        const int s = samples[k][std::size_t(l.channel)];
        sum[std::size_t(l.axis)] += std::int64_t(s - kSampleMid) * l.amount_raw;
    }
    return {mapped_to_texel(MappedCoord::from_raw(sum[0]), width),
            mapped_to_texel(MappedCoord::from_raw(sum[1]), height)};
}

std::array<double, 2> chain_offset_golden(const ChainLink* links,
                                          const std::array<double, 4>* samples, int count,
                                          int width, int height) {
    std::array<double, 2> units{};
    for (int k = 0; k < count; ++k) {
        const ChainLink& l = links[k];
        const double s = samples[k][std::size_t(l.channel)];
        units[std::size_t(l.axis)] += (s - kSampleMid) * std::ldexp(double(l.amount_raw), -24);
    }
    return {units[0] * width, units[1] * height};
}

TexCoord offset_coord(TexCoord u, TexCoord du) {
    return TexCoord::from_raw(HWY_DYNAMIC_DISPATCH(offset_one)(u.raw(), du.raw()));
}

} // namespace texsim
#endif // HWY_ONCE
