// The block decoder stage (BC1, BC3), the DDS reader, the block grid offset du, dv in the
// address stage and the compressed blocks in the timing model's memory.
//
// Expectations: the integer rule as include/texsim/blockcodec.hpp writes it (with C++'s integer
// division, not the decoder's multiply-and-shift), the golden's bounds derived by hand below,
// libsquish's decompressor (which truncates its divisions: where it must differ from ours is
// a rule on the endpoints, checked texel by texel), OpenImageIO's decoded pixels of the same
// files (its own rule, measured, modelled in oiio_rule and checked on every texel), and
// hand-computed block addresses and cache lines.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <squish.h>

#include "dds_writer.hpp"
#include "image_io/image_io.hpp"
#include "test_util.hpp"
#include "texsim/address.hpp"
#include "texsim/dds.hpp"
#include "texsim/error.hpp"
#include "texsim/scene.hpp"
#include "timing/texture_memory.hpp"
#include "timing/timing_model.hpp"
#include "unit/golden_lookup.hpp"
#include "unit/pipeline.hpp"

using namespace texsim;
using texsim::testing::TempDir;

namespace {

// Endpoint expansion as the header documents it (bit replication).
int replicate(int v, int bits) {
    return bits == 5 ? (v << 3 | v >> 2) : (v << 2 | v >> 4);
}

CompressedBlock bc1_block(std::uint32_t c0, std::uint32_t c1, std::uint32_t indices) {
    CompressedBlock b;
    b.word[0] = std::uint64_t(c0) | std::uint64_t(c1) << 16 | std::uint64_t(indices) << 32;
    return b;
}
CompressedBlock bc3_block(std::uint32_t a0, std::uint32_t a1, std::uint64_t alpha_indices,
                          std::uint64_t colour) {
    CompressedBlock b;
    b.word[0] = std::uint64_t(a0) | std::uint64_t(a1) << 8 | alpha_indices << 16;
    b.word[1] = colour;
    return b;
}
// Texel k has index k & 3 (colour), k & 7 (alpha): every index in one block.
constexpr std::uint32_t kAllColourIndices = 0xE4E4E4E4; // 0 1 2 3 per row
std::uint64_t all_alpha_indices() {
    std::uint64_t v = 0;
    for (int k = 0; k < 16; ++k) v |= std::uint64_t(k & 7) << (3 * k);
    return v;
}

std::array<std::uint8_t, 16> bytes_of(const CompressedBlock& b) {
    std::array<std::uint8_t, 16> out{};
    for (int k = 0; k < 8; ++k) {
        out[std::size_t(k)] = std::uint8_t(b.word[0] >> (8 * k));
        out[std::size_t(8 + k)] = std::uint8_t(b.word[1] >> (8 * k));
    }
    return out;
}

// libsquish's 16 texels of a block.
std::array<Rgba8, 16> squish_decode(BlockFormat f, const CompressedBlock& b) {
    const auto bytes = bytes_of(b);
    std::array<std::uint8_t, 64> rgba{};
    squish::Decompress(rgba.data(), bytes.data(),
                       f == BlockFormat::Bc1 ? squish::kDxt1 : squish::kDxt5);
    std::array<Rgba8, 16> out{};
    for (std::size_t k = 0; k < 16; ++k)
        out[k] = {rgba[4 * k], rgba[4 * k + 1], rgba[4 * k + 2], rgba[4 * k + 3]};
    return out;
}

// Where texsim's nearest rounding and libsquish's truncation must differ, per channel of texel
// k, from the block's fields alone: 1 where texsim's value is libsquish's + 1, else 0.
//   n/3 (4-colour index 2: n = 2·e0 + e1; index 3: e0 + 2·e1): round ≠ floor iff n mod 3 = 2;
//   n/2 (3-colour index 2): iff n is odd;  n/7 (alpha, 8 values): iff n mod 7 ≥ 4;
//   n/5 (alpha, 6 values): iff n mod 5 ≥ 3. Endpoints and the constant entries: never.
struct Differences {
    std::array<int, 4> channel{};
    int kind = -1; // 0 colour /3, 1 colour /2, 2 alpha /7, 3 alpha /5; −1 none
};
Differences expected_rounding_difference(BlockFormat f, const CompressedBlock& b, int k) {
    Differences d;
    const std::uint64_t colour = f == BlockFormat::Bc1 ? b.word[0] : b.word[1];
    const int c0 = int(colour & 0xFFFF), c1 = int(colour >> 16 & 0xFFFF);
    const int index = int(colour >> (32 + 2 * k) & 3);
    const bool four = f == BlockFormat::Bc3 || c0 > c1;
    const std::array<std::array<int, 2>, 3> fields{{{11, 5}, {5, 6}, {0, 5}}}; // shift, bits
    for (std::size_t ch = 0; ch < 3; ++ch) {
        const int bits = fields[ch][1], mask = (1 << bits) - 1;
        const int e0 = replicate(c0 >> fields[ch][0] & mask, bits);
        const int e1 = replicate(c1 >> fields[ch][0] & mask, bits);
        if (four && index >= 2) {
            const int n = index == 2 ? 2 * e0 + e1 : e0 + 2 * e1;
            d.channel[ch] = n % 3 == 2;
            d.kind = 0;
        } else if (!four && index == 2) {
            d.channel[ch] = (e0 + e1) & 1;
            d.kind = 1;
        }
    }
    if (f == BlockFormat::Bc3) {
        const int a0 = int(b.word[0] & 0xFF), a1 = int(b.word[0] >> 8 & 0xFF);
        const int ai = int(b.word[0] >> (16 + 3 * k) & 7);
        const int n = (8 - ai) * a0 + (ai - 1) * a1, m = (6 - ai) * a0 + (ai - 1) * a1;
        if (a0 > a1 && ai >= 2) d.channel[3] = n % 7 >= 4;
        if (a0 <= a1 && ai >= 2 && ai <= 5) d.channel[3] = m % 5 >= 3;
    }
    return d;
}

// Counts of the comparison against libsquish (or OpenImageIO).
struct Comparison {
    std::size_t texels = 0, channels_differing = 0, unexpected = 0;
};
void compare(BlockFormat f, const CompressedBlock& b, const std::array<Rgba8, 16>& theirs,
             Comparison& c, std::uint32_t valid = 0xFFFF) {
    for (int k = 0; k < 16; ++k) {
        if (!(valid >> k & 1)) continue;
        const Rgba8 ours = decode_texel(f, b, k & 3, k >> 2);
        const Differences d = expected_rounding_difference(f, b, k);
        ++c.texels;
        for (std::size_t ch = 0; ch < 4; ++ch) {
            const int diff = int(ours[ch]) - int(theirs[std::size_t(k)][ch]);
            c.channels_differing += diff != 0;
            c.unexpected += diff != d.channel[ch];
        }
    }
}

std::mt19937_64& rng() {
    static std::mt19937_64 r(20261218);
    return r;
}

} // namespace

