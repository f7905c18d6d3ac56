#include "testbench/volume_trace.hpp"

#include <algorithm>
#include <cmath>

namespace texsim {

namespace {

using trace::field;
using U1 = UFixed<1, 1>;
using U3 = UFixed<3, 3>;
using U8 = UFixed<8, 8>;
using U16 = UFixed<16, 16>;
using U32 = UFixed<32, 32>;

std::string lookup_stage(std::size_t i) {
    return "vol.l" + std::to_string(i);
}

double lookup_error(const VolumeLookup& l, bool e2e) {
    return max_channel_error(l.out.color, e2e ? l.color_e2e : l.color_local);
}

} // namespace

double max_channel_error(const Rgba8& c, const std::array<double, 4>& golden) {
    double e = 0;
    for (std::size_t k = 0; k < 4; ++k) e = std::max(e, std::fabs(double(c[k]) - golden[k]));
    return e;
}

void declare_volume_stages(const VolumePath& v, trace::Header& h) {
    if (v.empty()) return;
    for (std::size_t i = 0; i < v.max_lookups(); ++i) {
        h.stages.push_back(trace::StageSpec{
            lookup_stage(i),
            {field<MappedCoord>("u"), field<MappedCoord>("v"), field<MappedCoord>("w"),
             field<U3>("mflags"), field<U16>("i0u"), field<U16>("i0v"), field<U16>("i0w"),
             field<BlendWeight>("wu"), field<BlendWeight>("wv"), field<BlendWeight>("ww"),
             field<U8>("r"), field<U8>("g"), field<U8>("b"), field<U8>("t")}});
    }
    h.stages.push_back(trace::StageSpec{"vol.chars",
                                        {field<U8>("r"), field<U8>("g"), field<U8>("b"),
                                         field<U8>("t"), field<U8>("ambient"), field<U8>("diffuse"),
                                         field<U8>("specular"), field<U1>("lit")}});
    if (v.has_march()) {
        h.stages.push_back(
            trace::StageSpec{"vol.march",
                             {field<MappedCoord>("entry_u"), field<MappedCoord>("entry_v"),
                              field<MappedCoord>("entry_w"), field<MappedCoord>("exit_u"),
                              field<MappedCoord>("exit_v"), field<MappedCoord>("exit_w"),
                              field<U32>("steps"), field<U32>("samples"), field<U8>("r"),
                              field<U8>("g"), field<U8>("b"), field<U8>("a")}});
    }
}

VolumeTraceWriter::VolumeTraceWriter(const trace::Header& h)
    : chars_id_(h.find_stage("vol.chars")), march_id_(h.find_stage("vol.march")),
      none_(h.stages.size()) {
    for (std::size_t i = 0;; ++i) {
        const std::size_t id = h.find_stage(lookup_stage(i));
        if (id == none_) break;
        lookup_ids_.push_back(id);
    }
}

template <class Out>
void VolumeTraceWriter::write(Out& w, int x, int y, const VolumePixel& v) {
    for (std::size_t i = 0; i < v.lookups.size() && i < lookup_ids_.size(); ++i) {
        const VolumeLookup& l = v.lookups[i];
        const auto& a = l.addr.axis;
        bits_ = {trace::bits_of(l.uvw[0]),
                 trace::bits_of(l.uvw[1]),
                 trace::bits_of(l.uvw[2]),
                 l.mapping.flags,
                 std::uint64_t(a[0].i0),
                 std::uint64_t(a[1].i0),
                 std::uint64_t(a[2].i0),
                 trace::bits_of(a[0].weight),
                 trace::bits_of(a[1].weight),
                 trace::bits_of(a[2].weight),
                 l.out.color[0],
                 l.out.color[1],
                 l.out.color[2],
                 l.out.color[3]};
        w.write(x, y, lookup_ids_[i], bits_);
    }
    if (v.march) {
        if (march_id_ != none_) {
            const MarchResult& m = *v.march;
            bits_ = {trace::bits_of(m.entry[0]),
                     trace::bits_of(m.entry[1]),
                     trace::bits_of(m.entry[2]),
                     trace::bits_of(m.exit[0]),
                     trace::bits_of(m.exit[1]),
                     trace::bits_of(m.exit[2]),
                     std::uint64_t(m.steps),
                     std::uint64_t(m.out.samples),
                     m.out.color[0],
                     m.out.color[1],
                     m.out.color[2],
                     m.out.color[3]};
            w.write(x, y, march_id_, bits_);
        }
        return;
    }
    if (chars_id_ != none_) {
        const Characteristics& c = v.chars;
        bits_ = {c.color[0], c.color[1], c.color[2], c.color[3],
                 c.ambient,  c.diffuse,  c.specular, v.lit ? 1u : 0u};
        w.write(x, y, chars_id_, bits_);
    }
}

template void VolumeTraceWriter::write(trace::Writer&, int, int, const VolumePixel&);
template void VolumeTraceWriter::write(RecordCounter&, int, int, const VolumePixel&);

std::vector<VolumeExrChannel> volume_exr_channels(const VolumePath& v) {
    std::vector<VolumeExrChannel> c;
    if (v.empty()) return c;
    for (int k = 0; k < 3; ++k) {
        c.push_back({std::string("tex3d.") + "uvw"[k], [k](const VolumePixel& p) {
                         if (p.march) return float(p.march->entry[std::size_t(k)].to_double());
                         return p.lookups.empty()
                                    ? 0.0f
                                    : float(p.lookups[0].uvw[std::size_t(k)].to_double());
                     }});
    }
    c.push_back({"tex3d.lookups", [](const VolumePixel& p) { return float(p.lookups.size()); }});
    if (v.has_march()) {
        c.push_back({"march.steps",
                     [](const VolumePixel& p) { return p.march ? float(p.march->steps) : 0.0f; }});
        c.push_back({"march.samples", [](const VolumePixel& p) {
                         return p.march ? float(p.march->out.samples) : 0.0f;
                     }});
    }
    c.push_back({"err.tex3d", [](const VolumePixel& p) {
                     double e = 0;
                     for (const VolumeLookup& l : p.lookups)
                         e = std::max(e, lookup_error(l, false));
                     return float(e);
                 }});
    c.push_back({"e2e.tex3d", [](const VolumePixel& p) {
                     double e = 0;
                     for (const VolumeLookup& l : p.lookups) e = std::max(e, lookup_error(l, true));
                     return float(e);
                 }});
    if (v.has_march()) {
        c.push_back(
            {"err.march", [](const VolumePixel& p) {
                 return p.march ? float(max_channel_error(p.march->out.color, p.march->color_local))
                                : 0.0f;
             }});
    }
    return c;
}

std::vector<ErrorStat> volume_error_stats() {
    std::vector<ErrorStat> s(4);
    s[0].name = "volume local";
    s[0].max_target = 1.0;
    s[1].name = "volume e2e";
    s[2].name = "march local";
    s[2].max_target = 1.0;
    s[3].name = "march e2e";
    for (ErrorStat& e : s) e.unit = "8-bit LSB";
    return s;
}

void add_volume_errors(std::vector<ErrorStat>& stats, std::size_t first, const VolumePixel& v,
                       const PixelResult& px) {
    for (const VolumeLookup& l : v.lookups) {
        stats[first].add(lookup_error(l, false), px);
        stats[first + 1].add(lookup_error(l, true), px);
    }
    if (v.march) {
        stats[first + 2].add(max_channel_error(v.march->out.color, v.march->color_local), px);
        stats[first + 3].add(max_channel_error(v.march->out.color, v.march->color_e2e), px);
    }
}

} // namespace texsim
