#include "bench/oiio_lookups.hpp"

#include <filesystem>
#include <random>
#include <stdexcept>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <OpenImageIO/ustring.h>

namespace texsim::bench {

namespace {

using OIIO::TextureOpt;

TextureOpt::Wrap oiio_wrap(Wrap w) {
    switch (w) {
    case Wrap::Repeat:
        return TextureOpt::WrapPeriodic;
    case Wrap::MirroredRepeat:
        return TextureOpt::WrapMirror;
    case Wrap::ClampToEdge:
        return TextureOpt::WrapClamp;
    case Wrap::ClampToBorder:
        return TextureOpt::WrapBlack;
    }
    return TextureOpt::WrapDefault;
}

TextureOpt make_opt(const TextureBinding& b, bool mipmap) {
    TextureOpt opt;
    opt.swrap = oiio_wrap(b.wrap_s);
    opt.twrap = oiio_wrap(b.wrap_t);
    opt.interpmode =
        b.filter == Filter::Nearest ? TextureOpt::InterpClosest : TextureOpt::InterpBilinear;
    opt.mipmode = !mipmap                         ? TextureOpt::MipModeNoMIP
                  : b.filter == Filter::Trilinear ? TextureOpt::MipModeTrilinear
                                                  : TextureOpt::MipModeOneLevel;
    return opt;
}

} // namespace

void write_mip_tiff(const std::string& path, const MipChain& chain) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw std::runtime_error("OpenImageIO: cannot create " + path);
    const bool mipmap = out->supports("mipmap") != 0;
    for (int L = 0; L < chain.levels_count(); ++L) {
        const MipLevel& l = chain.levels[std::size_t(L)];
        OIIO::ImageSpec spec(l.width, l.height, 4, OIIO::TypeDesc::UINT8);
        spec.tile_width = 16;
        spec.tile_height = 16;
        spec.channelnames = {"R", "G", "B", "A"};
        spec.alpha_channel = 3;
        spec.attribute("textureformat", "Plain Texture");
        const auto mode = L == 0   ? OIIO::ImageOutput::Create
                          : mipmap ? OIIO::ImageOutput::AppendMIPLevel
                                   : OIIO::ImageOutput::AppendSubimage;
        if (!out->open(path, spec, mode) ||
            !out->write_image(OIIO::TypeDesc::UINT8, l.texels.data()))
            throw std::runtime_error("OpenImageIO: " + out->geterror());
    }
    if (!out->close()) throw std::runtime_error("OpenImageIO: " + out->geterror());
}

struct OiioLookups::Impl {
    std::filesystem::path dir;
    OIIO::TextureSystem* ts = nullptr;
    OIIO::TextureSystem::Perthread* thread_info = nullptr;
    std::vector<OIIO::TextureSystem::TextureHandle*> handles;
    std::vector<TextureOpt> options;
};

OiioLookups::OiioLookups(const Pipeline& p) : impl_(std::make_unique<Impl>()) {
    std::random_device rd;
    impl_->dir = std::filesystem::temp_directory_path() /
                 ("texsim-bench-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(impl_->dir);
    // The shared TextureSystem (see tests/test_oiio_crosscheck.cpp on create(false)).
    impl_->ts = OIIO::TextureSystem::create(true);
    impl_->ts->attribute("automip", 0);
    impl_->ts->attribute("autotile", 0);
    impl_->thread_info = impl_->ts->get_perthread_info();
    for (std::size_t i = 0; i < p.textures().size(); ++i) {
        const std::string file = (impl_->dir / ("t" + std::to_string(i) + ".tif")).string();
        write_mip_tiff(file, p.textures()[i]);
        impl_->handles.push_back(
            impl_->ts->get_texture_handle(OIIO::ustring(file), impl_->thread_info));
    }

    // Lookups share the TextureOpt of their (wrap, filter): one per distinct combination.
    const auto option_index = [&](const TextureOpt& o) {
        std::vector<TextureOpt>& all = impl_->options;
        for (std::size_t k = 0; k < all.size(); ++k)
            if (all[k].swrap == o.swrap && all[k].twrap == o.twrap &&
                all[k].interpmode == o.interpmode && all[k].mipmode == o.mipmode)
                return k;
        all.push_back(o);
        return all.size() - 1;
    };
    const Scene& scene = p.scene();
    const int w = scene.camera.width, h = scene.camera.height;
    const auto add = [&](const BoundTexture& b, int x, int y) {
        // (s, t) of the exact plane at the pixel and one pixel right and down.
        const double tw = b.chain->levels[0].width, th = b.chain->levels[0].height;
        const PerspectiveGolden g = perspective_golden_exact(b.persp, x, y);
        const PerspectiveGolden gx = perspective_golden_exact(b.persp, x + 1, y);
        const PerspectiveGolden gy = perspective_golden_exact(b.persp, x, y + 1);
        OiioLookup l;
        l.texture = std::uint32_t(b.binding.texture);
        l.binding = std::uint32_t(option_index(make_opt(b.binding, scene.effects.mipmap)));
        l.s = float(g.u / tw);
        l.t = float(g.v / th);
        l.dsdx = float((gx.u - g.u) / tw);
        l.dtdx = float((gx.v - g.v) / th);
        l.dsdy = float((gy.u - g.u) / tw);
        l.dtdy = float((gy.v - g.v) / th);
        lookups_.push_back(l);
    };
    for (int y = 0; y < h; ++y) {
        std::vector<PerspectiveNumerators> rows = p.start_row(0, y);
        for (int x = 0; x < w; ++x) {
            const PixelResult px = p.evaluate(x, y, rows);
            p.step_row(rows);
            if (px.object < 0) continue;
            const PlaneSetup& plane = p.planes()[std::size_t(px.object)];
            for (const std::optional<BoundTexture>* b :
                 {&plane.texture, &plane.shape, &plane.inside, &plane.outside})
                if (*b) add(**b, x, y);
        }
    }
}

OiioLookups::~OiioLookups() {
    impl_->ts->invalidate_all(true);
    impl_->ts->close_all();
    OIIO::TextureSystem::destroy(impl_->ts);
    std::error_code ec;
    std::filesystem::remove_all(impl_->dir, ec);
}

double OiioLookups::run_once() const {
    double sum = 0;
    float r[4];
    for (const OiioLookup& l : lookups_) {
        TextureOpt opt = impl_->options[l.binding]; // texture() may modify its options
        if (!impl_->ts->texture(impl_->handles[l.texture], impl_->thread_info, opt, l.s, l.t,
                                l.dsdx, l.dtdx, l.dsdy, l.dtdy, 4, r))
            throw std::runtime_error("OpenImageIO texture(): " + impl_->ts->geterror());
        sum += double(r[0]);
    }
    return sum;
}

} // namespace texsim::bench
