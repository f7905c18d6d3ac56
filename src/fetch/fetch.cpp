// Texel fetch: the image in the layout, built through the address stage's own addresses
// (texel_row_offsets), and the read of a footprint's texels at the addresses it emitted.
#include "texsim/fetch.hpp"

#include <optional>
#include <stdexcept>

namespace texsim {

TextureImage make_texture_image(const MipChain& chain, Layout layout) {
    TextureImage m;
    m.chain = &chain;
    m.setup = make_address_setup(chain, TextureBinding{}, layout);
    m.words.assign(std::size_t(m.setup.image_bytes / 4) + 1, 0);
    std::vector<std::uint32_t> offsets;
    // Level L in region L as fine texels, and (mip_pair) in region L − 1 as coarse parents.
    const auto place = [&](int level, int region) {
        const MipLevel& l = chain.levels[std::size_t(level)];
        offsets.resize(std::size_t(l.width));
        for (int j = 0; j < l.height; ++j) {
            texel_row_offsets(m.setup, level, region, j, l.width, offsets.data());
            for (int i = 0; i < l.width; ++i)
                m.words[offsets[std::size_t(i)] / 4] = pack_rgba8(texel_at(chain, level, i, j));
        }
    };
    for (int L = 0; L < chain.levels_count(); ++L) {
        place(L, L);
        if (layout == Layout::MipPair && L > 0) place(L, L - 1);
    }
    return m;
}

Quad fetch_quad(const TextureImage& m, const LevelAddress& a, const Rgba8& border) {
    Quad q;
    const std::optional<BlockGrid>& grid = m.chain->compressed;
    for (std::size_t k = 0; k < 4; ++k) {
        if (a.border_mask >> k & 1) {
            q[k] = border;
        } else if (grid) {
            // The block at the address (the level's blocks start at block_base), the texel at
            // its place in the block.
            const MipLevel& l = m.chain->levels[a.level];
            const std::uint32_t at = a.addr[k] - m.setup.block_base[a.level];
            const StoredTexel t =
                stored_texel(*grid, a.level, a.i[k & 1], a.j[k >> 1], l.width, l.height);
            q[k] = decode_texel(grid->format, load_block(grid->format, &l.blocks[at]), t.x, t.y);
        } else {
            q[k] = unpack_rgba8(m.words[a.addr[k] / 4]);
        }
    }
    return q;
}

Quad indexed_quad(const MipChain& chain, const LevelAddress& a, const Rgba8& border) {
    Quad q;
    for (std::size_t k = 0; k < 4; ++k)
        q[k] =
            (a.border_mask >> k & 1) ? border : texel_at(chain, a.level, a.i[k & 1], a.j[k >> 1]);
    return q;
}

} // namespace texsim
