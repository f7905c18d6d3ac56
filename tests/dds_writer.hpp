// A tiny DDS writer for tests and for the scenes' DDS textures (tests/make_dds.cpp): every
// level compressed by libsquish (squish::CompressImage, its default cluster fit), the header
// as Microsoft's DDS_HEADER documents it. Only what texsim reads; not a general writer.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include <squish.h>

#include "texsim/blockcodec.hpp"
#include "texsim/texture.hpp"

namespace texsim::testing {

inline void put_u32(std::string& s, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) s += char(v >> (8 * k) & 0xFF);
}

inline int squish_flags(BlockFormat f) {
    return f == BlockFormat::Bc1 ? squish::kDxt1 : squish::kDxt5;
}

// The blocks of one level, libsquish's compression of its texels.
inline std::vector<std::uint8_t> compress_level(BlockFormat f, const MipLevel& l) {
    std::vector<std::uint8_t> rgba;
    for (const Rgba8& t : l.texels) rgba.insert(rgba.end(), t.begin(), t.end());
    std::vector<std::uint8_t> blocks(
        std::size_t(squish::GetStorageRequirements(l.width, l.height, squish_flags(f))));
    squish::CompressImage(rgba.data(), l.width, l.height, blocks.data(), squish_flags(f));
    return blocks;
}

// The magic and the 124-byte header of a w × h file of `levels` levels.
inline std::string dds_header(BlockFormat f, int w, int h, int levels) {
    std::string s = "DDS ";
    const std::uint32_t linear =
        std::uint32_t((w + 3) / 4) * std::uint32_t((h + 3) / 4) * std::uint32_t(block_bytes(f));
    put_u32(s, 124);
    // CAPS | HEIGHT | WIDTH | PIXELFORMAT | MIPMAPCOUNT | LINEARSIZE
    put_u32(s, 0x1 | 0x2 | 0x4 | 0x1000 | 0x20000 | 0x80000);
    put_u32(s, std::uint32_t(h));
    put_u32(s, std::uint32_t(w));
    put_u32(s, linear);
    put_u32(s, 0); // depth
    put_u32(s, std::uint32_t(levels));
    for (int k = 0; k < 11; ++k) put_u32(s, 0);
    put_u32(s, 32);  // ddspf.dwSize
    put_u32(s, 0x4); // DDPF_FOURCC
    s += f == BlockFormat::Bc1 ? "DXT1" : "DXT5";
    for (int k = 0; k < 5; ++k) put_u32(s, 0);          // bit count, masks
    put_u32(s, 0x1000 | (levels > 1 ? 0x400008u : 0u)); // TEXTURE (| COMPLEX | MIPMAP)
    for (int k = 0; k < 4; ++k) put_u32(s, 0);          // caps2 … 4, reserved
    return s;
}

// A DDS file's bytes: the header, then each level's blocks.
inline std::string dds_bytes(BlockFormat f, const std::vector<MipLevel>& levels) {
    std::string s = dds_header(f, levels.front().width, levels.front().height, int(levels.size()));
    for (const MipLevel& l : levels) {
        const std::vector<std::uint8_t> b = compress_level(f, l);
        s.append(reinterpret_cast<const char*>(b.data()), b.size());
    }
    return s;
}

// A pattern with every kind of block: colour ramps along both axes (interpolated colours), a
// checker of 8-texel squares (two-colour blocks), and alpha: a ramp (BC3) or, for BC1,
// transparent texels (alpha 0) in some blocks, so that libsquish picks the 3-colour mode.
inline MipLevel dds_test_pattern(BlockFormat f, int w, int h) {
    MipLevel l;
    l.width = w;
    l.height = h;
    l.texels.resize(std::size_t(w) * std::size_t(h));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const bool dark = ((i / 8) + (j / 8)) & 1;
            const std::uint8_t r = std::uint8_t(i * 255 / std::max(1, w - 1));
            const std::uint8_t g = std::uint8_t(j * 255 / std::max(1, h - 1));
            const std::uint8_t b = dark ? 40 : 220;
            std::uint8_t a = 255;
            if (f == BlockFormat::Bc3)
                a = std::uint8_t((i * 7 + j * 3) & 255);
            else if ((i / 4 + j / 4) % 5 == 0 && (i + j) % 3 == 0)
                a = 0;
            l.at(i, j) = {r, g, b, a};
        }
    return l;
}

// The pattern's full chain (texsim's box filter) as a DDS of `levels` levels (0: all).
inline std::string dds_test_file(BlockFormat f, int w, int h, int levels = 0) {
    MipChain c = build_mip_chain("pattern", dds_test_pattern(f, w, h));
    if (levels > 0) c.levels.resize(std::size_t(levels));
    return dds_bytes(f, c.levels);
}

inline void write_file(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

} // namespace texsim::testing
