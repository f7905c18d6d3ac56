// Texture building (SPEC §4.3): the bit-exact box-filtered mip chain, procedural level-0
// images and image files read by OpenImageIO.
#include "texsim/texture.hpp"

#include <algorithm>
#include <memory>

#include <OpenImageIO/imageio.h>

#include "texsim/error.hpp"

namespace texsim {

std::vector<std::array<int, 2>> mip_sizes(int width, int height) {
    std::vector<std::array<int, 2>> sizes{{width, height}};
    while (width > 1 || height > 1) {
        width = std::max(1, width / 2);
        height = std::max(1, height / 2);
        sizes.push_back({width, height});
    }
    return sizes;
}

MipLevel box_filter(const MipLevel& fine) {
    MipLevel out;
    out.width = std::max(1, fine.width / 2);
    out.height = std::max(1, fine.height / 2);
    out.texels.resize(std::size_t(out.width) * out.height);
    for (int j = 0; j < out.height; ++j) {
        // A side of 1 has no partner: the single row (column) counts twice, so the four-tap
        // rounding (a + b + a + b + 2) >> 2 = (a + b + 1) >> 1 is still a 2-tap average.
        const int y0 = 2 * j, y1 = fine.height == 1 ? 0 : 2 * j + 1;
        for (int i = 0; i < out.width; ++i) {
            const int x0 = 2 * i, x1 = fine.width == 1 ? 0 : 2 * i + 1;
            const Rgba8 &a = fine.at(x0, y0), &b = fine.at(x1, y0), &c = fine.at(x0, y1),
                        &d = fine.at(x1, y1);
            Rgba8& o = out.at(i, j);
            for (int k = 0; k < 4; ++k) o[k] = std::uint8_t((a[k] + b[k] + c[k] + d[k] + 2) >> 2);
        }
    }
    return out;
}

MipChain build_mip_chain(std::string name, MipLevel level0) {
    MipChain chain;
    chain.name = std::move(name);
    chain.levels.push_back(std::move(level0));
    while (chain.levels.back().width > 1 || chain.levels.back().height > 1)
        chain.levels.push_back(box_filter(chain.levels.back()));
    return chain;
}

const std::array<Rgba8, 16>& mip_palette() {
    static const std::array<Rgba8, 16> palette{{
        {255, 0, 0, 255},     // 0 red
        {255, 128, 0, 255},   // 1 orange
        {255, 255, 0, 255},   // 2 yellow
        {0, 192, 0, 255},     // 3 green
        {0, 255, 255, 255},   // 4 cyan
        {0, 0, 255, 255},     // 5 blue
        {128, 0, 255, 255},   // 6 violet
        {255, 0, 255, 255},   // 7 magenta
        {255, 255, 255, 255}, // 8 white
        {128, 128, 128, 255}, // 9 grey
        {128, 64, 0, 255},    // 10 brown
        {255, 160, 192, 255}, // 11 pink
        {128, 128, 0, 255},   // 12 olive
        {0, 128, 128, 255},   // 13 teal
        {0, 0, 128, 255},     // 14 navy
        {0, 0, 0, 255},       // 15 black
    }};
    return palette;
}

MipLevel make_checker(int width, int height, int squares, const std::array<Rgba8, 2>& colors) {
    MipLevel l;
    l.width = width;
    l.height = height;
    l.texels.resize(std::size_t(width) * height);
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            const auto sx = std::int64_t(i) * squares / width;
            const auto sy = std::int64_t(j) * squares / height;
            l.at(i, j) = colors[std::size_t((sx + sy) & 1)];
        }
    return l;
}

MipLevel load_image(const std::string& file) {
    // Straight (unassociated) alpha: the file's values as stored, not premultiplied on read.
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(file, &config);
    if (!in) {
        std::string msg = OIIO::geterror();
        throw InputError(file, "cannot read image" + (msg.empty() ? "" : ": " + msg));
    }
    const OIIO::ImageSpec& spec = in->spec();
    const int w = spec.width, h = spec.height, nch = spec.nchannels;
    if (w < 1 || h < 1 || w > 16384 || h > 16384 || nch < 1)
        throw InputError(file, "image size " + std::to_string(w) + "x" + std::to_string(h) + "x" +
                                   std::to_string(nch) + " outside 1..16384 texels per side");
    std::vector<std::uint8_t> data(std::size_t(w) * h * nch);
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::UINT8, data.data())) {
        std::string msg = in->geterror();
        throw InputError(file, "cannot decode image" + (msg.empty() ? "" : ": " + msg));
    }
    in->close();
    int alpha = spec.alpha_channel;
    if (alpha < 0 || alpha >= nch) alpha = nch == 2 ? 1 : nch >= 4 ? 3 : -1;
    MipLevel l;
    l.width = w;
    l.height = h;
    l.texels.resize(std::size_t(w) * h);
    for (std::size_t p = 0; p < l.texels.size(); ++p) {
        const std::uint8_t* px = &data[p * nch];
        const bool gray = nch < 3;
        l.texels[p] = {px[0], gray ? px[0] : px[1], gray ? px[0] : px[2],
                       alpha >= 0 ? px[alpha] : std::uint8_t(255)};
    }
    return l;
}

MipChain make_texture(const TextureDesc& desc) {
    switch (desc.kind) {
    case TextureKind::Image:
        return build_mip_chain(desc.name, load_image(desc.file));
    case TextureKind::Checker:
        return build_mip_chain(desc.name,
                               make_checker(desc.width, desc.height, desc.squares, desc.colors));
    case TextureKind::MipColors: {
        // Flat levels, not box-filtered, so that the level a pixel samples shows as its colour.
        MipChain chain;
        chain.name = desc.name;
        const auto sizes = mip_sizes(desc.width, desc.height);
        for (std::size_t k = 0; k < sizes.size(); ++k) {
            MipLevel l;
            l.width = sizes[k][0];
            l.height = sizes[k][1];
            l.texels.assign(std::size_t(l.width) * l.height, mip_palette()[k]);
            chain.levels.push_back(std::move(l));
        }
        return chain;
    }
    case TextureKind::ContourGlyphs:
        return build_mip_chain(desc.name, make_glyph_texture(desc.text, desc.width, desc.height));
    }
    throw InputError(desc.name, "unknown texture kind");
}

} // namespace texsim