TEST_CASE("block decoder: BC1 and BC3 colours, every endpoint pair of every channel, as the "
          "integer rule") {
    // Channel ch alone varies (the others 0); in BC1 c0 > c1 gives the 4-colour mode, c0 ≤ c1
    // the 3-colour one; BC3's colour block is always 4-colour.
    const std::array<std::array<int, 2>, 3> fields{{{11, 5}, {5, 6}, {0, 5}}};
    std::size_t checked = 0;
    for (std::size_t ch = 0; ch < 3; ++ch) {
        const int bits = fields[ch][1];
        for (int v0 = 0; v0 < 1 << bits; ++v0)
            for (int v1 = 0; v1 < 1 << bits; ++v1) {
                const std::uint32_t c0 = std::uint32_t(v0 << fields[ch][0]);
                const std::uint32_t c1 = std::uint32_t(v1 << fields[ch][0]);
                const int e0 = replicate(v0, bits), e1 = replicate(v1, bits);
                for (BlockFormat f : {BlockFormat::Bc1, BlockFormat::Bc3}) {
                    const CompressedBlock b =
                        f == BlockFormat::Bc1
                            ? bc1_block(c0, c1, kAllColourIndices)
                            : bc3_block(255, 255, 0, bc1_block(c0, c1, kAllColourIndices).word[0]);
                    const bool four = f == BlockFormat::Bc3 || c0 > c1;
                    const int expect[4] = {e0, e1, four ? (2 * e0 + e1 + 1) / 3 : (e0 + e1 + 1) / 2,
                                           four ? (e0 + 2 * e1 + 1) / 3 : 0};
                    for (int x = 0; x < 4; ++x) {
                        const Rgba8 t = decode_texel(f, b, x, 1);
                        CHECK(int(t[ch]) == expect[x]);
                        CHECK(int(t[(ch + 1) % 3]) == 0);
                        CHECK(int(t[3]) == (!four && x == 3 ? 0 : 255));
                        ++checked;
                    }
                }
            }
    }
    CHECK(checked == 2 * 4 * (32 * 32 * 2 + 64 * 64));
}

