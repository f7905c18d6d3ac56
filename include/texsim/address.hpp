// Texture address stage (SPEC §4.3): texel indices, bilinear weights and texel addresses per
// mip level, through the wrap modes.
//
// Per level L and coordinate (u shown; v alike):   s = u·2^−L − 0.5,  i0 = ⌊s⌋,  α = frac(s)
// (Vulkan/D3D LINEAR; NEAREST uses i = ⌊u·2^−L⌋). s keeps u's 8 fraction bits plus L, α the top
// address.subtexel_bits of them (truncated).
//
// The four numbers of each coordinate (the paper's Fig. 2, our reading; docs/stage_address.md):
//   block  = i >> 3 at the fine level, i >> 2 at the coarse level   (the mip-pair block)
//   local  = i & 7 (3 bits) at the fine level, i & 3 (2 bits) at the coarse level
//   weight = α, address.subtexel_bits
//   drop   = the fraction bits below α, dropped
// of i − du_L, du_L = du >> L the offset of a compressed map's block grid at level L (0 for
// uncompressed maps): the paper's fu = ((fiu − du) & 7) + (du & 3) is local + (du_L & 3), its
// cu = ((ciu − du/2) & 3) + ((du/2) & 3) the coarse local + (du_L & 3) (du/2 of the fine level
// is the coarse level's du_L). i is the wrapped i0 (−1 for a border texel: block −1).
//
// A block-compressed texture's addresses are those of the compressed blocks (8 or 16 bytes)
// holding the texels, levels one after another as the DDS stores them (compressed_block_offset).
//
// Addresses are byte offsets of 4-byte texels in the tiled layout: 4×4 blocks (texel index =
// one nibble: v1 u1 v0 u0), blocks in Morton order inside 8×8-block superblocks (32×32
// texels), superblocks row-major over the level width rounded up to whole superblocks, levels
// one after another (each level a whole number of 4 KiB superblocks).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "texsim/fixed.hpp"
#include "texsim/lod.hpp"
#include "texsim/perspective.hpp"
#include "texsim/sampler.hpp"
#include "texsim/texture.hpp"

