// FastSampler: the stages' lane code composed over a batch, compiled once per Highway target
// (foreach_target) and chosen at run time (texsim/simd.hpp).
// clang-format off: foreach_target.h re-includes this file once per target, so it comes first.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "unit/fast_sampler.cpp"
#include "hwy/foreach_target.h" // IWYU pragma: keep
#include "hwy/highway.h"
// clang-format on

#include "address/footprint-inl.h"
#include "address/layout-inl.h"
#include "chain/offset-inl.h"
#include "lod/lod-inl.h"
#include "perspective/divide-inl.h"
#include "trilinear/blend-inl.h"
#include "unit/fast_sampler.hpp"

HWY_BEFORE_NAMESPACE();
namespace texsim::HWY_NAMESPACE {
namespace {

constexpr int kBatch = FastSampler::kBatch;
constexpr std::size_t kPadded = std::size_t(kBatch) + kMaxLanes;

// One row of a level's footprint: texels (i0, j) and (i1, j) spread for the blend, the border
// colour where a texel is outside. Where (i1, j) follows (i0, j) in memory one 64-bit gather
// reads both; the other lanes read it by a second gather.
struct RowTexels {
    VU t0, t1;
};

HWY_INLINE RowTexels fetch_row(const FastSampler::Constants& c, VI addr0, VI addr1, MI out0,
                               MI out1, VU border) {
    const DU du;
    // Byte addresses of 4-byte texels; the image ends with a spare word, so the 8 bytes at the
    // last texel are in the buffer. A border texel's address is 0.
    const auto* words = reinterpret_cast<const std::int64_t*>(c.image);
    const VU pair = hn::BitCast(du, hn::GatherOffset(DI(), words, addr0));
    const VU low32 = hn::Set(du, 0xFFFFFFFFull);
    RowTexels r;
    r.t0 = hn::IfThenElse(hn::RebindMask(du, out0), border, hn::And(pair, low32));
    VU second = hn::ShiftRight<32>(pair);
    const auto adjacent = hn::AndNot(out0, hn::Eq(addr1, hn::Add(addr0, hn::Set(DI(), 4))));
    if (!hn::AllTrue(DI(), hn::Or(adjacent, out1))) {
        const VU single = hn::BitCast(du, hn::GatherOffset(DI(), words, addr1));
        second = hn::IfThenElse(hn::RebindMask(du, adjacent), second, hn::And(single, low32));
    }
    r.t1 = hn::IfThenElse(hn::RebindMask(du, out1), border, second);
    r.t0 = spread_texel(r.t0);
    r.t1 = spread_texel(r.t1);
    return r;
}

// Lanes whose texel k of a footprint is the border colour.
HWY_INLINE MI border_texel(const FootprintLanes& f, int k) {
    const VI zero = hn::Zero(DI());
    return hn::Or(hn::Lt(k & 1 ? f.i1 : f.i0, zero), hn::Lt(k >> 1 ? f.j1 : f.j0, zero));
}

// The texel (i0, j0) of a footprint as it is (NEAREST), or the border colour.
HWY_INLINE VU fetch_texel(const FastSampler::Constants& c, const FootprintLanes& f,
                          const AddressLanes& a, VU border) {
    const DU du;
    const auto* words = reinterpret_cast<const std::int64_t*>(c.image);
    const VU t = hn::And(hn::BitCast(du, hn::GatherOffset(DI(), words, a.addr[0])),
                         hn::Set(du, 0xFFFFFFFFull));
    return hn::IfThenElse(hn::RebindMask(du, border_texel(f, 0)), border, t);
}

// One level's fetch at its addresses and bilinear blend.
HWY_INLINE BlendLanes level_blend(const FastSampler::Constants& c, const FootprintLanes& f,
                                  const AddressLanes& a, VU border) {
    const DU du;
    const RowTexels bottom =
        fetch_row(c, a.addr[0], a.addr[1], border_texel(f, 0), border_texel(f, 1), border);
    const RowTexels top =
        fetch_row(c, a.addr[2], a.addr[3], border_texel(f, 2), border_texel(f, 3), border);
    return bilinear_lanes(bottom.t0, bottom.t1, top.t0, top.t1, hn::BitCast(du, f.alpha),
                          hn::BitCast(du, f.beta), c.guard_bits);
}

// A footprint's lanes into FastFootprint records.
void store_footprints(const FootprintLanes& f, const AddressLanes& addr, std::size_t first,
                      std::size_t used, FastFootprint FastSample::*which, FastSample* out) {
    const DI di;
    HWY_ALIGN std::int64_t level[kMaxLanes], i0[kMaxLanes], i1[kMaxLanes], j0[kMaxLanes],
        j1[kMaxLanes], a[kMaxLanes], b[kMaxLanes];
    hn::Store(f.level, di, level);
    hn::Store(f.i0, di, i0);
    hn::Store(f.i1, di, i1);
    hn::Store(f.j0, di, j0);
    hn::Store(f.j1, di, j1);
    hn::Store(f.alpha, di, a);
    hn::Store(f.beta, di, b);
    for (std::size_t k = 0; k < used; ++k) {
        FastFootprint& fp = out[first + k].*which;
        fp.level = std::uint8_t(level[k]);
        fp.i = {std::int32_t(i0[k]), std::int32_t(i1[k])};
        fp.j = {std::int32_t(j0[k]), std::int32_t(j1[k])};
        fp.alpha = std::uint8_t(a[k]);
        fp.beta = std::uint8_t(b[k]);
    }
    store_addresses(addr, used,
                    [&](std::size_t k) -> FastFootprint& { return out[first + k].*which; });
}

} // namespace

// Stage by stage over the batch: within one group of lanes every step waits on the one before
// (a gather on an index, a multiply on a gather), so the groups' steps sit side by side to
// overlap.
void sample_kernel(const FastSampler::Constants& c, const FastSampler::Batch& b) {
    const DI di;
    const DU du;
    const std::size_t lanes = hn::Lanes(di);
    const std::size_t count = std::size_t(b.count);
    const std::size_t groups = (count + lanes - 1) / lanes;
    // The last group's inputs padded (a pad lane is behind the eye: W = 0); the others are
    // read in place.
    const std::size_t full = count / lanes * lanes;
    HWY_ALIGN std::int64_t tail_u[kMaxLanes] = {}, tail_v[kMaxLanes] = {}, tail_w[kMaxLanes] = {};
    HWY_ALIGN std::int64_t tail_du[kMaxLanes] = {}, tail_dv[kMaxLanes] = {};
    HWY_ALIGN std::int32_t tail_x[kMaxLanes] = {};
    const bool moved = b.du != nullptr;
    for (std::size_t k = full; k < count; ++k) {
        tail_u[k - full] = b.u[k];
        tail_v[k - full] = b.v[k];
        tail_w[k - full] = b.w[k];
        tail_x[k - full] = b.x[k];
        if (moved) {
            tail_du[k - full] = b.du[k];
            tail_dv[k - full] = b.dv[k];
        }
    }
    const hn::Rebind<std::int32_t, DI> d32;
    // Perspective, then LOD, into per-stage arrays.
    HWY_ALIGN std::int64_t u[kPadded], v[kPadded], lambda[kPadded], fine[kPadded], coarse[kPadded],
        gamma[kPadded];
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t at = g * lanes;
        const bool tail = at >= full;
        const DividedLanes d = divide_lanes(c.divide, hn::LoadU(di, tail ? tail_u : b.u + at),
                                            hn::LoadU(di, tail ? tail_v : b.v + at),
                                            hn::LoadU(di, tail ? tail_w : b.w + at));
        // The address reads the chain's moved coordinates; the perspective record keeps its own.
        VI mu = d.u, mv = d.v;
        if (moved) {
            mu = hn::IfThenElse(d.behind, d.u,
                                offset_lanes(d.u, hn::LoadU(di, tail ? tail_du : b.du + at)));
            mv = hn::IfThenElse(d.behind, d.v,
                                offset_lanes(d.v, hn::LoadU(di, tail ? tail_dv : b.dv + at)));
        }
        hn::Store(mu, di, u + at);
        hn::Store(mv, di, v + at);
        const VI x = hn::PromoteTo(di, hn::LoadU(d32, tail ? tail_x : b.x + at));
        const LodLanes l = lod_lanes(c.lod, d.w_mant, d.w_exp, x, b.y);
        hn::Store(l.lambda, di, lambda + at);
        hn::Store(l.fine, di, fine + at);
        hn::Store(l.coarse, di, coarse + at);
        hn::Store(l.gamma, di, gamma + at);
        if (b.stages) {
            StageSample* const s = b.stages + at;
            const std::size_t used = std::min(lanes, count - at);
            store_divided(d, used, [&](std::size_t k) -> PerspectiveOut& { return s[k].persp; });
            store_lod(l, used, [&](std::size_t k) -> LodOut& { return s[k].lod; });
        }
    }
    // Address, fetch and blend: the fine level of every group, the coarse one where it is
    // blended (γ > 0 and another level); the footprints when asked for.
    const bool trilinear = c.filter == Filter::Trilinear;
    const bool blend_wanted = b.color || b.t_unrounded || b.stages;
    const VI zero = hn::Zero(di);
    const VU border = hn::Set(du, c.border);
    HWY_ALIGN std::uint64_t colour[kPadded], t_unrounded[kPadded];
    for (std::size_t g = 0; g < groups; ++g) {
        const std::size_t at = g * lanes, used = std::min(lanes, count - at);
        const VI uu = hn::Load(di, u + at), vv = hn::Load(di, v + at);
        const FootprintLanes f = footprint_lanes(c.footprint, uu, vv, hn::Load(di, fine + at));
        // Two levels are blended where γ > 0: the LOD makes γ 0 whenever the coarse level is
        // the fine one (AddressOut::two_levels), and both are within the chain.
        const VI gam = hn::Load(di, gamma + at);
        const auto two_levels = hn::Gt(gam, zero);
        // The coarse footprint where it is stored or blended.
        const bool blends_two = trilinear && blend_wanted && !hn::AllFalse(di, two_levels);
        const bool coarse_needed = trilinear && (b.footprints || b.stages || blends_two);
        const FootprintLanes fc =
            coarse_needed ? footprint_lanes(c.footprint, uu, vv, hn::Load(di, coarse + at)) : f;
        // The texel addresses in the layout, in the fine level's region (layout-inl.h).
        const AddressLanes fa = address_lanes(c.footprint, f, f.level);
        const AddressLanes ca = coarse_needed ? address_lanes(c.footprint, fc, f.level) : fa;
        if (b.footprints) {
            store_footprints(f, fa, at, used, &FastSample::fine, b.footprints);
            HWY_ALIGN std::int64_t two[kMaxLanes] = {};
            if (trilinear) {
                store_footprints(fc, ca, at, used, &FastSample::coarse, b.footprints);
                hn::Store(hn::VecFromMask(di, two_levels), di, two);
            }
            for (std::size_t k = 0; k < used; ++k) {
                b.footprints[at + k].lambda = std::int32_t(lambda[at + k]);
                b.footprints[at + k].two_levels = two[k] != 0;
            }
        }
        StageSample* const s = b.stages ? b.stages + at : nullptr;
        if (s) {
            const auto fine_of = [&](std::size_t k) -> LevelAddress& { return s[k].addr.fine; };
            store_footprint(f, used, fine_of, [&](std::size_t k) -> std::array<std::uint32_t, 2>& {
                return s[k].fine_frac;
            });
            store_addresses(fa, used, fine_of);
            if (trilinear) {
                const auto coarse_of = [&](std::size_t k) -> LevelAddress& {
                    return s[k].addr.coarse;
                };
                store_footprint(fc, used, coarse_of,
                                [&](std::size_t k) -> std::array<std::uint32_t, 2>& {
                                    return s[k].coarse_frac;
                                });
                store_addresses(ca, used, coarse_of);
                store_lanes(hn::VecFromMask(di, two_levels), used,
                            [&](std::size_t k, std::int64_t m) { s[k].addr.two_levels = m != 0; });
            } else {
                for (std::size_t k = 0; k < used; ++k) {
                    s[k].addr.coarse = {};
                    s[k].addr.two_levels = false;
                    s[k].coarse_frac = {};
                }
            }
        }
        if (!blend_wanted) continue;
        BlendLanes blend;
        if (c.filter == Filter::Nearest) {
            blend = texel_blend(fetch_texel(c, f, fa, border));
        } else {
            blend = level_blend(c, f, fa, border);
            if (blends_two) {
                const BlendLanes mixed = lerp_levels(blend, level_blend(c, fc, ca, border),
                                                     hn::BitCast(du, gam), c.guard_bits);
                const auto two_u = hn::RebindMask(du, two_levels);
                blend.even = hn::IfThenElse(two_u, mixed.even, blend.even);
                blend.odd = hn::IfThenElse(two_u, mixed.odd, blend.odd);
            }
        }
        if (s) store_blend(blend, used, [&](std::size_t k) -> TrilinearOut& { return s[k].tri; });
        hn::Store(round_colour(blend), du, colour + at);
        hn::Store(unrounded_t(blend), du, t_unrounded + at);
    }
    for (std::size_t k = 0; k < count; ++k) {
        if (b.color) b.color[k] = std::uint32_t(colour[k]);
        if (b.t_unrounded) b.t_unrounded[k] = std::uint16_t(t_unrounded[k]);
        if (b.lambda) b.lambda[k] = std::int32_t(lambda[k]);
    }
}

} // namespace texsim::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>