TEST_CASE("block decoder: BC3 alpha, every (a0, a1) and index, as the integer rule and as the "
          "golden rounded to nearest") {
    // The alpha interpolants need no expansion, so the integer rule is the exact value rounded
    // to nearest (n/7 and n/5 are never halfway): decode == ⌊golden + 0.5⌋ on every texel.
    for (int a0 = 0; a0 < 256; ++a0)
        for (int a1 = 0; a1 < 256; ++a1) {
            const CompressedBlock b =
                bc3_block(std::uint32_t(a0), std::uint32_t(a1), all_alpha_indices(), 0);
            for (int k = 0; k < 8; ++k) {
                int expect = k == 0 ? a0 : k == 1 ? a1 : 0;
                if (k >= 2 && a0 > a1) expect = ((8 - k) * a0 + (k - 1) * a1 + 3) / 7;
                if (k >= 2 && a0 <= a1)
                    expect = k == 6 ? 0 : k == 7 ? 255 : ((6 - k) * a0 + (k - 1) * a1 + 2) / 5;
                const Rgba8 t = decode_texel(BlockFormat::Bc3, b, k & 3, k >> 2);
                const double g = decode_texel_golden(BlockFormat::Bc3, b, k & 3, k >> 2)[3];
                if (int(t[3]) != expect || int(t[3]) != int(std::floor(g + 0.5))) {
                    CAPTURE(a0);
                    CAPTURE(a1);
                    CAPTURE(k);
                    CHECK(int(t[3]) == expect);
                    CHECK(int(t[3]) == int(std::floor(g + 0.5)));
                }
            }
        }
}

TEST_CASE("block decoder: colours within the hand-derived bound of the golden, and nearest "
          "rounding closer to it than truncation") {
    // Bit replication is within 21/31 (5 bits; worst at 15, 16) and 45/63 (6 bits; at 31, 32)
    // of the exact c·255/(2^n − 1); the interpolants add the final rounding's 1/2. libsquish's
    // truncation can be 1 lower: its bound is the replication's + 1.
    const double e5 = 21.0 / 31.0, e6 = 45.0 / 63.0;
    const std::array<std::array<int, 2>, 3> fields{{{11, 5}, {5, 6}, {0, 5}}};
    double worst_end = 0, worst_mid = 0, worst_trunc = 0;
    std::size_t mids = 0, mids_nearest = 0;
    for (std::size_t ch = 0; ch < 3; ++ch) {
        const int bits = fields[ch][1];
        const double e = bits == 5 ? e5 : e6;
        for (int v0 = 0; v0 < 1 << bits; ++v0)
            for (int v1 = 0; v1 < 1 << bits; ++v1)
                for (BlockFormat f : {BlockFormat::Bc1, BlockFormat::Bc3}) {
                    const CompressedBlock c =
                        bc1_block(std::uint32_t(v0 << fields[ch][0]),
                                  std::uint32_t(v1 << fields[ch][0]), kAllColourIndices);
                    const CompressedBlock b =
                        f == BlockFormat::Bc1 ? c : bc3_block(255, 255, 0, c.word[0]);
                    const auto sq = squish_decode(f, b);
                    for (int x = 0; x < 4; ++x) {
                        const double g = decode_texel_golden(f, b, x, 0)[ch];
                        const double err = std::abs(decode_texel(f, b, x, 0)[ch] - g);
                        const double trunc = std::abs(sq[std::size_t(x)][ch] - g);
                        if (x < 2) {
                            CHECK(err <= e + 1e-12);
                            worst_end = std::max(worst_end, err);
                        } else {
                            CHECK(err <= e + 0.5 + 1e-12);
                            CHECK(trunc <= e + 1 + 1e-12);
                            worst_mid = std::max(worst_mid, err);
                            worst_trunc = std::max(worst_trunc, trunc);
                            ++mids;
                            mids_nearest += decode_texel(f, b, x, 0)[ch] == std::floor(g + 0.5);
                        }
                    }
                }
    }
    CHECK(worst_end == doctest::Approx(e6));
    CHECK(worst_mid < worst_trunc);
    MESSAGE("colour: endpoints within " << worst_end << ", interpolants " << worst_mid
                                        << " (truncation " << worst_trunc << "); " << mids_nearest
                                        << " of " << mids
                                        << " interpolants are the golden rounded to nearest");
}

TEST_CASE("block decoder against libsquish: equal but where its truncation must differ, by "
          "exactly 1") {
    Comparison c;
    // Random blocks of both formats (every bit uniform: both BC1 modes, both alpha modes).
    for (int n = 0; n < 20000; ++n) {
        for (BlockFormat f : {BlockFormat::Bc1, BlockFormat::Bc3}) {
            CompressedBlock b;
            b.word[0] = rng()();
            if (f == BlockFormat::Bc3) b.word[1] = rng()();
            compare(f, b, squish_decode(f, b), c);
        }
    }
    CHECK(c.unexpected == 0);
    CHECK(c.channels_differing > 0);
    MESSAGE("libsquish: " << c.channels_differing << " of " << 4 * c.texels
                          << " channels differ (by +1), all where the rule says");
}