namespace texsim {

// α, β: u0.8, 0 … 0.996 (address.subtexel_bits used).
using TexelWeight = UFixed<8, 0>;

struct CoordSplit {
    std::int32_t block = 0; // (i − du_L) >> 3 (fine) or >> 2 (coarse), after wrapping
    std::uint8_t local = 0; // (i − du_L) & 7 (fine) or & 3 (coarse)
    TexelWeight weight;     // α
    std::uint32_t drop = 0; // fraction bits below α (8 + L − subtexel_bits of them, ≤ 22)
};

// One level's bilinear footprint.
struct LevelAddress {
    std::uint8_t level = 0;
    std::array<std::int32_t, 2> i{}, j{}; // wrapped texel indices (i0, i1), (j0, j1); −1 = border
    TexelWeight alpha, beta;              // weights of i1 and j1 (0 for NEAREST)
    CoordSplit su, sv;
    std::array<std::uint32_t, 4> addr{}; // (i0,j0) (i1,j0) (i0,j1) (i1,j1); border texels: 0
    std::uint8_t border_mask = 0;        // bit k: texel k is the border colour
};

struct AddressOut {
    LevelAddress fine, coarse;
    bool two_levels = false; // trilinear with γ > 0
};

// A wrap function bound at setup: texel index (any int64 within ±2^40) → 0 … size−1, or −1.
using WrapFn = std::int32_t (*)(std::int64_t i, int size);

// Per texture and binding, made once when the pipeline is built (wrap functions bound then).
struct AddressSetup {
    Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
    WrapFn wrap_fn_s = nullptr, wrap_fn_t = nullptr; // resolved from wrap_s, wrap_t
    Filter filter = Filter::Trilinear;
    std::vector<std::array<int, 2>> level_size; // (w, h) per level
    std::vector<std::uint32_t> level_base;      // byte offset of each level in the tiled layout
    std::uint32_t tiled_bytes = 0;              // total size of the tiled layout
    // Mip-pair layout: pair L holds level L in 8×8 regions, each with its level-(L+1) parent
    // 4×4 (80 texels, 320 bytes); byte offset of each pair's region (one per level).
    std::vector<std::uint32_t> pair_base;
    std::uint32_t pair_bytes = 0;
    // A block-compressed chain: its format and grid offset, and each level's first block's
    // byte offset (levels one after another, blocks row-major: the DDS's order).
    std::optional<BlockGrid> grid;
    std::vector<std::uint32_t> block_base;
    std::uint32_t block_bytes_total = 0;
};

// What the address lane code (src/address/footprint-inl.h) reads, for the unit here and the
// fast path's batches.
struct FootprintConstants {
    // Level 0's size; level L's is max(1, size >> L), as every mip chain is built (mip_sizes).
    int width = 1, height = 1;
    bool masked_s = false, masked_t = false; // the axis repeats a power-of-two size: by a mask
    Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
    bool nearest = false;
    int subtexel_bits = 0; // address.subtexel_bits
    int last_level = 0;
};
AddressSetup make_address_setup(const MipChain& chain, const TextureBinding& b);
WrapFn wrap_function(Wrap w);

class AddressUnit {
public:
    explicit AddressUnit(const HardwareConfig& cfg);
    // The lane code's constants for setup `s` (they point into it).
    FootprintConstants constants(const AddressSetup& s) const;
    // NEAREST and BILINEAR: lod.fine only; TRILINEAR: lod.fine and lod.coarse (two_levels
    // when γ > 0 and the levels differ; `coarse` is computed in either case).
    AddressOut compute(const AddressSetup& s, TexCoord u, TexCoord v, const LodOut& lod) const;
    // `fine` selects the 3-bit (fine) or 2-bit (coarse) split; the footprint is the same.
    LevelAddress level(const AddressSetup& s, TexCoord u, TexCoord v, int level, bool fine) const;
    // The rest of a level's address from its footprint (level, i, j, α, β, as the lane code
    // gives them) and its fractions frac(s), frac(t): the four-number split and the tiled
    // layout's texel addresses and border mask.
    void complete(const AddressSetup& s, LevelAddress& a, const std::array<std::uint32_t, 2>& frac,
                  bool fine) const;
    int subtexel_bits() const { return subtexel_bits_; }

private:
    int subtexel_bits_;
};

// Wrap of an integer texel index (Vulkan's formulas); clamp to border gives −1 outside.
std::int32_t wrap_index(Wrap w, std::int64_t i, int size);
// The paper's local coordinates (Fig. 3) with grid offset du: fine 3 bits, coarse 2 bits.
//   fu = ((fiu − du) & 7) + (du & 3),  cu = ((ciu − du/2) & 3) + ((du/2) & 3).
constexpr int paper_fine_local(std::int64_t fiu, int du = 0) {
    return int((fiu - du) & 7) + (du & 3);
}
constexpr int paper_coarse_local(std::int64_t ciu, int du = 0) {
    return int((ciu - du / 2) & 3) + ((du / 2) & 3);
}
// The layouts' pieces (inline: the timing model's memory description computes them per texel).
namespace layout {
// Texel index inside a 4×4 block: the nibble v1 u1 v0 u0.
constexpr std::uint32_t nibble(int i, int j) {
    return std::uint32_t(((j >> 1 & 1) << 3) | ((i >> 1 & 1) << 2) | ((j & 1) << 1) | (i & 1));
}
// Morton (Z) order of a block inside its 8×8-block superblock: v2 u2 v1 u1 v0 u0.
constexpr std::uint32_t morton3(int bx, int by) {
    // Bits 0, 1, 2 of a coordinate to bits 0, 2, 4.
    const auto spread = [](int c) {
        const std::uint32_t b = std::uint32_t(c) & 7;
        return (b & 1) | (b & 2) << 1 | (b & 4) << 2;
    };
    return spread(bx) | spread(by) << 1;
}
constexpr int kSuperblockTexels = 32;               // 8 blocks of 4 texels
constexpr std::uint32_t kPairBlockTexels = 64 + 16; // a mip-pair block: 64 fine, 16 coarse
} // namespace layout

// Tiled-layout byte offset of texel (i, j) inside a level of width w (in texels):
// ((superblock·64 + block)·16 + nibble)·4, superblock = (j >> 5)·⌈w/32⌉ + (i >> 5). Each term
// is a column part plus a row part (the block's and nibble's bits of i and j never overlap), so
// a footprint's four offsets take two of each.
constexpr std::uint32_t tiled_column(int i) {
    return (std::uint32_t(i >> 5) << 12) + (layout::morton3((i >> 2) & 7, 0) << 6) +
           (layout::nibble(i, 0) << 2);
}
constexpr std::uint32_t tiled_row(int j, int width) {
    const std::uint32_t supers_per_row =
        std::uint32_t(width + layout::kSuperblockTexels - 1) / layout::kSuperblockTexels;
    return ((std::uint32_t(j >> 5) * supers_per_row) << 12) +
           (layout::morton3(0, (j >> 2) & 7) << 6) + (layout::nibble(0, j) << 2);
}
constexpr std::uint32_t tiled_offset(int i, int j, int width) {
    return tiled_column(i) + tiled_row(j, width);
}
// A compressed chain's (s.grid set): byte offset of the block holding texel (i, j), 0 … size−1,
// of level L: block_base[L] + the stored block's index (stored_texel) · block_bytes.
inline std::uint32_t compressed_block_offset(const AddressSetup& s, int level, int i, int j) {
    const auto& size = s.level_size[std::size_t(level)];
    const StoredTexel t = stored_texel(*s.grid, level, i, j, size[0], size[1]);
    return s.block_base[std::size_t(level)] +
           std::uint32_t(t.block) * std::uint32_t(block_bytes(s.grid->format));
}
// Row-major byte offset of texel (i, j) inside a level of width w.
constexpr std::uint32_t row_major_offset(int i, int j, int width) {
    return (std::uint32_t(j) * std::uint32_t(width) + std::uint32_t(i)) * 4;
}
// Mip-pair byte offset inside pair region L (add pair_base[L]): `fine_width` is level L's
// width; a fine texel (i, j) of level L, or (coarse) a texel (i, j) of level L+1. The region
// is ⌈w_L/8⌉ × ⌈h_L/8⌉ blocks, row-major, of 80 texels: the 64 fine texels of the 8×8 region
// at index (v2 u2 v1 u1 v0 u0) — four nibble-split 4×4 blocks — then its 16 coarse texels at
// 64 + (v1 u1 v0 u0). So fu, fv, cu, cv (the locals) and one block number form each address.
constexpr std::uint32_t mip_pair_offset(int i, int j, bool coarse, int fine_width) {
    const std::uint32_t blocks_per_row = std::uint32_t(fine_width + 7) / 8;
    const int shift = coarse ? 2 : 3; // a coarse texel covers 2×2 fine ones: same block
    const std::uint32_t block =
        std::uint32_t(j >> shift) * blocks_per_row + std::uint32_t(i >> shift);
    const std::uint32_t in_block =
        coarse ? 64 + layout::nibble(i, j)
               : std::uint32_t(((j >> 2 & 1) << 5) | ((i >> 2 & 1) << 4)) | layout::nibble(i, j);
    return (block * layout::kPairBlockTexels + in_block) * 4;
}

// Golden address (double): s = u·2^−L − 0.5 in double from the same u, floor and frac; wraps
// by a separate floating-point formulation. α, β unquantised (0 for NEAREST).
struct AddressGolden {
    std::array<std::int64_t, 2> i{}, j{};
    double alpha = 0, beta = 0;
};
AddressGolden address_golden(const AddressSetup& s, double u, double v, int level);

} // namespace texsim