#include "unit/pipeline.hpp"

namespace texsim {

HWY_EXPORT(sample_kernel);

namespace {} // namespace

FastSampler::FastSampler(const BoundTexture& t, const PerspectiveUnit& persp, const LodUnit& lod,
                         const AddressUnit& address, const HardwareConfig& cfg) {
    auto tables = std::make_shared<Tables>();
    Constants& c = tables->constants;
    c.divide = persp.constants(t.persp);
    c.lod = lod.constants(t.lod);
    c.footprint = address.constants(t.address);
    c.filter = t.binding.filter;
    c.guard_bits = int(cfg.trilinear_guard_bits);
    c.border = pack_rgba8(t.binding.border);
    // The lane code's level sizes are max(1, size >> L).
    const std::vector<std::array<int, 2>> sizes =
        mip_sizes(t.chain->levels[0].width, t.chain->levels[0].height);
    for (std::size_t k = 0; k < t.chain->levels.size(); ++k) {
        const MipLevel& l = t.chain->levels[k];
        if (k >= sizes.size() || sizes[k][0] != l.width || sizes[k][1] != l.height)
            throw std::logic_error("FastSampler: a mip chain whose level sizes are not mip_sizes");
    }
    // The binding's image (the pipeline's, address.layout) and its regions, kept here: the
    // constants point into the tables, which copies of the sampler share.
    if (t.image == nullptr || t.image->setup.layout != t.address.layout)
        throw std::logic_error("FastSampler: a binding without its texture image");
    tables->region_base = t.address.region_base;
    tables->row_pitch = t.address.row_pitch;
    c.footprint.region_base = tables->region_base.data();
    c.footprint.row_pitch = tables->row_pitch.data();
    c.image = t.image->words.data();
    tables_ = std::move(tables);
}

PerspectiveNumerators FastSampler::Numerators::at(int k) const {
    if (!affine) return {{u[k], v[k], w[k]}};
    PerspectiveNumerators n;
    for (std::size_t r = 0; r < 3; ++r) n.n[r] = start[r] + std::int64_t(k) * step[r];
    return n;
}

namespace {

// A batch's numerators as the kernel reads them (three arrays), from pixel k's `numerators(k)`.
struct NumeratorArrays {
    std::int64_t u[FastSampler::kBatch], v[FastSampler::kBatch], w[FastSampler::kBatch];
    template <class F>
    FastSampler::Batch batch(F numerators, const int* x, int y, int count) {
        for (int k = 0; k < count; ++k) {
            const PerspectiveNumerators p = numerators(k);
            u[k] = p.n[0];
            v[k] = p.n[1];
            w[k] = p.n[2];
        }
        FastSampler::Batch b;
        b.u = u;
        b.v = v;
        b.w = w;
        b.x = x;
        b.y = y;
        b.count = count;
        return b;
    }
    // A Numerators' batch: its arrays read in place, or the affine ones made here.
    FastSampler::Batch batch(const FastSampler::Numerators& n, const int* x, int y, int count) {
        FastSampler::Batch b;
        if (n.affine) {
            b = batch([&](int k) { return n.at(k); }, x, y, count);
        } else {
            b.u = n.u;
            b.v = n.v;
            b.w = n.w;
            b.x = x;
            b.y = y;
            b.count = count;
        }
        b.du = n.du;
        b.dv = n.dv;
        return b;
    }
};

} // namespace

void FastSampler::colour_batch(const Numerators& n, const int* x, int y, int count,
                               const Results& out) const {
    NumeratorArrays arrays;
    Batch b = arrays.batch(n, x, y, count);
    std::uint32_t colour[kBatch];
    b.color = colour;
    b.t_unrounded = out.t_unrounded;
    b.lambda = out.lambda;
    HWY_DYNAMIC_DISPATCH(sample_kernel)(tables_->constants, b);
    static_assert(std::endian::native == std::endian::little && sizeof(Rgba8) == 4,
                  "a packed colour's bytes are its channels, channel 0 first");
    std::memcpy(out.color, colour, sizeof(Rgba8) * std::size_t(count));
}

void FastSampler::stage_batch(const Numerators& n, const int* x, int y, int count,
                              StageSample* out) const {
    NumeratorArrays arrays;
    Batch b = arrays.batch(n, x, y, count);
    b.stages = out;
    HWY_DYNAMIC_DISPATCH(sample_kernel)(tables_->constants, b);
}

FastSample FastSampler::sample(const PerspectiveNumerators& n, int x, int y,
                               const ChainOffset* moved) const {
    FastSample s;
    const std::int64_t du = moved ? moved->du.raw() : 0, dv = moved ? moved->dv.raw() : 0;
    sample_batch(&n, &x, y, 1, &s, Outputs::All, moved ? &du : nullptr, moved ? &dv : nullptr);
    return s;
}

void FastSampler::sample_batch(const PerspectiveNumerators* n, const int* x, int y, int count,
                               FastSample* out, Outputs outputs, const std::int64_t* du,
                               const std::int64_t* dv) const {
    NumeratorArrays arrays;
    Batch b = arrays.batch([&](int k) { return n[k]; }, x, y, count);
    b.du = du;
    b.dv = dv;
    // The footprints in every case; the colour and T too for Outputs::All.
    b.footprints = out;
    std::uint32_t colour[kBatch];
    std::uint16_t t[kBatch];
    if (outputs == Outputs::All) {
        b.color = colour;
        b.t_unrounded = t;
    }
    HWY_DYNAMIC_DISPATCH(sample_kernel)(tables_->constants, b);
    if (outputs == Outputs::Footprints) return;
    for (int k = 0; k < count; ++k) {
        out[k].color = unpack_rgba8(colour[k]);
        out[k].t_unrounded = t[k];
    }
}

} // namespace texsim
#endif // HWY_ONCE