namespace {

// OpenImageIO 2.4's BC1 / BC3 decoding, as measured (docs/stage_blockcodec.md): endpoints
// rounded to nearest from c·255/31, c·255/63 (not bit replication), the colour interpolants as
// ours on those endpoints ((2·E0 + E1 + 1)/3, (E0 + E1 + 1)/2), the alpha interpolants
// ⌊(n + 1)/7⌋, ⌊(n + 1)/5⌋ of the sums n ours rounds as ⌊(n + 3)/7⌋, ⌊(n + 2)/5⌋.
Rgba8 oiio_rule(BlockFormat f, const CompressedBlock& b, int k) {
    const std::uint64_t colour = f == BlockFormat::Bc1 ? b.word[0] : b.word[1];
    const int c0 = int(colour & 0xFFFF), c1 = int(colour >> 16 & 0xFFFF);
    const int index = int(colour >> (32 + 2 * k) & 3);
    const bool four = f == BlockFormat::Bc3 || c0 > c1;
    const std::array<std::array<int, 2>, 3> fields{{{11, 5}, {5, 6}, {0, 5}}};
    Rgba8 out{0, 0, 0, 255};
    for (std::size_t ch = 0; ch < 3; ++ch) {
        const int m = (1 << fields[ch][1]) - 1;
        const int v0 = c0 >> fields[ch][0] & m, v1 = c1 >> fields[ch][0] & m;
        const int e0 = (v0 * 255 + m / 2) / m, e1 = (v1 * 255 + m / 2) / m; // nearest
        const int e[4] = {e0, e1, four ? (2 * e0 + e1 + 1) / 3 : (e0 + e1 + 1) / 2,
                          four ? (e0 + 2 * e1 + 1) / 3 : 0};
        out[ch] = std::uint8_t(e[index]);
    }
    if (!four && index == 3) out[3] = 0;
    if (f == BlockFormat::Bc3) {
        const int a0 = int(b.word[0] & 0xFF), a1 = int(b.word[0] >> 8 & 0xFF);
        const int ai = int(b.word[0] >> (16 + 3 * k) & 7);
        int a = ai == 0 ? a0 : a1;
        if (ai >= 2 && a0 > a1) a = ((8 - ai) * a0 + (ai - 1) * a1 + 1) / 7;
        if (ai >= 2 && a0 <= a1)
            a = ai == 6 ? 0 : ai == 7 ? 255 : ((6 - ai) * a0 + (ai - 1) * a1 + 1) / 5;
        out[3] = std::uint8_t(a);
    }
    return out;
}

// OpenImageIO's level-0 pixels of a DDS file.
std::vector<std::uint8_t> oiio_pixels(const std::string& path, int w, int h) {
    std::string error;
    auto in = image_io::module().open(path, /*unassociated_alpha=*/true, error);
    REQUIRE_MESSAGE(in, error);
    REQUIRE(in->header().width == w);
    REQUIRE(in->header().height == h);
    std::vector<std::uint8_t> px(std::size_t(w) * std::size_t(h) * 4);
    REQUIRE_MESSAGE(in->read_uint8(4, px.data(), error), error);
    return px;
}

} // namespace

