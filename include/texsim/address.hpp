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
// Texel addresses (docs/stage_address.md), byte offsets in the texture's memory image in the
// layout `address.layout` (default mip_pair, the paper's Fig. 3 address, our reading): each
// address is a column part of i plus a row part of j, in region R (a level; mip_pair: the pair
// region of the lookup's fine level, holding its 8×8 fine blocks and their 4×4 coarse parents):
//   row_major: region_base[R] + 4·i + j·row_pitch[R]                          (pitch 4·w)
//   tiled:     4×4 blocks (nibble v1 u1 v0 u0) in Morton order in 8×8-block superblocks:
//              region_base[R] + (i>>5)·4096 + spread(i & 31) + (j>>5)·pitch + spread(j & 31)·2
//   mip_pair:  fine (level R):     (i>>3)·320 + spread(i & 7)       + (j>>3)·pitch + spread(j &
//   7)·2
//              coarse (level R+1): (i>>2)·320 + 256 + spread(i & 3) + (j>>2)·pitch + spread(j &
//              3)·2 pitch = 320·⌈w_R/8⌉; spread(x) puts bit k of x at bit 2k + 2.
// The fine block number is (j>>3, i>>3) and the fine local (fu, fv) = (i & 7, j & 7); a coarse
// texel's block is (cj>>2, ci>>2), its local (cu, cv) = (ci & 3, cj & 3): the fetch's address
// is formed from the four numbers of each coordinate. A compressed texture's addresses are
// those of its 8- or 16-byte blocks as the DDS stores them (compressed_block_offset).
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

// The texture memory layout the addresses follow (address.layout).
enum class Layout : std::uint8_t { RowMajor = 0, Tiled = 1, MipPair = 2 };
// The layouts' geometry (the lane code's shifts are these: tiled i >> 5, mip_pair i >> 3, >> 2).
constexpr int kTiledSuperblockTexels = 32;                // 8×8 blocks of 4×4 texels a side
constexpr std::int64_t kTiledSuperblockBytes = 4096;      // 32·32 texels of 4 bytes
constexpr int kPairFineTexels = 8, kPairCoarseTexels = 4; // a mip-pair block's sides
constexpr std::int64_t kPairBlockBytes = (64 + 16) * 4;   // 64 fine texels, 16 coarse
constexpr std::int64_t kPairCoarseByte = 64 * 4;          // where the 16 coarse texels start

// Per texture and binding, made once when the pipeline is built (wrap functions bound then).
struct AddressSetup {
    Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
    WrapFn wrap_fn_s = nullptr, wrap_fn_t = nullptr; // resolved from wrap_s, wrap_t
    Filter filter = Filter::Trilinear;
    std::vector<std::array<int, 2>> level_size; // (w, h) per level
    Layout layout = Layout::MipPair;
    // Per region R (a level; mip_pair: pair region R, level R's fine blocks and level R+1's
    // coarse parents): its first byte in the image and the bytes from one block row to the
    // next (row_major: one texel row). int64 for the lane code's gathers.
    std::vector<std::int64_t> region_base, row_pitch;
    std::uint32_t image_bytes = 0; // the whole image, every region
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
    Layout layout = Layout::MipPair;
    const std::int64_t *region_base = nullptr, *row_pitch = nullptr; // AddressSetup's
};
AddressSetup make_address_setup(const MipChain& chain, const TextureBinding& b, Layout layout);
WrapFn wrap_function(Wrap w);

class AddressUnit {
public:
    explicit AddressUnit(const HardwareConfig& cfg);
    // The lane code's constants for setup `s` (they point into it).
    FootprintConstants constants(const AddressSetup& s) const;
    static FootprintConstants constants_of(const AddressSetup& s, int subtexel_bits);
    // NEAREST and BILINEAR: lod.fine only; TRILINEAR: lod.fine and lod.coarse (two_levels
    // when γ > 0 and the levels differ; `coarse` is computed in either case).
    AddressOut compute(const AddressSetup& s, TexCoord u, TexCoord v, const LodOut& lod) const;
    // One level's footprint and addresses; `region` is the lookup's fine level: `level` is
    // split and addressed as a fine level if it is `region`, as a coarse one (2-bit split, the
    // mip-pair region's coarse part) if it is region + 1.
    LevelAddress level(const AddressSetup& s, TexCoord u, TexCoord v, int level, int region) const;
    // The rest of a level's address from its footprint and texel addresses (as the lane code
    // gives them) and its fractions frac(s), frac(t): the four-number split, the border mask
    // and a compressed texture's block addresses.
    void complete(const AddressSetup& s, LevelAddress& a, const std::array<std::uint32_t, 2>& frac,
                  int region) const;
    int subtexel_bits() const { return subtexel_bits_; }

private:
    int subtexel_bits_;
};

// Wrap of an integer texel index (Vulkan's formulas); clamp to border gives −1 outside.
std::int32_t wrap_index(Wrap w, std::int64_t i, int size);
// A coordinate's block and local in a level's block grid offset by du_L (CoordSplit; the
// mip-pair block's sides): fine 8 texels (3-bit local), coarse 4 (2-bit).
struct GridSplit {
    std::int32_t block;
    std::uint8_t local;
};
constexpr GridSplit grid_split(std::int64_t i, int du_level, bool fine) {
    const int bits = fine ? 3 : 2;
    return {std::int32_t((i - du_level) >> bits),
            std::uint8_t((i - du_level) & ((std::int64_t(1) << bits) - 1))};
}
static_assert(kPairFineTexels == 1 << 3 && kPairCoarseTexels == 1 << 2,
              "grid_split's 3-bit and 2-bit locals are the mip-pair block's sides");
// The paper's local coordinates (Fig. 3) with grid offset du: fine 3 bits, coarse 2 bits.
//   fu = ((fiu − du) & 7) + (du & 3),  cu = ((ciu − du/2) & 3) + ((du/2) & 3).
constexpr int paper_fine_local(std::int64_t fiu, int du = 0) {
    return grid_split(fiu, du, true).local + (du & 3);
}
constexpr int paper_coarse_local(std::int64_t ciu, int du = 0) {
    return grid_split(ciu, du / 2, false).local + ((du / 2) & 3);
}
// Byte offset in the image of texel (i, j) (0 … size−1) of `level`, in region `region` (the
// level itself, or for mip_pair the level below: a coarse parent): the lane code's address on
// one lookup, for building the image and for tests.
std::uint32_t texel_offset(const AddressSetup& s, int level, int region, int i, int j);
// The same for texels (0, j) … (count − 1, j) into out[0 … count − 1].
void texel_row_offsets(const AddressSetup& s, int level, int region, int j, int count,
                       std::uint32_t* out);
// A compressed chain's (s.grid set): byte offset of the block holding texel (i, j), 0 … size−1,
// of level L: block_base[L] + the stored block's index (stored_texel) · block_bytes.
inline std::uint32_t compressed_block_offset(const AddressSetup& s, int level, int i, int j) {
    const auto& size = s.level_size[std::size_t(level)];
    const StoredTexel t = stored_texel(*s.grid, level, i, j, size[0], size[1]);
    return s.block_base[std::size_t(level)] +
           std::uint32_t(t.block) * std::uint32_t(block_bytes(s.grid->format));
}
// Golden address (double): s = u·2^−L − 0.5 in double from the same u, floor and frac; wraps
// by a separate floating-point formulation. α, β unquantised (0 for NEAREST).
struct AddressGolden {
    std::array<std::int64_t, 2> i{}, j{};
    double alpha = 0, beta = 0;
};
AddressGolden address_golden(const AddressSetup& s, double u, double v, int level);

} // namespace texsim
