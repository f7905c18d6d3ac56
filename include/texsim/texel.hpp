// A texel's colour as the stages carry it: four 8-bit channels, R, G, B, T.
#pragma once

#include <array>
#include <cstdint>

namespace texsim {

using Rgba8 = std::array<std::uint8_t, 4>; // R, G, B, T (transparency/alpha), 0..255
// A colour as one 32-bit word, channel 0 in the low byte (how the lane code holds a texel).
constexpr std::uint32_t pack_rgba8(const Rgba8& c) {
    return std::uint32_t(c[0]) | std::uint32_t(c[1]) << 8 | std::uint32_t(c[2]) << 16 |
           std::uint32_t(c[3]) << 24;
}
constexpr Rgba8 unpack_rgba8(std::uint32_t c) {
    return {std::uint8_t(c), std::uint8_t(c >> 8), std::uint8_t(c >> 16), std::uint8_t(c >> 24)};
}

} // namespace texsim