TEST_CASE("DDS files: libsquish's blocks read back at every level, OpenImageIO's pixels "
          "as its measured rule and within 1 of ours") {
    TempDir dir;
    for (BlockFormat f : {BlockFormat::Bc1, BlockFormat::Bc3}) {
        // The pattern (libsquish's compression, every level) at two sizes, and 256 × 256 texels
        // of uniformly random blocks (every mode, every index; level 0 only).
        std::vector<std::uint64_t> random_words;
        std::string random_file = texsim::testing::dds_header(f, 256, 256, 1);
        for (int n = 0; n < 64 * 64 * block_bytes(f) / 8; ++n) {
            const std::uint64_t w = rng()();
            for (int k = 0; k < 8; ++k) random_file += char(w >> (8 * k) & 0xFF);
        }
        for (const std::array<int, 2> size :
             {std::array<int, 2>{64, 64}, std::array<int, 2>{37, 10},
              std::array<int, 2>{256, 256}}) {
            const bool random = size[0] == 256;
            const std::string path = dir.write(
                std::string(to_string(f)) + std::to_string(size[0]) + ".dds",
                random ? random_file : texsim::testing::dds_test_file(f, size[0], size[1]));
            const DdsImage img = read_dds(path);
            CHECK(img.format == f);
            if (!random) {
                REQUIRE(img.levels.size() == mip_sizes(size[0], size[1]).size());
                // Each level's blocks are libsquish's compression of the pattern's level.
                const MipChain pattern =
                    build_mip_chain("p", texsim::testing::dds_test_pattern(f, size[0], size[1]));
                for (std::size_t L = 0; L < img.levels.size(); ++L) {
                    CHECK(img.levels[L].width == pattern.levels[L].width);
                    CHECK(img.levels[L].bytes ==
                          texsim::testing::compress_level(f, pattern.levels[L]));
                }
            }
            const std::vector<std::uint8_t> oiio = oiio_pixels(path, size[0], size[1]);
            const DdsLevel& l0 = img.levels[0];
            std::size_t not_rule = 0, differ = 0, alpha_differ = 0, alpha_unexpected = 0,
                        beyond_one = 0;
            for (int y = 0; y < size[1]; ++y)
                for (int x = 0; x < size[0]; ++x) {
                    const std::size_t bi = std::size_t((y / 4) * l0.blocks_x + x / 4);
                    const CompressedBlock b =
                        load_block(f, &l0.bytes[bi * std::size_t(block_bytes(f))]);
                    const int k = (y & 3) * 4 + (x & 3);
                    const std::size_t p =
                        (std::size_t(y) * std::size_t(size[0]) + std::size_t(x)) * 4;
                    const Rgba8 theirs{oiio[p], oiio[p + 1], oiio[p + 2], oiio[p + 3]};
                    const Rgba8 ours = decode_texel(f, b, x & 3, y & 3);
                    not_rule += theirs != oiio_rule(f, b, k);
                    for (std::size_t ch = 0; ch < 4; ++ch) {
                        const int d = int(ours[ch]) - int(theirs[ch]);
                        differ += d != 0;
                        beyond_one += d < -1 || d > 1;
                    }
                    if (f == BlockFormat::Bc3) {
                        // Alpha: ours is OpenImageIO's + 1 exactly where n mod 7 is 4 or 5
                        // (n mod 5 is 3), the sums it rounds down and ours up.
                        const int a0 = int(b.word[0] & 0xFF), a1 = int(b.word[0] >> 8 & 0xFF);
                        const int ai = int(b.word[0] >> (16 + 3 * k) & 7);
                        const int n7 = ((8 - ai) * a0 + (ai - 1) * a1) % 7;
                        const int n5 = ((6 - ai) * a0 + (ai - 1) * a1) % 5;
                        const int expect = ai < 2    ? 0
                                           : a0 > a1 ? (n7 == 4 || n7 == 5)
                                           : ai <= 5 ? n5 == 3
                                                     : 0;
                        const int d = int(ours[3]) - int(theirs[3]);
                        alpha_differ += d != 0;
                        alpha_unexpected += d != expect;
                    }
                }
            CHECK(not_rule == 0);
            CHECK(beyond_one == 0);
            CHECK(alpha_unexpected == 0);
            MESSAGE(std::string(to_string(f))
                    << " " << size[0] << "x" << size[1] << std::string(random ? " random" : "")
                    << ": OpenImageIO = its rule on every texel; " << differ << " of "
                    << 4 * size[0] * size[1] << " channels of ours differ from it by 1 ("
                    << alpha_differ << " of them alpha)");
        }
    }
}

