// Block decoder stage (issue 14 point 2): one texel of a BC1 (DXT1) or BC3 (DXT5) compressed
// 4×4 block, bit-exact, and its golden in double. docs/stage_blockcodec.md.
//
// Inputs: the block as stored (little-endian, as in a DDS file) and a texel position (x, y),
// 0 … 3 each, x to the right, y down. Output: the texel as 8-bit R, G, B, T.
//
//   BC1, 64 bits:  bits 0–15 c0 (RGB 5:6:5, red in the top bits), 16–31 c1, 32–63 sixteen 2-bit
//                  indices, texel (x, y) at bit 32 + 2·(4y + x).
//   BC3, 128 bits: word 0 the alpha block (bits 0–7 a0, 8–15 a1, 16–63 sixteen 3-bit indices,
//                  texel (x, y) at bit 16 + 3·(4y + x)), word 1 a BC1 colour block always read
//                  in its 4-colour mode.
//
// The integer rule (the hardware's; one copy, src/blockcodec/block_decode.cpp):
//   endpoints to 8 bits by bit replication: r8 = r5 << 3 | r5 >> 2, g8 = g6 << 2 | g6 >> 4.
//   BC1, c0 > c1 (and always in BC3): index 0 e0, 1 e1, 2 (2·e0 + e1 + 1)/3, 3 (e0 + 2·e1 + 1)/3,
//                                     T = 255;
//   BC1, c0 ≤ c1:                     index 2 (e0 + e1 + 1)/2, 3 black with T = 0.
//   BC3 alpha, a0 > a1: index 0 a0, 1 a1, k = 2 … 7: ((8 − k)·a0 + (k − 1)·a1 + 3)/7;
//              a0 ≤ a1:                  k = 2 … 5: ((6 − k)·a0 + (k − 1)·a1 + 2)/5, 6: 0, 7: 255.
// Every division rounds to nearest (ties, only in the 1/2 case, up); the dividers are
// multiply-and-shift (x/3 = x·683 >> 11 for x ≤ 766, x/5 = x·1639 >> 13 for x ≤ 1277,
// x/7 = x·2341 >> 14 for x ≤ 1788), exact over those ranges.
#pragma once

#include <array>
#include <cstdint>

#include "texsim/texel.hpp"

namespace texsim {

enum class BlockFormat : std::uint8_t { Bc1 = 0, Bc3 = 1 };
const char* to_string(BlockFormat f); // "BC1", "BC3"

constexpr int kBlockSide = 4; // texels along each side of a block
// Bytes of one block: 8 (BC1, 0.5 byte a texel), 16 (BC3, 1 byte a texel).
constexpr int block_bytes(BlockFormat f) {
    return f == BlockFormat::Bc1 ? 8 : 16;
}

// A block's bits: BC1 in word[0] (word[1] = 0); BC3 word[0] alpha, word[1] colour.
struct CompressedBlock {
    std::array<std::uint64_t, 2> word{};
};
// The block starting at `bytes` (block_bytes(f) of them, little-endian).
CompressedBlock load_block(BlockFormat f, const std::uint8_t* bytes);

// Texel (x, y), 0 … 3 each, of block b: the integer rule above.
Rgba8 decode_texel(BlockFormat f, const CompressedBlock& b, int x, int y);

// Golden: the format's rule in double with no intermediate rounding (the endpoints as
// c5/31, c6/63, a8/255, the interpolants as exact fractions of them), on the 0 … 255 scale.
std::array<double, 4> decode_texel_golden(BlockFormat f, const CompressedBlock& b, int x, int y);

} // namespace texsim
