// Texel fetch (SPEC §4.3 → §4.4): the texture's memory image in the address stage's layout, and
// the four texels a footprint's addresses read from it, the trilinear stage's input.
#pragma once

#include <cstdint>
#include <vector>

#include "texsim/address.hpp"
#include "texsim/texture.hpp"
#include "texsim/trilinear.hpp"

namespace texsim {

// A chain's texels at their addresses (address.layout; texsim/address.hpp). words[byte address
// / 4] is a texel packed channel 0 lowest (pack_rgba8); the last word is a spare, so that an
// 8-byte read at the last texel stays inside. A region's slots past its level's edge hold 0.
// Mip-pair: level L+1's texels are in the image twice, as pair region L's coarse parents and
// as region L+1's fine texels. A compressed chain: its decoded texels (texel_at's decoder)
// laid out so for the batched path's gathers; the unit's fetch decodes the block at the
// block address instead.
struct TextureImage {
    std::vector<std::uint32_t> words;
    const MipChain* chain = nullptr; // must outlive the image
    AddressSetup setup;              // its layout (a default binding's wraps: unused here)
};
TextureImage make_texture_image(const MipChain& chain, Layout layout);

// The fetch: the four texels at a footprint's addresses in (i0,j0) (i1,j0) (i0,j1) (i1,j1)
// order, the border colour where border_mask says. A compressed texture's texel is decoded
// from the block at its address, at its place in the block ((i − du_L) & 3, (j − dv_L) & 3).
Quad fetch_quad(const TextureImage& m, const LevelAddress& a, const Rgba8& border);

// The texels a footprint names by index (i, j), read from the chain itself (texel_at), not
// through an address: what the goldens and the verifier read.
Quad indexed_quad(const MipChain& chain, const LevelAddress& a, const Rgba8& border);

} // namespace texsim
