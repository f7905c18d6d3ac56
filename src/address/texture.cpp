// Texture building (SPEC §4.3): the bit-exact box-filtered mip chain, procedural level-0
// images and image files read by OpenImageIO.
#include "texsim/texture.hpp"

#include <algorithm>
#include <cstring>
#include <memory>

#include "core/strict_json.hpp"
#include "image_io/image_io.hpp"
#include "texsim/dds.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"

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

namespace {

[[noreturn]] void fail_image(const std::string& file, const std::string& where,
                             const std::string& what) {
    if (where.empty()) throw InputError(printable_path(file), "cannot read image: " + what);
    throw InputError(where, "cannot read image '" + printable_path(file) + "': " + what);
}

// OpenImageIO's message, first line only (a truncated TIFF gives one line per missing strip).
std::string oiio_message(std::string msg, const char* fallback) {
    if (const auto nl = msg.find('\n'); nl != std::string::npos) msg.resize(nl);
    return msg.empty() ? fallback : printable(msg, 200);
}

// The file opened, its header within the limits (texture.hpp).
std::unique_ptr<image_io::ImageReader> open_image(const std::string& file,
                                                  const std::string& where) {
    if (const std::string why = image_io::not_a_regular_file(file); !why.empty())
        fail_image(file, where, why);
    // Straight (unassociated) alpha: the file's values as stored, not premultiplied on read.
    std::string error;
    auto in = image_io::module().open(file, /*unassociated_alpha=*/true, error);
    if (!in) fail_image(file, where, oiio_message(error, "not an image OpenImageIO reads"));
    const image_io::ImageHeader& spec = in->header();
    if (spec.deep) fail_image(file, where, "a deep image (several samples per texel)");
    if (spec.width < 1 || spec.height < 1 || spec.width > kMaxImageSide ||
        spec.height > kMaxImageSide || spec.depth != 1)
        fail_image(file, where,
                   "size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + "x" +
                       std::to_string(spec.depth) + "; 2D images of 1 to " +
                       std::to_string(kMaxImageSide) + " texels a side are supported");
    if (spec.channels < 1) fail_image(file, where, "no channels");
    const std::uint64_t bytes =
        std::uint64_t(spec.width) * std::uint64_t(spec.height) * spec.pixel_bytes;
    if (bytes > kMaxImageBytes)
        fail_image(
            file, where,
            std::to_string(spec.width) + "x" + std::to_string(spec.height) + " texels of " +
                std::to_string(spec.channels) + " channels, " + std::to_string(spec.pixel_bytes) +
                " bytes a texel: " + std::to_string(bytes) + " bytes, more than the limit of " +
                std::to_string(kMaxImageBytes) + " (1 GiB)");
    return in;
}

} // namespace

void check_image_header(const std::string& file, const std::string& where) {
    open_image(file, where);
}

MipLevel load_image(const std::string& file, const std::string& where) {
    auto in = open_image(file, where);
    const image_io::ImageHeader& spec = in->header();
    const int w = spec.width, h = spec.height, nch = spec.channels;
    // Not zeroed: OpenImageIO writes every byte, or reports an error and the buffer is dropped
    // (pages of a failed read are never touched).
    const auto data = std::make_unique_for_overwrite<std::uint8_t[]>(std::size_t(w) * h * nch);
    std::string error;
    if (!in->read_uint8(nch, data.get(), error))
        fail_image(file, where, "cannot decode: " + oiio_message(error, "read error"));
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

Rgba8 texel_at(const MipChain& chain, int level, int i, int j) {
    const MipLevel& l = chain.levels[std::size_t(level)];
    if (!chain.compressed) return l.at(i, j);
    const BlockFormat f = chain.compressed->format;
    const StoredTexel t = stored_texel(*chain.compressed, level, i, j, l.width, l.height);
    return decode_texel(f, load_block(f, &l.blocks[std::size_t(t.block) * block_bytes(f)]), t.x,
                        t.y);
}

std::array<double, 4> texel_golden(const MipChain& chain, int level, int i, int j) {
    const MipLevel& l = chain.levels[std::size_t(level)];
    if (!chain.compressed) {
        const Rgba8& t = l.at(i, j);
        return {double(t[0]), double(t[1]), double(t[2]), double(t[3])};
    }
    const BlockFormat f = chain.compressed->format;
    const StoredTexel t = stored_texel(*chain.compressed, level, i, j, l.width, l.height);
    return decode_texel_golden(f, load_block(f, &l.blocks[std::size_t(t.block) * block_bytes(f)]),
                               t.x, t.y);
}

MipChain make_compressed_chain(std::string name, const std::string& file, int du, int dv,
                               const std::string& where) {
    DdsImage dds = read_dds(file, where);
    MipChain chain;
    chain.name = std::move(name);
    chain.compressed = BlockGrid{dds.format, du, dv};
    for (DdsLevel& d : dds.levels) {
        MipLevel l;
        l.width = d.width;
        l.height = d.height;
        l.blocks = std::move(d.bytes);
        chain.levels.push_back(std::move(l));
    }
    // The batched path gathers decoded texels: each made by the one decoder, through texel_at.
    for (int L = 0; L < chain.levels_count(); ++L) {
        MipLevel& l = chain.levels[std::size_t(L)];
        l.texels.resize(std::size_t(l.width) * std::size_t(l.height));
        for (int j = 0; j < l.height; ++j)
            for (int i = 0; i < l.width; ++i) l.at(i, j) = texel_at(chain, L, i, j);
    }
    return chain;
}

MipChain make_texture(const TextureDesc& desc) {
    switch (desc.kind) {
    case TextureKind::Dds:
        return make_compressed_chain(desc.name, desc.file, desc.block_offset[0],
                                     desc.block_offset[1], desc.where);
    case TextureKind::Image:
        return build_mip_chain(desc.name, load_image(desc.file, desc.where));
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
        try {
            return build_mip_chain(desc.name,
                                   make_glyph_texture(desc.text, desc.width, desc.height));
        } catch (const InputError& e) {
            if (desc.where.empty()) throw;
            throw InputError(desc.where, e.what());
        }
    }
    throw InputError(desc.where.empty() ? printable(desc.name) : desc.where,
                     "unknown texture kind");
}

} // namespace texsim
