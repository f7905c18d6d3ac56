// DDS files of BC1 (FourCC "DXT1") and BC3 ("DXT5") blocks, every stored MIP level, parsed by
// texsim (docs/scenes.md, "dds" textures; the decoder: texsim/blockcodec.hpp).
//
// Strict: anything but a 2D BC1 / BC3 DDS whose header matches its data is an InputError
// naming the file, the header key and its value (the CLI exits 2): wrong magic, a header or
// pixel-format size other than 124 / 32, a missing required flag, an unsupported FourCC (or no
// FourCC), a cube map or volume, a size outside 1 … kMaxImageSide, a MIP count of 0 or more
// than the chain has, a linear size that is not level 0's bytes, truncated data, or bytes
// after the last level.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "texsim/blockcodec.hpp"

namespace texsim {

struct DdsLevel {
    int width = 0, height = 0;       // texels; level L is max(1, w >> L) × max(1, h >> L)
    int blocks_x = 0, blocks_y = 0;  // ⌈width/4⌉ × ⌈height/4⌉, row-major in `bytes`
    std::vector<std::uint8_t> bytes; // blocks_x · blocks_y · block_bytes(format), as stored
};
struct DdsImage {
    BlockFormat format = BlockFormat::Bc1;
    std::vector<DdsLevel> levels; // level 0 first, as many as the file stores
};

// Reads `file`; `where` (the scene's JSON path) prefixes errors. header_only: the header and
// the file's size are checked, no block is kept (levels' bytes empty).
DdsImage read_dds(const std::string& file, const std::string& where = "", bool header_only = false);

} // namespace texsim
