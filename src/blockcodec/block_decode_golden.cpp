// Golden of the block decoder: the BC1 / BC3 decode rule as the formats define it, in double
// with no intermediate rounding (endpoints c5/31, c6/63, a8/255; interpolants the exact
// fractions). Shares nothing with block_decode.cpp but the bit positions of the fields.
#include "texsim/blockcodec.hpp"

namespace texsim {
namespace {

std::array<double, 3> endpoint(std::uint64_t c) {
    return {double(c >> 11 & 31) / 31.0, double(c >> 5 & 63) / 63.0, double(c & 31) / 31.0};
}

} // namespace

std::array<double, 4> decode_texel_golden(BlockFormat f, const CompressedBlock& b, int x, int y) {
    const int k = (y & 3) * 4 + (x & 3);
    const std::uint64_t colour = f == BlockFormat::Bc1 ? b.word[0] : b.word[1];
    const std::uint64_t c0 = colour & 0xFFFF, c1 = colour >> 16 & 0xFFFF;
    const int index = int(colour >> (32 + 2 * k) & 3);
    const auto e0 = endpoint(c0), e1 = endpoint(c1);
    // The weight of e1 for each index, in the mode the endpoints select.
    const bool four = f == BlockFormat::Bc3 || c0 > c1;
    std::array<double, 4> out{};
    const double w1[4] = {0.0, 1.0, four ? 1.0 / 3.0 : 0.5, four ? 2.0 / 3.0 : 0.0};
    for (std::size_t ch = 0; ch < 3; ++ch) {
        const double v = (!four && index == 3) ? 0.0
                         : index == 2 && four  ? (2.0 * e0[ch] + e1[ch]) / 3.0
                         : index == 3 && four  ? (e0[ch] + 2.0 * e1[ch]) / 3.0
                                               : e0[ch] * (1.0 - w1[index]) + e1[ch] * w1[index];
        out[ch] = 255.0 * v;
    }
    out[3] = (!four && index == 3) ? 0.0 : 255.0;
    if (f == BlockFormat::Bc3) {
        const std::uint64_t a = b.word[0];
        const double a0 = double(a & 0xFF), a1 = double(a >> 8 & 0xFF);
        const int ai = int(a >> (16 + 3 * k) & 7);
        if (ai == 0)
            out[3] = a0;
        else if (ai == 1)
            out[3] = a1;
        else if (a0 > a1)
            out[3] = ((8 - ai) * a0 + (ai - 1) * a1) / 7.0;
        else if (ai == 6)
            out[3] = 0.0;
        else if (ai == 7)
            out[3] = 255.0;
        else
            out[3] = ((6 - ai) * a0 + (ai - 1) * a1) / 5.0;
    }
    return out;
}

} // namespace texsim
