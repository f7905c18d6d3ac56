// 2D chains (docs/stage_chain.md; the paper: "each object can contain a reference to other
// object, being texture for first"): a 2D texture whose coordinates are moved by other 2D
// textures read at the same pixel. Between the perspective stage (or the free-form mapping)
// and the address stage:
//
//   offset  = Σ over the binding's links of (s_k − 128)·amount_k, s_k the link's sample channel
//             (8 bits), in texture units (one unit: the texture's width or height)
//   du, dv  = offset·(w, h) in level-0 texels, rounded half up to TexCoord (mapped_to_texel)
//   u', v'  = u + du, v + dv, saturated to TexCoord; the address stage reads u', v'
//
// The LOD is the unmoved coordinates' (its inputs are W and the pixel, not u and v).
#pragma once

#include <array>
#include <cstdint>

#include "texsim/fixed.hpp"
#include "texsim/perspective.hpp" // TexCoord
#include "texsim/texel.hpp"       // Rgba8
#include "texsim/volume.hpp"      // MappedCoord

namespace texsim {

// At most this many textures move one binding's coordinates (each is one more lookup).
constexpr int kMaxChainLinks = 2;

// One link of a binding's chain.
struct ChainLink {
    int axis = 0;    // 0: u, 1: v
    int channel = 0; // the sample channel read: 0 … 3 (R, G, B, T)
    // round(amount·2^17) for amount ∈ [−1, 1]: (s − 128)·amount_raw is the offset in 2^−24
    // texture units, |·| ≤ 2^24 (one unit).
    std::int32_t amount_raw = 1 << 14;
};

// A binding's offsets in its level-0 texels (what the trace's `chain` record holds).
struct ChainOffset {
    TexCoord du, dv; // −32768 … 32767.996 texels, s16.8
};

// A mapped coordinate (2^−24 texture units, s4.24) in level-0 texels of a side of `size`:
// the integer product rounded half up to TexCoord's 8 fraction bits, saturated. The free-form
// mapping's U, V and the chain's offsets become texels by this one rule.
TexCoord mapped_to_texel(MappedCoord c, int size);

// The offsets of `links[0 … count)` with samples `samples[k]` for a texture of w × h texels.
ChainOffset chain_offset(const ChainLink* links, const Rgba8* samples, int count, int width,
                         int height);
// The same in double from the samples' goldens: the end-to-end golden's offsets in texels,
// unrounded.
std::array<double, 2> chain_offset_golden(const ChainLink* links,
                                          const std::array<double, 4>* samples, int count,
                                          int width, int height);

// u + du saturated to TexCoord: the lane code (src/chain/offset-inl.h) on one lane.
TexCoord offset_coord(TexCoord u, TexCoord du);

} // namespace texsim