TEST_CASE("DDS files: strict errors name the file, the key and the value") {
    TempDir dir;
    const std::string good = texsim::testing::dds_test_file(BlockFormat::Bc1, 16, 8);
    const auto u32_at = [](std::string s, std::size_t at, std::uint32_t v) {
        for (int k = 0; k < 4; ++k) s[at + std::size_t(k)] = char(v >> (8 * k) & 0xFF);
        return s;
    };
    struct Case {
        const char* name;
        std::string bytes;
        std::vector<std::string> needles;
    };
    const std::vector<Case> cases{
        {"magic", "PNG " + good.substr(4), {"magic", "'PNG '"}},
        {"fourcc", u32_at(good, 84, 0x33545844), {"ddspf.dwFourCC", "'DXT3'", "unsupported"}},
        {"dx10", u32_at(good, 84, 0x30315844), {"ddspf.dwFourCC", "'DX10'"}},
        {"no_fourcc", u32_at(good, 80, 0x40), {"ddspf.dwFlags", "0x40"}},
        {"size", u32_at(good, 4, 100), {"dwSize", "100"}},
        {"mips", u32_at(good, 28, 9), {"dwMipMapCount", "9", "1 … 5"}},
        {"zero_mips", u32_at(good, 28, 0), {"dwMipMapCount", "= 0"}},
        {"linear", u32_at(good, 20, 63), {"dwPitchOrLinearSize", "63", "expected 64"}},
        {"width", u32_at(good, 16, 0), {"dwWidth", "= 0"}},
        {"cube", u32_at(good, 112, 0x200), {"dwCaps2", "0x200"}},
        {"truncated", good.substr(0, good.size() - 1), {"truncated", "bytes of blocks"}},
        {"short", good.substr(0, 60), {"truncated", "60 bytes"}},
        {"trailing", good + "xx", {"2 bytes after the last MIP level"}},
    };
    for (const Case& c : cases) {
        CAPTURE(c.name);
        const std::string path = dir.write(std::string(c.name) + ".dds", c.bytes);
        std::string what;
        try {
            read_dds(path, "scene.json: textures.t.file");
        } catch (const InputError& e) {
            what = e.what();
        }
        CAPTURE(what);
        CHECK(what.find("scene.json: textures.t.file") == 0);
        CHECK(what.find(path) != std::string::npos);
        for (const std::string& n : c.needles) CHECK(what.find(n) != std::string::npos);
    }
    // Through the CLI: exit 2, the scene's key, the file.
    const std::string bad = dir.write("bad.dds", u32_at(good, 84, 0x33545844));
    const std::string scene = dir.write(
        "s.json", texsim::testing::replaced_once(
                      texsim::testing::kSmallScene,
                      R"("t": {"type": "checker", "size": [32, 32], "squares": 4})",
                      R"("t": {"type": "dds", "file": "bad.dds", "block_offset": [1, 2]})"));
    const auto r = texsim::testing::run_cli({"info", scene});
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err.find("textures.t.file") != std::string::npos);
    CHECK(r.err.find("bad.dds") != std::string::npos);
    CHECK(r.err.find("'DXT3'") != std::string::npos);
    // block_offset: 0 … 3, and on dds textures only.
    dir.write("good.dds", good);
    for (const auto& [offset, needle] :
         {std::pair{"[4, 0]", "block_offset[0]"}, std::pair{"[0, -1]", "block_offset[1]"}}) {
        const auto r2 = texsim::testing::run_cli(
            {"info",
             dir.write(
                 "o.json",
                 texsim::testing::replaced_once(
                     texsim::testing::kSmallScene,
                     R"("t": {"type": "checker", "size": [32, 32], "squares": 4})",
                     std::string(R"("t": {"type": "dds", "file": "good.dds", "block_offset": )") +
                         offset + "}"))});
        CHECK(r2.code == 2);
        CHECK(r2.err.find(needle) != std::string::npos);
    }
    const auto r3 = texsim::testing::run_cli(
        {"info", dir.write("c.json", texsim::testing::replaced_once(
                                         texsim::testing::kSmallScene, R"("squares": 4})",
                                         R"("squares": 4, "block_offset": [1, 1]})"))});
    CHECK(r3.code == 2);
    CHECK(r3.err.find("applies to type \"dds\" only") != std::string::npos);
}

TEST_CASE("block grid offset du, dv: the texel the fetch reads, the address fields and the "
          "block addresses") {
    TempDir dir;
    const std::string path =
        dir.write("t.dds", texsim::testing::dds_test_file(BlockFormat::Bc1, 64, 32));
    const DdsImage img = read_dds(path);
    for (const std::array<int, 2> off :
         {std::array<int, 2>{0, 0}, std::array<int, 2>{3, 1}, std::array<int, 2>{2, 2}}) {
        const int du = off[0], dv = off[1];
        const MipChain chain = make_compressed_chain("t", path, du, dv);
        REQUIRE(chain.levels_count() == 7);
        for (int L = 0; L < chain.levels_count(); ++L) {
            const MipLevel& l = chain.levels[std::size_t(L)];
            const DdsLevel& d = img.levels[std::size_t(L)];
            const int oL = du >> L, pL = dv >> L;
            for (int j = 0; j < l.height; ++j)
                for (int i = 0; i < l.width; ++i) {
                    // Stored texel ((i − du_L) mod w, (j − dv_L) mod h), by hand.
                    const int si = (i - oL + l.width) % l.width,
                              sj = (j - pL + l.height) % l.height;
                    const CompressedBlock b =
                        load_block(BlockFormat::Bc1,
                                   &d.bytes[std::size_t((sj / 4) * d.blocks_x + si / 4) * 8]);
                    const Rgba8 expect = decode_texel(BlockFormat::Bc1, b, si % 4, sj % 4);
                    if (texel_at(chain, L, i, j) != expect || l.at(i, j) != expect) {
                        CAPTURE(L);
                        CAPTURE(i);
                        CAPTURE(j);
                        CHECK(texel_at(chain, L, i, j) == expect);
                        CHECK(l.at(i, j) == expect); // the decoded array the batches gather
                    }
                }
        }
        // The address unit: block and local in the offset grid, the paper's fu, cu from them,
        // the addresses those of the stored blocks.
        const AddressSetup s = make_address_setup(chain, TextureBinding{}, Layout::MipPair);
        REQUIRE(s.grid);
        CHECK(s.block_base == std::vector<std::uint32_t>{0, 1024, 1280, 1344, 1360, 1368, 1376});
        const AddressUnit unit{HardwareConfig{}};
        for (int L = 0; L < 3; ++L)
            for (int x = 0; x < 64; ++x) {
                // u such that s = u·2^−L − 0.5 has i0 = x (α = 0.5): u = (x + 1)·2^L texels.
                const TexCoord u = TexCoord::from_raw(std::int64_t(x + 1) << (8 + L));
                const TexCoord v = TexCoord::from_raw(std::int64_t(5) << (8 + L));
                const LevelAddress fine = unit.level(s, u, v, L, L);
                // Level L split as a coarse parent (of level L − 1's lookups; level 0 is none).
                const LevelAddress coarse = unit.level(s, u, v, L, std::max(L - 1, 0));
                const int w = 64 >> L, h = 32 >> L;
                const int i0 = x % w, oL = du >> L, pL = dv >> L;
                REQUIRE(fine.i[0] == i0);
                REQUIRE(fine.j[0] == 4);
                CHECK(int(fine.su.local) == ((i0 - oL) & 7));
                CHECK(fine.su.block == (i0 - oL) >> 3);
                CHECK(int(fine.su.local) + (oL & 3) == paper_fine_local(i0, oL));
                if (L > 0) {
                    CHECK(int(coarse.su.local) == ((i0 - oL) & 3));
                    CHECK(int(coarse.su.local) + (oL & 3) == paper_coarse_local(i0, du >> (L - 1)));
                }
                CHECK(int(fine.sv.local) == ((4 - pL) & 7));
                for (int k = 0; k < 4; ++k) {
                    const int ti = fine.i[std::size_t(k & 1)], tj = fine.j[std::size_t(k >> 1)];
                    const int si = (ti - oL + w) % w, sj = (tj - pL + h) % h;
                    CHECK(fine.addr[std::size_t(k)] ==
                          s.block_base[std::size_t(L)] +
                              std::uint32_t(((sj / 4) * ((w + 3) / 4) + si / 4) * 8));
                }
            }
    }
}

