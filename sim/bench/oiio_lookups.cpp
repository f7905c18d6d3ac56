#include "bench/oiio_lookups.hpp"

#include <filesystem>
#include <random>
#include <stdexcept>

#include "image_io/image_io.hpp"

namespace texsim::bench {

namespace {

using image_io::TextureOptions;

image_io::TextureWrap oiio_wrap(Wrap w) {
    switch (w) {
    case Wrap::Repeat:
        return image_io::TextureWrap::Periodic;
    case Wrap::MirroredRepeat:
        return image_io::TextureWrap::Mirror;
    case Wrap::ClampToEdge:
        return image_io::TextureWrap::Clamp;
    case Wrap::ClampToBorder:
        return image_io::TextureWrap::Black;
    }
    return image_io::TextureWrap::Periodic;
}

TextureOptions make_opt(const TextureBinding& b, bool mipmap) {
    TextureOptions opt;
    opt.wrap_s = oiio_wrap(b.wrap_s);
    opt.wrap_t = oiio_wrap(b.wrap_t);
    opt.interp = b.filter == Filter::Nearest ? image_io::TextureInterp::Closest
                                             : image_io::TextureInterp::Bilinear;
    opt.mip = !mipmap                         ? image_io::TextureMip::None
              : b.filter == Filter::Trilinear ? image_io::TextureMip::Trilinear
                                              : image_io::TextureMip::OneLevel;
    return opt;
}

bool same(const TextureOptions& a, const TextureOptions& b) {
    return a.wrap_s == b.wrap_s && a.wrap_t == b.wrap_t && a.interp == b.interp && a.mip == b.mip;
}

} // namespace

void write_mip_tiff(const std::string& path, const MipChain& chain) {
    std::vector<image_io::Rgba8Level> levels;
    for (const MipLevel& l : chain.levels)
        levels.push_back({l.width, l.height, l.texels.data()->data()});
    std::string error;
    if (!image_io::module().write_mip_tiff(path, levels, error))
        throw std::runtime_error("OpenImageIO: " + error);
}

struct OiioLookups::Impl {
    std::filesystem::path dir;
    std::vector<TextureOptions> options;
    std::vector<image_io::TextureLookup> lookups;
    std::unique_ptr<image_io::TextureLookups> oiio;
};

OiioLookups::OiioLookups(const Pipeline& p) : impl_(std::make_unique<Impl>()) {
    std::random_device rd;
    impl_->dir = std::filesystem::temp_directory_path() /
                 ("texsim-bench-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(impl_->dir);
    std::vector<std::string> files;
    for (std::size_t i = 0; i < p.textures().size(); ++i) {
        files.push_back((impl_->dir / ("t" + std::to_string(i) + ".tif")).string());
        write_mip_tiff(files.back(), p.textures()[i]);
    }

    // Lookups share the TextureOpt of their (wrap, filter): one per distinct combination.
    const auto option_index = [&](const TextureOptions& o) {
        std::vector<TextureOptions>& all = impl_->options;
        for (std::size_t k = 0; k < all.size(); ++k)
            if (same(all[k], o)) return k;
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
        image_io::TextureLookup l;
        l.texture = std::uint32_t(b.binding.texture);
        l.options = std::uint32_t(option_index(make_opt(b.binding, scene.effects.mipmap)));
        l.s = float(g.u / tw);
        l.t = float(g.v / th);
        l.dsdx = float((gx.u - g.u) / tw);
        l.dtdx = float((gx.v - g.v) / th);
        l.dsdy = float((gy.u - g.u) / tw);
        l.dtdy = float((gy.v - g.v) / th);
        impl_->lookups.push_back(l);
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
    std::string error;
    impl_->oiio = image_io::module().texture_lookups(files, impl_->options, error);
    if (!impl_->oiio) throw std::runtime_error("OpenImageIO TextureSystem: " + error);
}

OiioLookups::~OiioLookups() {
    impl_->oiio.reset();
    std::error_code ec;
    std::filesystem::remove_all(impl_->dir, ec);
}

std::size_t OiioLookups::size() const {
    return impl_->lookups.size();
}

double OiioLookups::run_once() const {
    double sum = 0;
    std::string error;
    if (!impl_->oiio->run(impl_->lookups, sum, error))
        throw std::runtime_error("OpenImageIO texture(): " + error);
    return sum;
}

} // namespace texsim::bench
