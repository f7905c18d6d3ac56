// Texture images and their mip chains (SPEC §4.3): 8-bit RGBT texels, level 0 from an image
// file (any format OpenImageIO reads) or a procedural generator, levels 1… by a bit-exact 2×2
// box filter with rounding.
//
// Non-power-of-two sizes: level L+1 is max(1, ⌊w_L/2⌋) × max(1, ⌊h_L/2⌋) (Vulkan's rule); each
// texel averages the 2×2 block at (2i, 2j) of level L, and a last odd row or column of level L
// is dropped. A side of 1 averages its single column (row) pairwise. The chain ends at 1×1.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "texsim/blockcodec.hpp"
#include "texsim/texel.hpp"

namespace texsim {

struct TextureDesc; // texsim/scene.hpp

struct MipLevel {
    int width = 0, height = 0;
    // Row-major, row 0 = t 0 (top). A block-compressed level: every texel decoded once when
    // the texture is built, by texel_at (the decoder stage), for the batched path's gathers.
    std::vector<Rgba8> texels;
    // A block-compressed level: its blocks as the DDS stores them (row-major, ⌈w/4⌉ × ⌈h/4⌉,
    // block_bytes(format) each); empty for an uncompressed level.
    std::vector<std::uint8_t> blocks;
    const Rgba8& at(int i, int j) const { return texels[std::size_t(j) * width + i]; }
    Rgba8& at(int i, int j) { return texels[std::size_t(j) * width + i]; }
};

// A block-compressed chain's format and the offset of its block grid against the texel grid
// (the paper's du, dv; docs/stage_blockcodec.md): at level L the grid is offset by du >> L,
// dv >> L (the paper's du/2 one level down), so the texture's texel (i, j) of level L is the
// stored texel ((i − (du >> L)) mod w_L, (j − (dv >> L)) mod h_L).
struct BlockGrid {
    BlockFormat format = BlockFormat::Bc1;
    int du = 0, dv = 0; // level 0's offset, 0 … 3 each
};

struct MipChain {
    std::string name;
    std::vector<MipLevel> levels;        // level 0 first
    std::optional<BlockGrid> compressed; // a "dds" texture: levels hold blocks
    int levels_count() const { return int(levels.size()); }
};

// Where texel (i, j) (0 … w−1, 0 … h−1) of level L of a compressed chain is stored: its
// block (row-major in the level) and its position (x, y) in the block.
struct StoredTexel {
    int block = 0, x = 0, y = 0;
};
constexpr int grid_offset(int offset, int level) {
    return offset >> level;
}
constexpr StoredTexel stored_texel(const BlockGrid& g, int level, int i, int j, int w, int h) {
    // i − du_L is below 0 only for the first du_L ≤ 3 texels: the modulus only there.
    int si = i - grid_offset(g.du, level), sj = j - grid_offset(g.dv, level);
    if (si < 0) si = (si % w + w) % w;
    if (sj < 0) sj = (sj % h + h) % h;
    return {(sj >> 2) * ((w + 3) >> 2) + (si >> 2), si & 3, sj & 3};
}
// The texel the functional fetch reads: an uncompressed level's texel, or a compressed
// level's decoded from its block by decode_texel.
Rgba8 texel_at(const MipChain& chain, int level, int i, int j);
// The same texel as the goldens read it, 0 … 255 in double: an uncompressed level's, or a
// compressed level's by the format's decode rule in double (decode_texel_golden), unrounded.
std::array<double, 4> texel_golden(const MipChain& chain, int level, int i, int j);

// (sum of the four + 2) >> 2 per channel; the same in the golden (exact integers).
MipLevel box_filter(const MipLevel& fine);
MipChain build_mip_chain(std::string name, MipLevel level0);
// Sizes of every level of a w × h chain (the rule above), level 0 first.
std::vector<std::array<int, 2>> mip_sizes(int width, int height);
// A "dds" texture: the file's blocks and every stored level (no box filter; the chain has as
// many levels as the file), the grid offset (du, dv), the decoded texels.
MipChain make_compressed_chain(std::string name, const std::string& file, int du, int dv,
                               const std::string& where = "");
// From the scene's description: loads the image or runs the generator; an InputError names
// desc.where (the scene file and JSON path) and the image file. MipColors gives each level its
// own flat colour (palette in docs).
MipChain make_texture(const TextureDesc& desc);

// Limits on an image file, checked on its header before any pixel is allocated or read
// (docs/scenes.md, "Input limits"): 1 … kMaxImageSide texels a side, flat (not deep), 2D, and
// width × height × the bytes of one pixel in the file's own format (channels × bytes per
// channel) at most kMaxImageBytes (1 GiB; a 16384² RGBA8 image is exactly that).
constexpr int kMaxImageSide = 16384;
constexpr std::uint64_t kMaxImageBytes = std::uint64_t(1) << 30;

// Opens `file` and checks its type (a regular file) and header against the limits above;
// InputError otherwise. `where` ("scene.json: textures.t.file") names what chose the file;
// with none, the error names the file alone.
void check_image_header(const std::string& file, const std::string& where = "");

// An image file as level 0: any format OpenImageIO reads, converted to 8 bits per channel by
// OpenImageIO (no colour-space conversion). 1 channel: gray → RGB, T = 255; 2: gray, alpha;
// 3: RGB, T = 255; 4+: RGB and the alpha channel (channel 3 if the file names none). The
// header checks above come first; any read error OpenImageIO reports (a truncated file
// included) is an InputError, never a partly black texture.
MipLevel load_image(const std::string& file, const std::string& where = "");
// Checker of `squares` × `squares` squares, colors[0] at the top left: texel (i, j) is in square
// (⌊i·n/w⌋, ⌊j·n/h⌋), colour colors[(sx + sy) & 1].
MipLevel make_checker(int width, int height, int squares, const std::array<Rgba8, 2>& colors);
// The MipColors palette: level L is mip_palette()[L] (16 distinct opaque colours; a chain has at
// most 15 levels).
const std::array<Rgba8, 16>& mip_palette();

// Contour glyphs: a distance-like T channel, 0.5 (0x80) on the edge, rising 1/1.5 per texel
// inside (so that the rendered edge is 1.5 pixels wide under magnification), RGB white.
// T = clamp(0.5 + sd/1.5, 0, 1) stored as min(255, ⌊T·256 + 0.5⌋), sd the signed distance in
// texels from the texel centre to the stroke outline (inside positive). Glyphs (stroke font
// on a 4 × 6 unit grid in a 6 × 8 unit cell, stroke 1 unit wide) fill the texture left to
// right, one cell of width w/n per character, scaled uniformly by k = min(w/n/6, h/8) and
// centred in the cell. Characters: A E I M S T X 0-9 + - o (circle) and space; any other
// throws InputError.
MipLevel make_glyph_texture(const std::string& text, int width, int height);
// The supported glyph characters, for validation and docs.
const std::string& glyph_charset();

} // namespace texsim
