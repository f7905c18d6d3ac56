// Texture address unit (SPEC §4.3): per-level texel indices and weights from u, v in s16.8
// level-0 texels, the wrap modes, the paper's four-number split and the memory layouts.
// Integer arithmetic only per pixel; the golden at the end is double.
#include "texsim/address.hpp"
#include "texsim/golden_scale.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace texsim {
namespace {

static_assert(TexCoord::frac_bits == 8, "the address arithmetic assumes u, v in s16.8");

constexpr std::int64_t ceil_div(std::int64_t a, std::int64_t b) {
    return (a + b - 1) / b;
}

// Golden wraps: the same modes written as periodic tiling (independent of the integer
// formulas above) on a texel index, an integer-valued double within ±2^62 (address_golden
// limits the coordinates), which converts to int64 exactly. The remainder of the integer
// division is exact, as std::fmod on the double was: the same value, the sign of i and a
// magnitude below the divisor (i − n·⌊i/n⌋ in double would not be exact beyond 2^53).
std::int64_t golden_wrap(Wrap w, double index, int size) {
    const std::int64_t i = std::int64_t(index), n = size;
    switch (w) {
    case Wrap::Repeat: {
        const std::int64_t r = i % n;
        return r < 0 ? r + n : r;
    }
    case Wrap::MirroredRepeat: {
        std::int64_t m = i % (2 * n); // position in a 2n period
        if (m < 0) m += 2 * n;
        return m < n ? m : 2 * n - 1 - m;
    }
    case Wrap::ClampToEdge:
        return std::clamp<std::int64_t>(i, 0, n - 1);
    case Wrap::ClampToBorder:
        return i < 0 || i > n - 1 ? -1 : i;
    }
    return i;
}

} // namespace

AddressSetup make_address_setup(const MipChain& chain, const TextureBinding& b, Layout layout) {
    AddressSetup s;
    s.wrap_s = b.wrap_s;
    s.wrap_t = b.wrap_t;
    s.wrap_fn_s = wrap_function(b.wrap_s);
    s.wrap_fn_t = wrap_function(b.wrap_t);
    s.filter = b.filter;
    s.layout = layout;
    std::int64_t bytes = 0;
    for (const MipLevel& l : chain.levels) {
        s.level_size.push_back({l.width, l.height});
        // Each region a whole number of block rows of the layout (docs/stage_address.md).
        std::int64_t pitch = 0, rows = 0;
        switch (layout) {
        case Layout::RowMajor:
            pitch = std::int64_t(l.width) * 4;
            rows = l.height;
            break;
        case Layout::Tiled:
            pitch = ceil_div(l.width, kTiledSuperblockTexels) * kTiledSuperblockBytes;
            rows = ceil_div(l.height, kTiledSuperblockTexels);
            break;
        case Layout::MipPair:
            pitch = ceil_div(l.width, kPairFineTexels) * kPairBlockBytes;
            rows = ceil_div(l.height, kPairFineTexels);
            break;
        }
        s.region_base.push_back(bytes);
        s.row_pitch.push_back(pitch);
        bytes += pitch * rows;
    }
    if (bytes > std::int64_t(UINT32_MAX))
        throw std::logic_error("make_address_setup: a texture image beyond 4 GiB");
    s.image_bytes = std::uint32_t(bytes);
    if (chain.compressed) {
        s.grid = chain.compressed;
        std::uint32_t blocks = 0;
        for (const MipLevel& l : chain.levels) {
            s.block_base.push_back(blocks);
            blocks += std::uint32_t(l.blocks.size());
        }
        s.block_bytes_total = blocks;
    }
    return s;
}

AddressGolden address_golden(const AddressSetup& s, double u, double v, int level) {
    level = std::clamp(level, 0, int(s.level_size.size()) - 1);
    const int w = s.level_size[std::size_t(level)][0], h = s.level_size[std::size_t(level)][1];
    const bool nearest = s.filter == Filter::Nearest;
    // Coordinates (from the exact plane, toward a horizon) may be huge or infinite: limited to
    // ±2^62 texels, so that every index below converts to int64 (NaN counts as −2^62).
    const auto limit = [](double x) { return x >= -0x1p62 ? std::min(x, 0x1p62) : -0x1p62; };
    const double su = limit(detail::ldexp_by_multiply(u, -level) - (nearest ? 0.0 : 0.5));
    const double sv = limit(detail::ldexp_by_multiply(v, -level) - (nearest ? 0.0 : 0.5));
    const double i0 = std::floor(su), j0 = std::floor(sv);
    AddressGolden g;
    const double step = nearest ? 0 : 1;
    g.i = {golden_wrap(s.wrap_s, i0, w), golden_wrap(s.wrap_s, i0 + step, w)};
    g.j = {golden_wrap(s.wrap_t, j0, h), golden_wrap(s.wrap_t, j0 + step, h)};
    g.alpha = nearest ? 0 : su - i0;
    g.beta = nearest ? 0 : sv - j0;
    return g;
}

} // namespace texsim