TEST_CASE("the end-to-end golden reads a compressed texture through the golden decoder") {
    TempDir dir;
    for (BlockFormat f : {BlockFormat::Bc1, BlockFormat::Bc3}) {
        const std::string path = dir.write("t.dds", texsim::testing::dds_test_file(f, 32, 16));
        const DdsImage img = read_dds(path);
        const MipChain chain = make_compressed_chain("t", path, 1, 2);
        TextureBinding b;
        b.filter = Filter::Bilinear;
        const AddressSetup s = make_address_setup(chain, b, Layout::MipPair);
        long unrounded = 0, checked = 0;
        for (int L = 0; L < chain.levels_count(); ++L) {
            const MipLevel& l = chain.levels[std::size_t(L)];
            const DdsLevel& d = img.levels[std::size_t(L)];
            const int oL = 1 >> L, pL = 2 >> L;
            for (int j = 0; j < l.height; ++j)
                for (int i = 0; i < l.width; ++i) {
                    // The stored texel by hand, decoded by the golden rule.
                    const int si = (i - oL + l.width) % l.width,
                              sj = (j - pL + l.height) % l.height;
                    const std::size_t at =
                        std::size_t((sj / 4) * d.blocks_x + si / 4) * std::size_t(block_bytes(f));
                    const auto expect =
                        decode_texel_golden(f, load_block(f, &d.bytes[at]), si % 4, sj % 4);
                    CHECK(texel_golden(chain, L, i, j) == expect);
                    // At the texel's centre (α = β = 0) the golden lookup is that texel,
                    // unrounded; the fixed decoder's is it rounded, within 0.5 but for the
                    // endpoints' replication (stage_blockcodec.md: 1.214).
                    const double u = std::ldexp(i + 0.5, L), v = std::ldexp(j + 0.5, L);
                    const auto g = golden_level(s, chain, b, u, v, L);
                    CHECK(g == expect);
                    const Rgba8 fixed = texel_at(chain, L, i, j);
                    for (std::size_t c = 0; c < 4; ++c) {
                        CHECK(std::fabs(fixed[c] - expect[c]) <= 1.214);
                        unrounded += expect[c] != std::floor(expect[c]);
                    }
                    ++checked;
                }
        }
        CAPTURE(int(f));
        CHECK(checked == 32 * 16 + 16 * 8 + 8 * 4 + 4 * 2 + 2 * 1 + 1 * 1);
        CHECK(unrounded > 0); // the golden decoder's interpolants are not integers
    }
}

