// The chain's offset over SIMD lanes (include/texsim/chain.hpp): u + du saturated to TexCoord,
// one pixel per lane. Written once for every Highway target; the batches (sim/unit/
// fast_sampler.cpp) and the units (offset_coord) run it.
#if defined(TEXSIM_CHAIN_OFFSET_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef TEXSIM_CHAIN_OFFSET_INL_H_
#undef TEXSIM_CHAIN_OFFSET_INL_H_
#else
#define TEXSIM_CHAIN_OFFSET_INL_H_
#endif

#include "lanes/wide-inl.h"
#include "texsim/perspective.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {

// Raw TexCoords u, du (|·| < 2^23 each, so the sum cannot overflow 64 bits) → raw u + du
// clamped to TexCoord's range.
HWY_INLINE VI offset_lanes(VI u, VI du) {
    const DI di;
    const VI lo = hn::Set(di, std::int64_t(TexCoord::raw_min));
    const VI hi = hn::Set(di, std::int64_t(TexCoord::raw_max));
    return hn::Min(hn::Max(hn::Add(u, du), lo), hi);
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // TEXSIM_CHAIN_OFFSET_INL_H_
