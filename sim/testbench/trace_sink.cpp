// The stage trace of a frame: which stages and fields a pipeline records (docs/trace_format.md
// lists them), and the records of each pixel.
#include <algorithm>

#include "testbench/testbench.hpp"
#include "testbench/volume_trace.hpp"
#include "unit/freeform.hpp"

namespace texsim {

namespace {

using trace::field;
using trace::FieldSpec;
using trace::StageSpec;

using U1 = UFixed<1, 1>;
using U3 = UFixed<3, 3>;
using U4 = UFixed<4, 4>;
using U8 = UFixed<8, 8>;
using U16 = UFixed<16, 16>;
using U32 = UFixed<32, 32>;
using S8 = SFixed<8, 8>;
using S16 = SFixed<16, 16>;
using S32 = SFixed<32, 32>;

// Stage slots of a pipeline's trace; a scene declares only the ones its pipeline has.
enum Slot {
    kPixel,
    kPersp,
    kTexLod,
    kTexAddr,
    kTexTri,
    kShapeLod,
    kShapeAddr,
    kShapeTri,
    kInsideTri,
    kOutsideTri,
    kContour,
    kTiming,
    kHit,
    kVolMap,
    kSurfLod,
    // A plane texture's chain (texsim/chain.hpp): each link's lookup, then the offsets.
    kLink1Persp,
    kLink1Lod,
    kLink1Addr,
    kLink1Tri,
    kLink2Persp,
    kLink2Lod,
    kLink2Addr,
    kLink2Tri,
    kTexChain,
    kSlotCount
};
constexpr int kLinkSlots = kLink2Persp - kLink1Persp; // per link: persp, lod, addr, tri
static_assert(kMaxChainLinks == 2 && kTexChain == kLink1Persp + kMaxChainLinks * kLinkSlots,
              "one set of link slots per chain link");

std::vector<FieldSpec> persp_fields() {
    return {field<TexCoord>("u"), field<TexCoord>("v"),       field<WMantissa>("w_mant"),
            field<S16>("w_exp"),  field<Reciprocal>("recip"), field<U3>("flags")};
}

void push_persp(std::vector<std::uint64_t>& b, const PerspectiveOut& p) {
    b = {trace::bits_of(p.u),      trace::bits_of(p.v),
         trace::bits_of(p.w_mant), trace::bits_of(S16::from_raw(p.w_exp)),
         trace::bits_of(p.recip),  p.flags};
}

std::vector<FieldSpec> lod_fields() {
    return {field<Lambda>("lambda"), field<U4>("fine"), field<U4>("coarse"),
            field<LodWeight>("gamma"), field<U3>("flags")};
}

std::vector<FieldSpec> addr_fields() {
    std::vector<FieldSpec> f;
    for (const char* lvl : {"f", "c"}) {
        const std::string l = lvl;
        for (const char* c : {"u", "v"}) {
            f.push_back(field<S16>(l + "block" + c));
            f.push_back(field<U3>(l + "local" + c));
            f.push_back(field<TexelWeight>(l + "weight" + c));
            f.push_back(field<U16>(l + "drop" + c));
        }
        for (int k = 0; k < 4; ++k) f.push_back(field<U32>(l + "addr" + std::to_string(k)));
        f.push_back(field<U4>(l + "border"));
    }
    f.push_back(field<U1>("two_levels"));
    return f;
}

std::vector<FieldSpec> tri_fields() {
    return {field<U8>("r"), field<U8>("g"), field<U8>("b"), field<U8>("t"),
            field<Blend>("t_unrounded")};
}

void push_lod(std::vector<std::uint64_t>& b, const LodOut& l) {
    b = {trace::bits_of(l.lambda), l.fine, l.coarse, trace::bits_of(l.gamma), l.flags};
}

void push_split(std::vector<std::uint64_t>& b, const CoordSplit& s) {
    b.push_back(trace::bits_of(S16::from_raw(s.block)));
    b.push_back(s.local);
    b.push_back(trace::bits_of(s.weight));
    b.push_back(s.drop);
}

void push_addr(std::vector<std::uint64_t>& b, const AddressOut& a) {
    b.clear();
    for (const LevelAddress* l : {&a.fine, &a.coarse}) {
        push_split(b, l->su);
        push_split(b, l->sv);
        for (int k = 0; k < 4; ++k) b.push_back(l->addr[k]);
        b.push_back(l->border_mask);
    }
    b.push_back(a.two_levels ? 1 : 0);
}

void push_tri(std::vector<std::uint64_t>& b, const TrilinearOut& t) {
    b = {t.color[0], t.color[1], t.color[2], t.color[3], trace::bits_of(t.unrounded[3])};
}

} // namespace

trace::Header TraceSink::make_header(const Pipeline& p, bool with_timing) {
    trace::Header h;
    h.model_version = TEXSIM_VERSION;
    h.config_hash = config_hash(p.scene().hardware);
    h.scene = p.scene().file;
    h.width = p.scene().camera.width;
    h.height = p.scene().camera.height;
    bool any_texture = false, any_shape = false, any_inside = false, any_outside = false;
    std::size_t links = 0, plane_links = 0; // the most links of any texture, of a plane's
    for (const Object& o : p.scene().objects) links = std::max(links, o.texture_chain.size());
    for (const PlaneSetup& s : p.planes()) {
        plane_links = std::max(plane_links, s.chain.size());
        any_texture = any_texture || s.texture.has_value();
        any_shape = any_shape || s.shape.has_value();
        any_inside = any_inside || s.inside.has_value();
        any_outside = any_outside || s.outside.has_value();
    }
    const FreeformPath* ff = p.freeform();
    if (ff) any_texture = any_texture || ff->any_texture();
    h.stages.push_back(StageSpec{
        "pixel",
        {field<S8>("object"), field<U8>("r"), field<U8>("g"), field<U8>("b"), field<U8>("a")}});
    // The timing model's cycles of the pixel (sim/timing, docs/timing.md), when it ran.
    if (with_timing)
        h.stages.push_back(StageSpec{"timing", {field<U32>("issue"), field<U32>("retire")}});
    h.stages.push_back(StageSpec{"persp", persp_fields()});
    // The free-form path (freeform.hpp): the ray unit's quantised hit, the volume mapping and
    // the curved-surface LOD terms; its λ, address and blend are the tex.* records.
    if (ff) {
        h.stages.push_back(
            StageSpec{"hit",
                      {field<ObjectCoord>("x"), field<ObjectCoord>("y"), field<ObjectCoord>("z"),
                       field<WMantissa>("d2_mant"), field<S16>("d2_exp"),
                       field<WMantissa>("d_mant"), field<S16>("d_exp")}});
        h.stages.push_back(StageSpec{"vol.map",
                                     {field<MappedCoord>("u"), field<MappedCoord>("v"),
                                      field<MappedCoord>("w"), field<U3>("flags")}});
        if (ff->any_texture())
            h.stages.push_back(StageSpec{"surf.lod",
                                         {field<Log2Value>("footprint"), field<Log2Value>("su"),
                                          field<Log2Value>("sv"), field<U3>("flags")}});
        if (ff->volume()) declare_volume_stages(*ff->volume(), h); // vol.l*, vol.chars, vol.march
    }
    // A chain's links are looked up before the texture they move.
    for (std::size_t k = 0; k < links; ++k) {
        const std::string l = "link" + std::to_string(k + 1);
        // A free form's link has no perspective stage (its U, V are the mapping's).
        if (k < plane_links) h.stages.push_back(StageSpec{l + ".persp", persp_fields()});
        h.stages.push_back(StageSpec{l + ".lod", lod_fields()});
        h.stages.push_back(StageSpec{l + ".addr", addr_fields()});
        h.stages.push_back(StageSpec{l + ".tri", tri_fields()});
    }
    if (links > 0)
        h.stages.push_back(StageSpec{"tex.chain",
                                     {field<TexCoord>("du"), field<TexCoord>("dv"),
                                      field<TexCoord>("u"), field<TexCoord>("v")}});
    if (any_texture) {
        h.stages.push_back(StageSpec{"tex.lod", lod_fields()});
        h.stages.push_back(StageSpec{"tex.addr", addr_fields()});
        h.stages.push_back(StageSpec{"tex.tri", tri_fields()});
    }
    if (any_shape) {
        h.stages.push_back(StageSpec{"shape.lod", lod_fields()});
        h.stages.push_back(StageSpec{"shape.addr", addr_fields()});
        h.stages.push_back(StageSpec{"shape.tri", tri_fields()});
        if (any_inside) h.stages.push_back(StageSpec{"inside.tri", tri_fields()});
        if (any_outside) h.stages.push_back(StageSpec{"outside.tri", tri_fields()});
        if (p.has_contour())
            h.stages.push_back(StageSpec{
                "contour",
                {field<ContourT>("T"), field<U8>("t8"), field<U8>("r"), field<U8>("g"),
                 field<U8>("b"), field<U8>("a"), field<Lambda>("lambda"), field<U1>("magnified"),
                 field<U8>("shift"), field<ContourGamma>("gamma"), field<ContourDelta>("delta")}});
    }
    return h;
}

TraceSink::TraceSink(const Pipeline& p, const std::string& path,
                     const std::vector<PixelCycles>* timing, trace::Writer::Piece piece)
    : header_(make_header(p, timing != nullptr)), file_(path, InPlace::stream),
      writer_(trace::Writer::Destination{path, file_.tmp(), !file_.writes_in_place()}, header_,
              piece),
      timing_(timing) {
    static const char* names[kSlotCount] = {
        "pixel",      "persp",       "tex.lod",    "tex.addr",    "tex.tri",   "shape.lod",
        "shape.addr", "shape.tri",   "inside.tri", "outside.tri", "contour",   "timing",
        "hit",        "vol.map",     "surf.lod",   "link1.persp", "link1.lod", "link1.addr",
        "link1.tri",  "link2.persp", "link2.lod",  "link2.addr",  "link2.tri", "tex.chain"};
    static_assert(sizeof(stage_ids_) / sizeof(stage_ids_[0]) >= kSlotCount);
    for (int s = 0; s < kSlotCount; ++s) stage_ids_[s] = header_.find_stage(names[s]);
    if (p.freeform() && p.freeform()->volume()) volume_trace_.emplace(header_);
}

void TraceSink::pixel(const PixelResult& px) {
    records(px, writer_);
}

std::uint64_t TraceSink::count(const PixelResult& px) {
    RecordCounter c;
    records(px, c);
    return c.records;
}

template <class Out>
void TraceSink::records(const PixelResult& px, Out& out) {
    auto emit = [&](Slot s) {
        if (stage_ids_[s] < header_.stages.size()) out.write(px.x, px.y, stage_ids_[s], bits_);
    };
    bits_ = {trace::bits_of(S8::from_raw(px.object)), px.color[0], px.color[1], px.color[2],
             px.color[3]};
    emit(kPixel);
    if (timing_) {
        const PixelCycles& c =
            (*timing_)[std::size_t(px.y) * std::size_t(header_.width) + std::size_t(px.x)];
        bits_ = {c.issue, c.retire};
        emit(kTiming);
    }
    if (px.object < 0) return;
    if (px.freeform) {
        const FreeformResult& f = *px.freeform;
        const SurfaceLodIn& h = f.hit;
        bits_ = {trace::bits_of(h.coord.x),
                 trace::bits_of(h.coord.y),
                 trace::bits_of(h.coord.z),
                 trace::bits_of(h.dist2.mant),
                 trace::bits_of(S16::from_raw(h.dist2.exp)),
                 trace::bits_of(h.plane_dist.mant),
                 trace::bits_of(S16::from_raw(h.plane_dist.exp))};
        emit(kHit);
        bits_ = {trace::bits_of(f.map.u), trace::bits_of(f.map.v), trace::bits_of(f.map.w),
                 f.map.flags};
        emit(kVolMap);
        if (px.texture) {
            bits_ = {trace::bits_of(f.lod.log2_footprint), trace::bits_of(f.lod.log2_su),
                     trace::bits_of(f.lod.log2_sv), f.lod.flags};
            emit(kSurfLod);
        }
    } else {
        push_persp(bits_, px.persp);
        emit(kPersp);
    }
    for (int k = 0; k < px.chain_count; ++k) {
        const ChainLookup& c = px.chain[std::size_t(k)];
        const int first = kLink1Persp + k * kLinkSlots;
        if (!px.freeform) {
            push_persp(bits_, c.persp);
            emit(Slot(first));
        }
        push_lod(bits_, c.sample.lod);
        emit(Slot(first + 1));
        push_addr(bits_, c.sample.addr);
        emit(Slot(first + 2));
        push_tri(bits_, c.sample.tri);
        emit(Slot(first + 3));
    }
    if (px.chain_count > 0) {
        bits_ = {trace::bits_of(px.offset.du), trace::bits_of(px.offset.dv),
                 trace::bits_of(px.moved_u), trace::bits_of(px.moved_v)};
        emit(kTexChain);
    }
    if (px.texture) {
        push_lod(bits_, px.texture->lod);
        emit(kTexLod);
        push_addr(bits_, px.texture->addr);
        emit(kTexAddr);
        push_tri(bits_, px.texture->tri);
        emit(kTexTri);
    }
    if (px.contour) {
        const ContourResult& c = *px.contour;
        push_lod(bits_, c.shape.lod);
        emit(kShapeLod);
        push_addr(bits_, c.shape.addr);
        emit(kShapeAddr);
        push_tri(bits_, c.shape.tri);
        emit(kShapeTri);
        if (c.inside_textured) {
            push_tri(bits_, c.inside.tri);
            emit(kInsideTri);
        }
        if (c.outside_textured) {
            push_tri(bits_, c.outside.tri);
            emit(kOutsideTri);
        }
        bits_ = {trace::bits_of(c.out.t),
                 c.out.t8,
                 c.out.color[0],
                 c.out.color[1],
                 c.out.color[2],
                 c.out.color[3],
                 trace::bits_of(c.out.lambda),
                 c.out.magnified ? 1u : 0u,
                 c.out.shift,
                 trace::bits_of(c.out.gamma),
                 trace::bits_of(c.out.delta)};
        emit(kContour);
    }
    if (px.volume && volume_trace_) volume_trace_->write(out, px.x, px.y, *px.volume);
}

} // namespace texsim