TEST_CASE("timing: compressed blocks through the cache - BC1 0.5 and BC3 1 byte a texel") {
    // One plane with a 64 × 64 texture, du = dv = 0 and du = 1. Footprint rows j = 0, 1 and
    // i = (x, x + 1) for x = 0 … 62 at level 0, 64-byte lines:
    //   BC1: texel i's block is i >> 2, at byte 8·(i >> 2) of row 0 of blocks (j < 4): line
    //        i >> 5. x = 0 … 30 touch line 0 only; x = 31 touches lines 0 and 1 (texels 31,
    //        32); with du = 1 stored column (i − 1) mod 64: x = 0 reads columns 63 and 0
    //        (lines 1 and 0), x = 31 reads 30, 31 (line 0 only), x = 32 reads 31, 32 (lines 0
    //        and 1).
    //   BC3: 16-byte blocks: line i >> 4; x = 15, 31, 47 straddle two lines (du = 1: x = 0
    //        (lines 3 and 0), 16, 32, 48).
    // A sweep of all 63 footprints reads 2 lines (BC1, 128 bytes) or 4 (BC3, 256 bytes) once
    // each: cold misses only, in a cache that holds them all.
    // Cycles (default knobs, test_timing.cpp's header): pixel k issued at k has its tag check
    // at 26 + k (1 + 17 + 6 + 2) and, were it a hit, its read at 27 + k. Pixel 0 misses line 0 at
    // its tag check (26): the request leaves at 27, data from 227, usable at 231 (4 transfer
    // cycles), 204 cycles late; the
    // pixels behind it read one per cycle from 231, pixel k at 231 + k (the fragment FIFO of
    // 256 holds them all). A line first needed by pixel k misses at 26 + k and is usable at
    // 26 + k + 1 + 200 + 4 = 231 + k, exactly its read slot (the bus is free: one line per ≥ 15
    // pixels), so no later miss adds a cycle: cycles = 63 + 31 + 204 = 298 for BC1 and BC3 with
    // du = 0. With du = 1 pixel 0's texel 0 is stored in column 63 (the last block of the
    // row: line 1 of BC1, line 3 of BC3), so pixel 0 misses two lines and the second waits for
    // the bus: usable at 235, + 4: 302.
    TempDir dir;
    for (BlockFormat f : {BlockFormat::Bc1, BlockFormat::Bc3}) {
        dir.write("t.dds", texsim::testing::dds_test_file(f, 64, 64));
        for (int du : {0, 1}) {
            const std::string scene_path = dir.write(
                "s.json", texsim::testing::replaced_once(
                              texsim::testing::kSmallScene,
                              R"("t": {"type": "checker", "size": [32, 32], "squares": 4})",
                              R"("t": {"type": "dds", "file": "t.dds", "block_offset": [)" +
                                  std::to_string(du) + ", 0]}"));
            const Scene scene = load_scene(scene_path);
            const Pipeline p(scene, PipelineOptions{false});
            const timing::TextureMemory mem(p, 64);
            const int bytes = block_bytes(f);
            // One texture, its blocks (BC1 2744 bytes, BC3 5488 over the 7 levels) rounded up to
            // 4 KiB.
            CHECK(mem.total_bytes() == (f == BlockFormat::Bc1 ? 4096u : 8192u));
            std::vector<timing::PixelWork> works;
            for (int x = 0; x < 63; ++x) {
                PixelLookups px;
                px.object = 0;
                px.count = 1;
                px.chain[0] = &p.textures()[0];
                px.sample[0].fine.level = 0;
                px.sample[0].fine.i = {x, x + 1};
                px.sample[0].fine.j = {0, 1};
                timing::PixelWork w;
                mem.describe(px, w);
                std::vector<std::uint64_t> lines(w.lines.begin(), w.lines.end());
                const int a = (x - du + 64) % 64, b = (x + 1 - du + 64) % 64;
                const std::uint64_t la = std::uint64_t(a / 4 * bytes / 64),
                                    lb = std::uint64_t(b / 4 * bytes / 64);
                CAPTURE(x);
                CHECK(lines.size() == (la == lb ? 1u : 2u));
                CHECK(w.filter_passes == 1);
                works.push_back(w);
            }
            // Through the timing model: every line missed once, the rest hits.
            HardwareConfig cfg;
            timing::TimingModel m(cfg, false);
            std::size_t next = 0;
            const timing::TimingStats st = m.run(
                [&](timing::TimedPixel& t) {
                    if (next == works.size()) return false;
                    t.x = int(next);
                    t.y = 0;
                    t.work = works[next++];
                    return true;
                },
                [](const timing::TimedPixel&) {});
            const std::uint64_t lines = f == BlockFormat::Bc1 ? 2 : 4;
            CHECK(st.cache_misses == lines);
            CHECK(st.bytes_read == 64 * lines);
            CAPTURE(du);
            CHECK(st.cycles == 63u + 31 + 204 + (du == 1 ? 4 : 0));
        }
    }
}
