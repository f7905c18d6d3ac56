// EXR output: the final colour and every stage's values and errors as channels, streamed one
// scanline at a time (memory does not grow with the frame).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>

#include "image_io/image_io.hpp"
#include "testbench/testbench.hpp"
#include "testbench/volume_trace.hpp"
#include "texsim/error.hpp"
#include "unit/freeform.hpp"

namespace texsim {

namespace {

using Extract = std::function<float(const PixelResult&)>;

struct ExrChannel {
    std::string name;
    Extract value;
    bool half = false;
};

const SampleResult* first_sample(const PixelResult& px) {
    if (px.texture) return &*px.texture;
    if (px.contour) return &px.contour->shape;
    return nullptr;
}

float max_color_error(const Rgba8& c, const std::array<double, 4>& g) {
    double e = 0;
    for (int k = 0; k < 4; ++k) e = std::max(e, std::fabs(double(c[k]) - g[k]));
    return float(e);
}

// ExrChannel of the first texture lookup's values; 0 where there is none.
ExrChannel sample_channel(std::string name, std::function<float(const SampleResult&)> f) {
    return {std::move(name), [f](const PixelResult& px) {
                const SampleResult* s = first_sample(px);
                return s ? f(*s) : 0.0f;
            }};
}

std::vector<ExrChannel> make_channels(const Pipeline& p) {
    std::vector<ExrChannel> c;
    for (int k = 0; k < 4; ++k) {
        c.push_back({std::string(1, "RGBA"[k]),
                     [k](const PixelResult& px) { return float(px.color[k]) / 255.0f; }, true});
    }
    c.push_back({"object", [](const PixelResult& px) { return float(px.object); }});
    c.push_back({"persp.u", [](const PixelResult& px) { return float(px.persp.u.to_double()); }});
    c.push_back({"persp.v", [](const PixelResult& px) { return float(px.persp.v.to_double()); }});
    c.push_back({"persp.w", [](const PixelResult& px) {
                     return float(std::ldexp(px.persp.w_mant.to_double(), px.persp.w_exp));
                 }});
    c.push_back({"persp.flags", [](const PixelResult& px) { return float(px.persp.flags); }});
    c.push_back(sample_channel(
        "lod.lambda", [](const SampleResult& s) { return float(s.lod.lambda.to_double()); }));
    c.push_back(
        sample_channel("lod.level", [](const SampleResult& s) { return float(s.lod.fine); }));
    c.push_back(
        sample_channel("lod.coarse", [](const SampleResult& s) { return float(s.lod.coarse); }));
    c.push_back(sample_channel(
        "lod.gamma", [](const SampleResult& s) { return float(s.lod.gamma.to_double()); }));
    c.push_back(
        sample_channel("addr.i0", [](const SampleResult& s) { return float(s.addr.fine.i[0]); }));
    c.push_back(
        sample_channel("addr.j0", [](const SampleResult& s) { return float(s.addr.fine.j[0]); }));
    c.push_back(sample_channel(
        "addr.alpha", [](const SampleResult& s) { return float(s.addr.fine.alpha.to_double()); }));
    c.push_back(sample_channel(
        "addr.beta", [](const SampleResult& s) { return float(s.addr.fine.beta.to_double()); }));
    // The LOD study (golden, unclamped λ of the three diameters).
    c.push_back(sample_channel("study.exact_d",
                               [](const SampleResult& s) { return float(s.study.paper_exact_d); }));
    c.push_back(
        sample_channel("study.z", [](const SampleResult& s) { return float(s.study.paper_z); }));
    c.push_back(sample_channel("study.ellipse",
                               [](const SampleResult& s) { return float(s.study.ellipse); }));
    if (p.freeform()) {
        // The free-form path: the quantised hit, the mapping and the curved-surface LOD flags.
        auto ff = [](std::string name, std::function<float(const FreeformResult&)> f) {
            return ExrChannel{std::move(name), [f](const PixelResult& px) {
                                  return px.freeform ? f(*px.freeform) : 0.0f;
                              }};
        };
        c.push_back(
            ff("hit.x", [](const FreeformResult& f) { return float(f.hit.coord.x.to_double()); }));
        c.push_back(
            ff("hit.y", [](const FreeformResult& f) { return float(f.hit.coord.y.to_double()); }));
        c.push_back(
            ff("hit.z", [](const FreeformResult& f) { return float(f.hit.coord.z.to_double()); }));
        c.push_back(
            ff("vol.u", [](const FreeformResult& f) { return float(f.map.u.to_double()); }));
        c.push_back(
            ff("vol.v", [](const FreeformResult& f) { return float(f.map.v.to_double()); }));
        c.push_back(
            ff("vol.w", [](const FreeformResult& f) { return float(f.map.w.to_double()); }));
        c.push_back(ff("vol.flags", [](const FreeformResult& f) { return float(f.map.flags); }));
        c.push_back(ff("surf.flags", [](const FreeformResult& f) { return float(f.lod.flags); }));
        if (p.freeform()->volume()) // tex3d.*, march.*, err.tex3d, err.march (volume_trace.hpp)
            for (VolumeExrChannel& v : volume_exr_channels(*p.freeform()->volume()))
                c.push_back({v.name, [f = v.value](const PixelResult& px) {
                                 return px.volume ? f(*px.volume) : 0.0f;
                             }});
    }
    if (p.has_contour()) {
        c.push_back({"contour.T", [](const PixelResult& px) {
                         return px.contour ? float(px.contour->out.t.to_double()) : 0.0f;
                     }});
    }
    // Errors, in LSBs of each stage's format.
    c.push_back({"err.persp.u", [](const PixelResult& px) {
                     return px.object < 0
                                ? 0.0f
                                : float(std::fabs(px.persp.u.to_double() - px.persp_local.u) * 256);
                 }});
    c.push_back({"err.persp.v", [](const PixelResult& px) {
                     return px.object < 0
                                ? 0.0f
                                : float(std::fabs(px.persp.v.to_double() - px.persp_local.v) * 256);
                 }});
    c.push_back(sample_channel("err.lod.lambda", [](const SampleResult& s) {
        return float(std::fabs(s.lod.lambda.to_double() - s.lambda_local) * 256);
    }));
    c.push_back(sample_channel("err.trilinear", [](const SampleResult& s) {
        return max_color_error(s.tri.color, s.color_local);
    }));
    if (p.has_contour()) {
        const double lsb = std::ldexp(1.0, int(p.scene().hardware.contour_frac_bits));
        c.push_back({"err.contour", [lsb](const PixelResult& px) {
                         return px.contour ? float(std::fabs(px.contour->out.t.to_double() -
                                                             px.contour->t_local) *
                                                   lsb)
                                           : 0.0f;
                     }});
    }
    c.push_back({"e2e.persp.u", [](const PixelResult& px) {
                     return px.object < 0
                                ? 0.0f
                                : float(std::fabs(px.persp.u.to_double() - px.persp_e2e.u) * 256);
                 }});
    c.push_back(sample_channel("e2e.lod.lambda", [](const SampleResult& s) {
        return float(std::fabs(s.lod.lambda.to_double() - s.lambda_e2e) * 256);
    }));
    c.push_back({"e2e.color",
                 [](const PixelResult& px) { return max_color_error(px.color, px.color_e2e); }});
    return c;
}

} // namespace

struct ExrSink::Impl {
    std::string path;
    std::unique_ptr<PendingFile> file; // where OpenImageIO writes (pending_file.hpp)
    std::vector<ExrChannel> channels;
    std::unique_ptr<image_io::ExrWriter> out;
    std::vector<float> row;
    int width = 0, x = 0;
};

std::vector<std::string> ExrSink::channel_names(const Pipeline& p) {
    std::vector<std::string> n;
    for (const ExrChannel& c : make_channels(p)) n.push_back(c.name);
    return n;
}

std::string ExrSink::date_time() {
    const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
    if (!epoch) return "";
    const std::string text = epoch;
    if (text.empty() || text.size() > 15 ||
        text.find_first_not_of("0123456789") != std::string::npos)
        throw InputError("SOURCE_DATE_EPOCH",
                         "bad value '" + text.substr(0, 40) +
                             "' (expected seconds since 1970, at most 15 digits)");
    const std::time_t t = static_cast<std::time_t>(std::stoll(text));
    std::tm utc{};
    char buf[64];
    if (!::gmtime_r(&t, &utc) || std::strftime(buf, sizeof buf, "%Y:%m:%d %H:%M:%S", &utc) == 0)
        throw InputError("SOURCE_DATE_EPOCH",
                         "bad value '" + text + "' (not a representable date)");
    return buf;
}

ExrSink::ExrSink(const Pipeline& p, const std::string& path) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = path;
    m.file = std::make_unique<PendingFile>(path);
    m.channels = make_channels(p);
    m.width = p.scene().camera.width;
    image_io::ExrSpec spec;
    spec.width = m.width;
    spec.height = p.scene().camera.height;
    for (const ExrChannel& c : m.channels) spec.channels.push_back({c.name, c.half});
    spec.alpha_channel = 3;
    spec.compression = "zip";
    spec.attributes = {{"texsim:scene", p.scene().file},
                       {"texsim:config", hash_hex(config_hash(p.scene().hardware))},
                       // OpenImageIO stamps the current time (capDate) unless DateTime is set.
                       {"DateTime", date_time()}};
    std::string error;
    m.out = image_io::module().create_exr(m.file->tmp(), spec, error);
    if (!m.out) throw InputError(path, "cannot write EXR: " + error);
    m.row.assign(std::size_t(m.width) * m.channels.size(), 0.0f);
}

ExrSink::~ExrSink() {
    // Closed (by the writer's destructor) before the PendingFile removes an unpublished
    // temporary.
    if (impl_) impl_->out.reset();
}

void ExrSink::pixel(const PixelResult& px) {
    Impl& m = *impl_;
    float* dst = &m.row[std::size_t(px.x) * m.channels.size()];
    for (std::size_t c = 0; c < m.channels.size(); ++c) dst[c] = m.channels[c].value(px);
}

void ExrSink::end_row(int y) {
    Impl& m = *impl_;
    std::string error;
    if (!m.out->write_scanline(y, m.row.data(), error))
        throw InputError(m.path, "cannot write EXR scanline: " + error);
}

void ExrSink::seal() {
    Impl& m = *impl_;
    std::string error;
    if (!m.out->close(error)) throw InputError(m.path, "cannot finish EXR: " + error);
}

void ExrSink::publish() {
    impl_->file->publish();
}

bool ExrSink::publishes_by_copy() const {
    return impl_->file->publishes_by_copy();
}

} // namespace texsim
