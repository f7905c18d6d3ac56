// Texture memory as the texel cache sees it (SPEC §4.3, address.layout): every texture of the
// pipeline in its own address range, holding its image (texsim/fetch.hpp), and each texel a
// pixel touches at the byte address the address stage emitted for it (LevelAddress::addr, or
// the fast path's FastFootprint::addr: the same lane code, src/address/layout-inl.h).
//   a block-compressed texture (BC1 0.5, BC3 1 byte a texel): its blocks as the DDS stores
//              them, level L at AddressSetup::block_base[L], a texel's block at
//              + compressed_block_offset(…) (the address stage's, the grid offset du, dv
//              included); a line holds line_bytes / 8 BC1 or line_bytes / 16 BC3 blocks.
// Texture k starts at the sum of the sizes of textures 0 … k−1, each rounded up to 4 KiB.
// Border texels are not fetched.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "timing/transaction.hpp"
#include "unit/pipeline.hpp"

namespace texsim::timing {

class TextureMemory {
public:
    TextureMemory(const Pipeline& p, int line_bytes);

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
        std::optional<AddressSetup> compressed; // a block-compressed chain's address setup
    };
    void add_lookup(const MipChain* chain, const SampleResult& s, PixelWork& w) const;
    template <class Level>
    void add_lookup(const MipChain* chain, const Level& fine, const Level& coarse, bool two_levels,
                    PixelWork& w) const;
    // The four texels of a level's footprint (i, j < 0: a border texel, not fetched).
    template <class Level>
    void add_level(std::size_t texture, const Level& a, PixelWork& w) const;

    const Pipeline& pipeline_;
    int line_bytes_;
    std::vector<TextureRange> textures_;
    std::uint64_t total_bytes_ = 0;
};

} // namespace texsim::timing
