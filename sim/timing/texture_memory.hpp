// Texture memory as the texel cache sees it (SPEC §4.3 layouts, timing.layout): every texture
// of the pipeline in its own address range, and the byte address of each texel a pixel touches
// computed from the address stage's indices with the layout functions of src/address.
//
//   row_major: level L at row_base[L], texel (i, j) at + row_major_offset(i, j, w_L)
//   tiled:     level L at AddressSetup::level_base[L] + tiled_offset(i, j, w_L)
//   mip_pair:  a lookup of level L alone, or the fine level L of a trilinear pair, reads pair
//              region L (fine texels); the coarse level L+1 of that pair reads the same region
//              (its 16 coarse texels per 8×8 block): pair_base[L] + mip_pair_offset(…)
//   a block-compressed texture (BC1 0.5, BC3 1 byte a texel), in any layout: its blocks as the
//              DDS stores them, level L at AddressSetup::block_base[L], a texel's block at
//              + compressed_block_offset(…) (the address stage's, the grid offset du, dv
//              included); a line holds line_bytes / 8 BC1 or line_bytes / 16 BC3 blocks.
// Texture k starts at the sum of the sizes of textures 0 … k−1 in this layout, each rounded up
// to 4 KiB. Border texels are not fetched.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "timing/transaction.hpp"
#include "unit/pipeline.hpp"

namespace texsim::timing {

enum class Layout { RowMajor = 0, Tiled = 1, MipPair = 2 };

class TextureMemory {
public:
    TextureMemory(const Pipeline& p, Layout layout, int line_bytes);

    // The pixel's lines and filter passes, from every lookup it made, into `w` (cleared first).
    void describe(const PixelResult& px, PixelWork& w) const;
    // The same from the fast path's lookups (Pipeline::lookups): the same lines and passes.
    void describe(const PixelLookups& px, PixelWork& w) const;
    PixelWork describe(const PixelResult& px) const {
        PixelWork w;
        describe(px, w);
        return w;
    }
    std::uint64_t total_bytes() const { return total_bytes_; }

private:
    struct TextureRange {
        std::uint64_t base = 0;
        std::vector<std::array<int, 2>> size;   // (w, h) per level
        std::vector<std::uint64_t> level_base;  // per level, in this layout
        std::optional<AddressSetup> compressed; // a block-compressed chain's address setup
    };
    void add_lookup(const MipChain* chain, const SampleResult& s, PixelWork& w) const;
    template <class Level>
    void add_lookup(const MipChain* chain, const Level& fine, const Level& coarse, bool two_levels,
                    PixelWork& w) const;
    // Byte address of texel (i, j) of `level` of texture range r in layout L; `pair_fine` is
    // the fine level of the trilinear pair the texel belongs to (mip_pair), or `level` itself.
    template <Layout L>
    static std::uint64_t address(const TextureRange& r, int level, int i, int j, int pair_fine);
    // The four texels of a level's footprint (i, j < 0: a border texel, not fetched), for
    // layout L; the layout's instance is bound at construction (add_level_).
    template <Layout L>
    void add_level(std::size_t texture, int level, const std::array<std::int32_t, 2>& i,
                   const std::array<std::int32_t, 2>& j, int pair_fine, PixelWork& w) const;
    using AddLevel = void (TextureMemory::*)(std::size_t, int, const std::array<std::int32_t, 2>&,
                                             const std::array<std::int32_t, 2>&, int,
                                             PixelWork&) const;

    const Pipeline& pipeline_;
    int line_bytes_;
    AddLevel add_level_;
    std::vector<TextureRange> textures_;
    std::uint64_t total_bytes_ = 0;
};

} // namespace texsim::timing
