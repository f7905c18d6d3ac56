// DDS reader (include/texsim/dds.hpp): the 128-byte header parsed field by field, then the
// blocks of every stored MIP level, largest first. Little-endian fields, read byte by byte.
#include "texsim/dds.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/strict_json.hpp"
#include "texsim/error.hpp"
#include "texsim/texture.hpp"

namespace texsim {
namespace {

constexpr std::size_t kHeaderBytes = 4 + 124; // magic, DDS_HEADER
// dwFlags
constexpr std::uint32_t kDdsdHeight = 0x2, kDdsdWidth = 0x4, kDdsdPixelFormat = 0x1000,
                        kDdsdMipMapCount = 0x20000, kDdsdLinearSize = 0x80000,
                        kDdsdDepth = 0x800000;
constexpr std::uint32_t kDdpfFourCC = 0x4;                              // ddspf.dwFlags
constexpr std::uint32_t kCaps2Cubemap = 0x200, kCaps2Volume = 0x200000; // dwCaps2

std::uint32_t u32(const std::string& d, std::size_t at) {
    return std::uint32_t(std::uint8_t(d[at])) | std::uint32_t(std::uint8_t(d[at + 1])) << 8 |
           std::uint32_t(std::uint8_t(d[at + 2])) << 16 |
           std::uint32_t(std::uint8_t(d[at + 3])) << 24;
}

std::string hex(std::uint32_t v) {
    std::ostringstream s;
    s << "0x" << std::hex << v;
    return s.str();
}

// A FourCC as text when printable, else its hex value.
std::string fourcc_text(std::uint32_t v) {
    std::string s;
    for (int k = 0; k < 4; ++k) {
        const char c = char(v >> (8 * k) & 0xFF);
        if (c < 0x20 || c > 0x7E) return hex(v);
        s += c;
    }
    return "'" + s + "'";
}

class Reader {
public:
    Reader(std::string file, std::string where)
        : file_(std::move(file)), where_(std::move(where)) {}
    [[noreturn]] void fail(const std::string& what) const {
        const std::string f = "DDS file '" + printable_path(file_) + "'";
        throw InputError(where_.empty() ? f : where_, (where_.empty() ? "" : f + ": ") + what);
    }
    [[noreturn]] void bad_key(const char* key, const std::string& value,
                              const std::string& why) const {
        fail(std::string(key) + " = " + value + ": " + why);
    }

private:
    std::string file_, where_;
};

std::uint64_t level_bytes(int w, int h, BlockFormat f) {
    return std::uint64_t((w + 3) / 4) * std::uint64_t((h + 3) / 4) * std::uint64_t(block_bytes(f));
}

} // namespace

DdsImage read_dds(const std::string& file, const std::string& where, bool header_only) {
    const Reader r(file, where);
    std::ifstream in(file, std::ios::binary);
    if (!in) r.fail("cannot open");
    // The header first; the blocks only once the header and the file's size agree (no
    // allocation from an unchecked size).
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0, std::ios::beg);
    if (size < 0) r.fail("cannot read its size");
    const std::size_t file_bytes = std::size_t(size);
    std::string d(std::min(file_bytes, kHeaderBytes), '\0');
    if (!in.read(d.data(), std::streamsize(d.size()))) r.fail("read error");
    if (file_bytes < kHeaderBytes)
        r.fail("truncated: " + std::to_string(file_bytes) + " bytes, the magic and header need " +
               std::to_string(kHeaderBytes));
    if (d.compare(0, 4, "DDS ") != 0)
        r.bad_key("magic", fourcc_text(u32(d, 0)), "expected 'DDS ' (not a DDS file)");
    const std::size_t h = 4;
    if (const std::uint32_t v = u32(d, h + 0); v != 124)
        r.bad_key("dwSize", std::to_string(v), "expected 124");
    const std::uint32_t flags = u32(d, h + 4);
    for (const auto& [bit, name] :
         {std::pair{kDdsdHeight, "DDSD_HEIGHT"}, std::pair{kDdsdWidth, "DDSD_WIDTH"},
          std::pair{kDdsdPixelFormat, "DDSD_PIXELFORMAT"}})
        if (!(flags & bit)) r.bad_key("dwFlags", hex(flags), std::string("lacks ") + name);
    const std::uint32_t height = u32(d, h + 8), width = u32(d, h + 12);
    for (const auto& [v, key] : {std::pair{width, "dwWidth"}, std::pair{height, "dwHeight"}})
        if (v < 1 || v > std::uint32_t(kMaxImageSide))
            r.bad_key(key, std::to_string(v),
                      "expected 1 … " + std::to_string(kMaxImageSide) + " texels");
    if ((flags & kDdsdDepth) && u32(d, h + 20) > 1)
        r.bad_key("dwDepth", std::to_string(u32(d, h + 20)), "a volume; 2D textures only");
    if (const std::uint32_t caps2 = u32(d, h + 108); caps2 & (kCaps2Cubemap | kCaps2Volume))
        r.bad_key("dwCaps2", hex(caps2), "a cube map or volume; 2D textures only");
    if (const std::uint32_t v = u32(d, h + 72); v != 32)
        r.bad_key("ddspf.dwSize", std::to_string(v), "expected 32");
    if (const std::uint32_t pf = u32(d, h + 76); !(pf & kDdpfFourCC))
        r.bad_key("ddspf.dwFlags", hex(pf),
                  "no DDPF_FOURCC (uncompressed); BC1 'DXT1' and BC3 'DXT5' are supported");
    const std::uint32_t fourcc = u32(d, h + 80);
    DdsImage img;
    if (fourcc == u32("DXT1", 0))
        img.format = BlockFormat::Bc1;
    else if (fourcc == u32("DXT5", 0))
        img.format = BlockFormat::Bc3;
    else
        r.bad_key("ddspf.dwFourCC", fourcc_text(fourcc),
                  "unsupported; BC1 'DXT1' and BC3 'DXT5' are supported");
    const auto chain = mip_sizes(int(width), int(height));
    std::uint32_t levels = 1;
    if (flags & kDdsdMipMapCount) {
        levels = u32(d, h + 24);
        if (levels < 1 || levels > chain.size())
            r.bad_key("dwMipMapCount", std::to_string(levels),
                      "expected 1 … " + std::to_string(chain.size()) + " for " +
                          std::to_string(width) + "x" + std::to_string(height));
    }
    if (flags & kDdsdLinearSize) {
        const std::uint64_t expect = level_bytes(int(width), int(height), img.format);
        if (const std::uint32_t v = u32(d, h + 16); v != expect)
            r.bad_key("dwPitchOrLinearSize", std::to_string(v),
                      "expected " + std::to_string(expect) + " (level 0's bytes)");
    }
    std::uint64_t total = 0;
    for (std::uint32_t L = 0; L < levels; ++L)
        total += level_bytes(chain[L][0], chain[L][1], img.format);
    if (file_bytes < kHeaderBytes + total)
        r.fail("truncated: " + std::to_string(file_bytes - kHeaderBytes) + " bytes of blocks, " +
               std::to_string(levels) + " MIP levels of " + to_string(img.format) + " need " +
               std::to_string(total));
    if (file_bytes > kHeaderBytes + total)
        r.fail(std::to_string(file_bytes - kHeaderBytes - total) +
               " bytes after the last MIP level (dwMipMapCount = " + std::to_string(levels) + ", " +
               std::to_string(width) + "x" + std::to_string(height) + " " + to_string(img.format) +
               ")");
    for (std::uint32_t L = 0; L < levels; ++L) {
        DdsLevel l;
        l.width = chain[L][0];
        l.height = chain[L][1];
        l.blocks_x = (l.width + 3) / 4;
        l.blocks_y = (l.height + 3) / 4;
        if (!header_only) {
            l.bytes.resize(std::size_t(level_bytes(l.width, l.height, img.format)));
            if (!in.read(reinterpret_cast<char*>(l.bytes.data()), std::streamsize(l.bytes.size())))
                r.fail("read error in MIP level " + std::to_string(L));
        }
        img.levels.push_back(std::move(l));
    }
    return img;
}

} // namespace texsim
