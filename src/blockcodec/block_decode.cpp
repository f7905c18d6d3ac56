// Block decoder stage: the integer decode rule of BC1 and BC3 (include/texsim/blockcodec.hpp,
// docs/stage_blockcodec.md). The one copy of it: the texture's functional fetch, the decoded
// texels made at build time for the batched path and the tests all call decode_texel.
#include "texsim/blockcodec.hpp"

namespace texsim {
namespace {

// Round-to-nearest divisions as the hardware's multiply-and-shift (exact over the ranges the
// decoder feeds them; tests/test_blockcodec.cpp checks every value).
constexpr std::uint32_t div3(std::uint32_t x) {
    return (x * 683) >> 11;
} // x ≤ 766
constexpr std::uint32_t div5(std::uint32_t x) {
    return (x * 1639) >> 13;
} // x ≤ 1277
constexpr std::uint32_t div7(std::uint32_t x) {
    return (x * 2341) >> 14;
} // x ≤ 1788

// RGB 5:6:5 to 8 bits a channel by bit replication.
std::array<std::uint32_t, 3> expand565(std::uint32_t c) {
    const std::uint32_t r = c >> 11 & 31, g = c >> 5 & 63, b = c & 31;
    return {r << 3 | r >> 2, g << 2 | g >> 4, b << 3 | b >> 2};
}

// The colour of texel k (0 … 15) of a 64-bit colour block; `three_colour_allowed` is BC1's
// (c0 ≤ c1 selects the 3-colour + transparent mode), false for BC3's colour block.
Rgba8 colour_texel(std::uint64_t w, int k, bool three_colour_allowed) {
    const std::uint32_t c0 = std::uint32_t(w & 0xFFFF), c1 = std::uint32_t(w >> 16 & 0xFFFF);
    const std::uint32_t index = std::uint32_t(w >> (32 + 2 * k)) & 3;
    const auto e0 = expand565(c0), e1 = expand565(c1);
    Rgba8 out{0, 0, 0, 255};
    const bool four_colour = !three_colour_allowed || c0 > c1;
    for (std::size_t ch = 0; ch < 3; ++ch) {
        const std::uint32_t a = e0[ch], b = e1[ch];
        std::uint32_t v = 0;
        switch (index) {
        case 0:
            v = a;
            break;
        case 1:
            v = b;
            break;
        case 2:
            v = four_colour ? div3(2 * a + b + 1) : (a + b + 1) >> 1;
            break;
        default:
            v = four_colour ? div3(a + 2 * b + 1) : 0;
            break;
        }
        out[ch] = std::uint8_t(v);
    }
    if (!four_colour && index == 3) out[3] = 0;
    return out;
}

// The alpha of texel k of a BC3 alpha block.
std::uint8_t alpha_texel(std::uint64_t w, int k) {
    const std::uint32_t a0 = std::uint32_t(w & 0xFF), a1 = std::uint32_t(w >> 8 & 0xFF);
    const std::uint32_t index = std::uint32_t(w >> (16 + 3 * k)) & 7;
    if (index == 0) return std::uint8_t(a0);
    if (index == 1) return std::uint8_t(a1);
    if (a0 > a1) return std::uint8_t(div7((8 - index) * a0 + (index - 1) * a1 + 3));
    if (index == 6) return 0;
    if (index == 7) return 255;
    return std::uint8_t(div5((6 - index) * a0 + (index - 1) * a1 + 2));
}

std::uint64_t load_u64(const std::uint8_t* p) {
    std::uint64_t v = 0;
    for (int k = 7; k >= 0; --k) v = v << 8 | p[k];
    return v;
}

} // namespace

const char* to_string(BlockFormat f) {
    return f == BlockFormat::Bc1 ? "BC1" : "BC3";
}

CompressedBlock load_block(BlockFormat f, const std::uint8_t* bytes) {
    CompressedBlock b;
    b.word[0] = load_u64(bytes);
    if (f == BlockFormat::Bc3) b.word[1] = load_u64(bytes + 8);
    return b;
}

Rgba8 decode_texel(BlockFormat f, const CompressedBlock& b, int x, int y) {
    const int k = (y & 3) * 4 + (x & 3);
    if (f == BlockFormat::Bc1) return colour_texel(b.word[0], k, true);
    Rgba8 out = colour_texel(b.word[1], k, false);
    out[3] = alpha_texel(b.word[0], k);
    return out;
}

} // namespace texsim
