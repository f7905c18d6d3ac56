// The image I/O module (libtexsim_oiio.so): image_io.hpp's table over OpenImageIO. Nothing of
// texsim's model is linked in; the callers turn a false result into their own errors.
#include "image_io/image_io.hpp"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>
#include <OpenImageIO/texture.h>
#include <OpenImageIO/ustring.h>

namespace texsim::image_io {
namespace {

class OiioReader final : public ImageReader {
public:
    OiioReader(std::unique_ptr<OIIO::ImageInput> in) : in_(std::move(in)) {
        const OIIO::ImageSpec& s = in_->spec();
        header_.width = s.width;
        header_.height = s.height;
        header_.depth = s.depth;
        header_.x = s.x;
        header_.y = s.y;
        header_.z = s.z;
        header_.full_origin = {s.full_x, s.full_y, s.full_z};
        header_.full_size = {s.full_width, s.full_height, s.full_depth};
        header_.channels = s.nchannels;
        header_.alpha_channel = s.alpha_channel;
        header_.deep = s.deep;
        header_.pixel_bytes = s.pixel_bytes(true);
    }
    ~OiioReader() override { in_->close(); }
    const ImageHeader& header() const override { return header_; }
    bool read_uint8(int channels, std::uint8_t* dst, std::string& error) override {
        return read(channels, OIIO::TypeDesc::UINT8, dst, error);
    }
    bool read_float(int channels, float* dst, std::string& error) override {
        return read(channels, OIIO::TypeDesc::FLOAT, dst, error);
    }

private:
    bool read(int channels, OIIO::TypeDesc type, void* dst, std::string& error) {
        // A truncated file can read "successfully" with the missing rows black; OpenImageIO
        // then still records the error, so has_error() is checked as well as the result.
        const bool ok = in_->read_image(0, 0, 0, channels, type, dst);
        if (ok && !in_->has_error()) return true;
        error = in_->geterror();
        return false;
    }
    std::unique_ptr<OIIO::ImageInput> in_;
    ImageHeader header_;
};

std::unique_ptr<ImageReader> open(const std::string& path, bool unassociated_alpha,
                                  std::string& error) {
    OIIO::ImageSpec config;
    if (unassociated_alpha) config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    if (!in) {
        error = OIIO::geterror();
        return nullptr;
    }
    return std::make_unique<OiioReader>(std::move(in));
}

class OiioExrWriter final : public ExrWriter {
public:
    explicit OiioExrWriter(std::unique_ptr<OIIO::ImageOutput> out) : out_(std::move(out)) {}
    ~OiioExrWriter() override {
        if (!closed_) out_->close();
    }
    bool write_scanline(int y, const float* row, std::string& error) override {
        if (out_->write_scanline(y, 0, OIIO::TypeDesc::FLOAT, row)) return true;
        error = out_->geterror();
        return false;
    }
    bool close(std::string& error) override {
        closed_ = true;
        if (out_->close()) return true;
        error = out_->geterror();
        return false;
    }

private:
    std::unique_ptr<OIIO::ImageOutput> out_;
    bool closed_ = false;
};

std::unique_ptr<ExrWriter> create_exr(const std::string& path, const ExrSpec& s,
                                      std::string& error) {
    OIIO::ImageSpec spec(s.width, s.height, int(s.channels.size()), OIIO::TypeDesc::FLOAT);
    spec.channelnames.clear();
    for (const ExrChannel& c : s.channels) {
        spec.channelnames.push_back(c.name);
        spec.channelformats.push_back(c.half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    }
    spec.alpha_channel = s.alpha_channel;
    spec.attribute("compression", s.compression);
    for (const auto& [key, value] : s.attributes) spec.attribute(key, value);
    auto out = OIIO::ImageOutput::create("exr");
    if (!out) {
        error = OIIO::geterror();
        return nullptr;
    }
    if (!out->open(path, spec)) {
        error = out->geterror();
        return nullptr;
    }
    return std::make_unique<OiioExrWriter>(std::move(out));
}

bool write_mip_tiff(const std::string& path, const std::vector<Rgba8Level>& levels,
                    std::string& error) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        error = "cannot create " + path + ": " + OIIO::geterror();
        return false;
    }
    const bool mipmap = out->supports("mipmap") != 0;
    for (std::size_t L = 0; L < levels.size(); ++L) {
        OIIO::ImageSpec spec(levels[L].width, levels[L].height, 4, OIIO::TypeDesc::UINT8);
        spec.tile_width = 16;
        spec.tile_height = 16;
        spec.channelnames = {"R", "G", "B", "A"};
        spec.alpha_channel = 3;
        spec.attribute("textureformat", "Plain Texture");
        const auto mode = L == 0   ? OIIO::ImageOutput::Create
                          : mipmap ? OIIO::ImageOutput::AppendMIPLevel
                                   : OIIO::ImageOutput::AppendSubimage;
        if (!out->open(path, spec, mode) ||
            !out->write_image(OIIO::TypeDesc::UINT8, levels[L].texels)) {
            error = out->geterror();
            return false;
        }
    }
    if (out->close()) return true;
    error = out->geterror();
    return false;
}

using OIIO::TextureOpt;

TextureOpt::Wrap oiio_wrap(TextureWrap w) {
    switch (w) {
    case TextureWrap::Periodic:
        return TextureOpt::WrapPeriodic;
    case TextureWrap::Mirror:
        return TextureOpt::WrapMirror;
    case TextureWrap::Clamp:
        return TextureOpt::WrapClamp;
    case TextureWrap::Black:
        return TextureOpt::WrapBlack;
    }
    return TextureOpt::WrapDefault;
}

TextureOpt oiio_options(const TextureOptions& o) {
    TextureOpt opt;
    opt.swrap = oiio_wrap(o.wrap_s);
    opt.twrap = oiio_wrap(o.wrap_t);
    opt.interpmode =
        o.interp == TextureInterp::Closest ? TextureOpt::InterpClosest : TextureOpt::InterpBilinear;
    opt.mipmode = o.mip == TextureMip::None       ? TextureOpt::MipModeNoMIP
                  : o.mip == TextureMip::OneLevel ? TextureOpt::MipModeOneLevel
                                                  : TextureOpt::MipModeTrilinear;
    return opt;
}

class OiioTextureLookups final : public TextureLookups {
public:
    OiioTextureLookups(const std::vector<std::string>& files,
                       const std::vector<TextureOptions>& options) {
        // The shared TextureSystem: create(false) + destroy() trips AddressSanitizer's
        // new-delete-type-mismatch inside libOpenImageIO 2.4.7 (tests/test_oiio_crosscheck.cpp).
        ts_ = OIIO::TextureSystem::create(true);
        ts_->attribute("automip", 0);
        ts_->attribute("autotile", 0);
        thread_info_ = ts_->get_perthread_info();
        for (const std::string& f : files)
            handles_.push_back(ts_->get_texture_handle(OIIO::ustring(f), thread_info_));
        for (const TextureOptions& o : options) options_.push_back(oiio_options(o));
    }
    ~OiioTextureLookups() override {
        ts_->invalidate_all(true);
        ts_->close_all();
        OIIO::TextureSystem::destroy(ts_);
    }
    bool run(const std::vector<TextureLookup>& lookups, double& sum, std::string& error) override {
        sum = 0;
        float r[4];
        for (const TextureLookup& l : lookups) {
            TextureOpt opt = options_[l.options]; // texture() may modify its options
            if (!ts_->texture(handles_[l.texture], thread_info_, opt, l.s, l.t, l.dsdx, l.dtdx,
                              l.dsdy, l.dtdy, 4, r)) {
                error = ts_->geterror();
                return false;
            }
            sum += double(r[0]);
        }
        return true;
    }

private:
    OIIO::TextureSystem* ts_ = nullptr;
    OIIO::TextureSystem::Perthread* thread_info_ = nullptr;
    std::vector<OIIO::TextureSystem::TextureHandle*> handles_;
    std::vector<TextureOpt> options_;
};

std::unique_ptr<TextureLookups> texture_lookups(const std::vector<std::string>& files,
                                                const std::vector<TextureOptions>& options,
                                                std::string&) {
    return std::make_unique<OiioTextureLookups>(files, options);
}

const Module kModule{kAbi, OIIO_VERSION_STRING, open, create_exr, write_mip_tiff, texture_lookups};

} // namespace
} // namespace texsim::image_io

extern "C" __attribute__((visibility("default"))) const texsim::image_io::Module*
texsim_image_io_module() {
    return &texsim::image_io::kModule;
}
