// Independent cross-check of texsim's golden bilinear and trilinear (SPEC §4.3–4.4) against
// OpenImageIO 2.4's TextureSystem on the same texels and coordinates (docs/oiio_crosscheck.md).
//
// texsim's mip chain (build_mip_chain) is written level by level, as UINT8, into a tiled,
// MIP-mapped TIFF, so OpenImageIO filters exactly texsim's texels (its own make_texture would
// downsample differently). texsim side: u = s·w0, v = t·h0, address_golden → indices and
// weights, texels fetched at those indices (border colour for −1), bilinear_golden /
// trilinear_golden. OpenImageIO side: TextureSystem::texture with InterpBilinear and
// MipModeNoMIP / MipModeOneLevel / MipModeTrilinear, result × 255. They must agree to float
// precision (kTol, in 0…255 units). Each test also checks that a wrong convention (flipped t,
// no half-texel offset, another level rule) would disagree, so the agreement means something.

#include <texsim/address.hpp>
#include <texsim/texture.hpp>
#include <texsim/trilinear.hpp>

#include <doctest/doctest.h>

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <OpenImageIO/ustring.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "bench/oiio_lookups.hpp"

namespace {

using namespace texsim;
using OIIO::TextureOpt;

// OpenImageIO computes in float on texels / 255: a few float ulps of 1.0, times 255.
constexpr double kTol = 1e-4;

class ScratchDir {
public:
    ScratchDir() {
        std::random_device rd;
        path_ = std::filesystem::temp_directory_path() /
                ("texsim-oiio-" + std::to_string(rd()) + std::to_string(rd()));
        std::filesystem::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    std::filesystem::path path_;
};

// Seeded random RGBA texels (no symmetry: a flipped axis or a half-texel shift shows).
MipLevel random_level(int w, int h, std::uint32_t seed) {
    std::mt19937 rng(seed);
    MipLevel l;
    l.width = w;
    l.height = h;
    l.texels.resize(std::size_t(w) * std::size_t(h));
    for (Rgba8& t : l.texels)
        for (auto& c : t) c = std::uint8_t(rng() >> 24);
    return l;
}

// Every level of `chain` into one tiled TIFF, as the bench writes it (sim/bench), on a
// writer that can hold them: tiles, and MIP levels or appended subimages.
void write_mip_tiff(const std::string& path, const MipChain& chain) {
    auto out = OIIO::ImageOutput::create(path);
    REQUIRE(out);
    REQUIRE(out->supports("tiles"));
    REQUIRE((out->supports("mipmap") ||
             (out->supports("multiimage") && out->supports("appendsubimage"))));
    texsim::bench::write_mip_tiff(path, chain);
}

// The file holds exactly texsim's bytes at every level (no premultiplication, no conversion).
void check_file_bytes(const std::string& path, const MipChain& chain) {
    auto in = OIIO::ImageInput::open(path);
    REQUIRE(in);
    for (int L = 0; L < chain.levels_count(); ++L) {
        const MipLevel& l = chain.levels[std::size_t(L)];
        REQUIRE(in->seek_subimage(0, L));
        REQUIRE(in->spec().width == l.width);
        REQUIRE(in->spec().height == l.height);
        REQUIRE(in->spec().tile_width == 16);
        std::vector<Rgba8> back(l.texels.size());
        REQUIRE(in->read_image(0, L, 0, 4, OIIO::TypeDesc::UINT8, back.data()));
        CHECK(back == l.texels);
    }
    CHECK_FALSE(in->seek_subimage(0, chain.levels_count()));
    CHECK_FALSE(in->seek_subimage(1, 0)); // one subimage with MIP levels, not several images
}

// The shared TextureSystem, no automatic MIP generation. (create(false) + destroy() trips
// AddressSanitizer's new-delete-type-mismatch inside libOpenImageIO 2.4.7; the shared one is
// never deleted.) Each test writes its files under a fresh folder, and drops them from the
// cache when done.
class Oiio {
public:
    Oiio() : ts_(OIIO::TextureSystem::create(true)) {
        ts_->attribute("automip", 0);
        ts_->attribute("autotile", 0);
    }
    ~Oiio() {
        ts_->invalidate_all(true);
        ts_->close_all();
        OIIO::TextureSystem::destroy(ts_);
    }
    Oiio(const Oiio&) = delete;
    Oiio& operator=(const Oiio&) = delete;

    // 0…255. opt is copied: the call may modify it.
    std::array<double, 4> lookup(const std::string& file, TextureOpt opt, float s, float t,
                                 float dsdx = 0, float dtdx = 0, float dsdy = 0,
                                 float dtdy = 0) const {
        float r[4] = {-1, -1, -1, -1};
        const bool ok = ts_->texture(OIIO::ustring(file), opt, s, t, dsdx, dtdx, dsdy, dtdy, 4, r);
        if (!ok) FAIL("OpenImageIO texture(): " << ts_->geterror());
        return {r[0] * 255.0, r[1] * 255.0, r[2] * 255.0, r[3] * 255.0};
    }

private:
    OIIO::TextureSystem* ts_;
};

TextureOpt::Wrap oiio_wrap(Wrap w) {
    switch (w) {
    case Wrap::Repeat:
        return TextureOpt::WrapPeriodic;
    case Wrap::MirroredRepeat:
        return TextureOpt::WrapMirror;
    case Wrap::ClampToEdge:
        return TextureOpt::WrapClamp;
    case Wrap::ClampToBorder:
        return TextureOpt::WrapBlack; // = border colour (0, 0, 0, 0)
    }
    return TextureOpt::WrapDefault;
}

TextureOpt make_opt(Wrap w, TextureOpt::MipMode mip) {
    TextureOpt opt;
    opt.swrap = opt.twrap = oiio_wrap(w);
    opt.interpmode = TextureOpt::InterpBilinear;
    opt.mipmode = mip;
    return opt;
}

AddressSetup setup_for(const MipChain& chain, Wrap w) {
    TextureBinding b;
    b.wrap_s = b.wrap_t = w;
    b.filter = Filter::Bilinear;
    b.border = Rgba8{0, 0, 0, 0};
    return make_address_setup(chain, b, Layout::MipPair);
}

struct Footprint {
    Quad q;
    double alpha, beta;
};

// texsim's golden address at `level` for texel coordinates (u, v) of level 0, and the four
// texels; the indices are also checked against wrap_index on ⌊u·2^−L − 0.5⌋ (+1).
Footprint texsim_footprint(const MipChain& chain, const AddressSetup& setup, double u, double v,
                           int level) {
    const MipLevel& l = chain.levels[std::size_t(level)];
    const AddressGolden g = address_golden(setup, u, v, level);
    const auto i0 = std::int64_t(std::floor(std::ldexp(u, -level) - 0.5));
    const auto j0 = std::int64_t(std::floor(std::ldexp(v, -level) - 0.5));
    const std::array<std::int64_t, 2> wi{wrap_index(setup.wrap_s, i0, l.width),
                                         wrap_index(setup.wrap_s, i0 + 1, l.width)};
    const std::array<std::int64_t, 2> wj{wrap_index(setup.wrap_t, j0, l.height),
                                         wrap_index(setup.wrap_t, j0 + 1, l.height)};
    if (g.i != wi || g.j != wj)
        FAIL("address_golden and wrap_index disagree at u " << u << " v " << v);
    Footprint f{};
    for (std::size_t k = 0; k < 4; ++k) {
        const std::int64_t i = g.i[k & 1], j = g.j[k >> 1];
        f.q[k] = i < 0 || j < 0 ? Rgba8{0, 0, 0, 0} : l.at(int(i), int(j));
    }
    f.alpha = g.alpha;
    f.beta = g.beta;
    return f;
}

std::array<double, 4> texsim_bilinear(const MipChain& chain, const AddressSetup& setup, double u,
                                      double v, int level = 0) {
    const Footprint f = texsim_footprint(chain, setup, u, v, level);
    return bilinear_golden(f.q, f.alpha, f.beta);
}

double max_abs_diff(const std::array<double, 4>& a, const std::array<double, 4>& b) {
    double m = 0;
    for (std::size_t k = 0; k < 4; ++k) m = std::max(m, std::abs(a[k] - b[k]));
    return m;
}

// Coordinates: every texel centre and every texel boundary (row by row, with a column and
// row of each), then seeded random ones on a 2^−16 grid in [−1.5, 2.5) (exact in float after
// × width for every width used here, so both sides see the same weights).
std::vector<std::array<float, 2>> coordinates(int w, int h, std::uint32_t seed, int n_random) {
    std::vector<std::array<float, 2>> st;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            st.push_back({(float(i) + 0.5f) / float(w), (float(j) + 0.5f) / float(h)});
            st.push_back({float(i) / float(w), (float(j) + 0.5f) / float(h)});
            st.push_back({(float(i) + 0.5f) / float(w), float(j) / float(h)});
            st.push_back({float(i) / float(w), float(j) / float(h)});
        }
    st.push_back({1.0f, 1.0f});
    st.push_back({0.0f, 1.0f});
    st.push_back({1.0f, 0.0f});
    std::mt19937 rng(seed);
    for (int k = 0; k < n_random; ++k) {
        const float s = std::ldexp(float(rng() >> 14), -16) - 1.5f; // 18 bits: [0, 4) − 1.5
        const float t = std::ldexp(float(rng() >> 14), -16) - 1.5f;
        st.push_back({s, t});
    }
    return st;
}

// OpenImageIO's trilinear level choice (texturesys.cpp, compute_miplevels and
// texture_lookup_trilinear_mipmap; verified below): filter width from the derivatives,
// conservative = max of the two axes, else min; then the first level m whose
// r = width · min(w_m, h_m) ≤ 1 (in float); levels (m−1, m), the coarser weighted
// clamp(2r − 1, 0, 1). None (magnification) → level 0 alone; past the coarsest → it alone.
struct LevelChoice {
    int fine = 0, coarse = 0;
    float blend = 0; // weight of `coarse`
};

enum class LevelRule { Oiio, WidthOnly, Reciprocal };

LevelChoice oiio_levels(const MipChain& chain, float dsdx, float dtdx, float dsdy, float dtdy,
                        bool conservative, LevelRule rule = LevelRule::Oiio) {
    const float sfilt = std::max(std::abs(dsdx), std::abs(dsdy));
    const float tfilt = std::max(std::abs(dtdx), std::abs(dtdy));
    const float width = conservative ? std::max(sfilt, tfilt) : std::min(sfilt, tfilt);
    const int n = chain.levels_count();
    for (int m = 0; m < n; ++m) {
        const MipLevel& l = chain.levels[std::size_t(m)];
        const int res = rule == LevelRule::WidthOnly ? l.width : std::min(l.width, l.height);
        const float r = width * float(res);
        if (r <= 1.0f) {
            if (m == 0) return {0, 0, 0.0f};
            const float blend = rule == LevelRule::Reciprocal ? 2.0f - 1.0f / r : 2.0f * r - 1.0f;
            return {m - 1, m, std::clamp(blend, 0.0f, 1.0f)};
        }
    }
    return {n - 1, n - 1, 0.0f};
}

std::array<double, 4> texsim_trilinear(const MipChain& chain, const AddressSetup& setup, double u,
                                       double v, const LevelChoice& lc) {
    const Footprint f = texsim_footprint(chain, setup, u, v, lc.fine);
    const Footprint c = texsim_footprint(chain, setup, u, v, lc.coarse);
    return trilinear_golden(f.q, c.q, f.alpha, f.beta, c.alpha, c.beta, double(lc.blend));
}

struct Texture {
    std::string file;
    MipChain chain;
};

Texture make_texture_file(const ScratchDir& dir, int w, int h, std::uint32_t seed) {
    Texture t;
    t.file = dir.file("tex" + std::to_string(w) + "x" + std::to_string(h) + ".tif");
    t.chain = build_mip_chain("random", random_level(w, h, seed));
    write_mip_tiff(t.file, t.chain);
    check_file_bytes(t.file, t.chain);
    return t;
}

const std::array<std::array<int, 2>, 2> kSizes{{{64, 64}, {64, 16}}};

} // namespace

TEST_CASE("oiio: the MIP-mapped TIFF holds texsim's chain, and OpenImageIO sees every level") {
    ScratchDir dir;
    Oiio oiio;
    for (const auto& size : kSizes) {
        const int w = size[0], h = size[1];
        CAPTURE(w);
        CAPTURE(h);
        const Texture tex = make_texture_file(dir, w, h, std::uint32_t(w * 1000 + h));
        CHECK(tex.chain.levels_count() == int(mip_sizes(w, h).size()));
        // At each texel centre of level 0, NoMIP bilinear returns that texel exactly: pins
        // centres at +0.5 and t = 0 as the top row (row 0 of MipLevel).
        const TextureOpt opt = make_opt(Wrap::Repeat, TextureOpt::MipModeNoMIP);
        const MipLevel& l0 = tex.chain.levels[0];
        int wrong = 0;
        for (int j = 0; j < h; ++j)
            for (int i = 0; i < w; ++i) {
                const auto r = oiio.lookup(tex.file, opt, (float(i) + 0.5f) / float(w),
                                           (float(j) + 0.5f) / float(h));
                for (std::size_t k = 0; k < 4; ++k)
                    if (std::abs(r[k] - l0.at(i, j)[k]) > kTol) ++wrong;
            }
        CHECK(wrong == 0);
        // OneLevel with a filter of one texel of level L (width·res_L = 1) samples level L:
        // every level of the file is there, in texsim's order and sizes.
        for (int L = 1; L < tex.chain.levels_count(); ++L) {
            const MipLevel& l = tex.chain.levels[std::size_t(L)];
            CAPTURE(L);
            const float d = 1.0f / float(std::min(l.width, l.height));
            const LevelChoice lc = oiio_levels(tex.chain, d, 0, 0, d, true);
            if (lc.coarse != L) continue; // 1-texel-high tail: same min(w, h) as level L−1
            const auto r =
                oiio.lookup(tex.file, make_opt(Wrap::Repeat, TextureOpt::MipModeOneLevel),
                            0.5f / float(l.width), 0.5f / float(l.height), d, 0, 0, d);
            for (std::size_t k = 0; k < 4; ++k) CHECK(std::abs(r[k] - l.at(0, 0)[k]) <= kTol);
        }
    }
}

TEST_CASE("oiio: level-0 bilinear agrees with bilinear_golden in every wrap mode") {
    ScratchDir dir;
    Oiio oiio;
    for (const auto& size : kSizes) {
        const int w = size[0], h = size[1];
        const Texture tex = make_texture_file(dir, w, h, std::uint32_t(w * 77 + h));
        const auto st = coordinates(w, h, std::uint32_t(w + h), 4000);
        for (const Wrap wrap :
             {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat, Wrap::ClampToBorder}) {
            CAPTURE(w);
            CAPTURE(h);
            CAPTURE(std::string(to_string(wrap)));
            const AddressSetup setup = setup_for(tex.chain, wrap);
            for (const auto mip : {TextureOpt::MipModeNoMIP, TextureOpt::MipModeOneLevel}) {
                CAPTURE(int(mip));
                const TextureOpt opt = make_opt(wrap, mip);
                double worst = 0, flipped_t = 0, no_half = 0;
                for (const auto& c : st) {
                    const float s = c[0], t = c[1];
                    const auto o = oiio.lookup(tex.file, opt, s, t);
                    const double u = double(s) * w, v = double(t) * h;
                    worst =
                        std::max(worst, max_abs_diff(o, texsim_bilinear(tex.chain, setup, u, v)));
                    // Wrong conventions, for contrast: t up from the bottom; centres at 0.
                    flipped_t = std::max(
                        flipped_t,
                        max_abs_diff(o, texsim_bilinear(tex.chain, setup, u, (1.0 - t) * h)));
                    no_half = std::max(no_half, max_abs_diff(o, texsim_bilinear(tex.chain, setup,
                                                                                u + 0.5, v + 0.5)));
                }
                MESSAGE(w << "x" << h << " " << std::string(to_string(wrap)) << " mipmode "
                          << int(mip) << ": " << st.size()
                          << " lookups, max |OIIO − golden| = " << worst);
                CHECK(worst <= kTol);
                CHECK(flipped_t > 10);
                CHECK(no_half > 10);
            }
        }
    }
}

TEST_CASE("oiio: trilinear agrees with trilinear_golden at OpenImageIO's levels and weight") {
    ScratchDir dir;
    Oiio oiio;
    for (const auto& size : kSizes) {
        const int w = size[0], h = size[1];
        const Texture tex = make_texture_file(dir, w, h, std::uint32_t(w * 31 + h));
        std::mt19937 rng(std::uint32_t(7 * w + h));
        const float lo = -std::log2(float(std::min(w, h))) - 1.0f;
        const auto unit = [&rng] { return float(rng() >> 8) * 0x1p-24f; };
        for (const Wrap wrap : {Wrap::Repeat, Wrap::ClampToEdge}) {
            CAPTURE(w);
            CAPTURE(h);
            CAPTURE(std::string(to_string(wrap)));
            const AddressSetup setup = setup_for(tex.chain, wrap);
            for (const bool conservative : {true, false}) {
                CAPTURE(conservative);
                TextureOpt opt = make_opt(wrap, TextureOpt::MipModeTrilinear);
                opt.conservative_filter = conservative;
                TextureOpt one_level = make_opt(wrap, TextureOpt::MipModeOneLevel);
                one_level.conservative_filter = conservative;
                double worst = 0, worst_reciprocal = 0, worst_width_only = 0, worst_other = 0;
                double one_level_worst = 0, one_level_finer = 0;
                int blended = 0, lookups = 0;
                std::array<int, 16> level_hits{};
                const auto one = [&](float s, float t, float dsdx, float dtdx, float dsdy,
                                     float dtdy) {
                    const auto o = oiio.lookup(tex.file, opt, s, t, dsdx, dtdx, dsdy, dtdy);
                    const double u = double(s) * w, v = double(t) * h;
                    const LevelChoice lc =
                        oiio_levels(tex.chain, dsdx, dtdx, dsdy, dtdy, conservative);
                    worst = std::max(worst,
                                     max_abs_diff(o, texsim_trilinear(tex.chain, setup, u, v, lc)));
                    const LevelChoice rc = oiio_levels(tex.chain, dsdx, dtdx, dsdy, dtdy,
                                                       conservative, LevelRule::Reciprocal);
                    worst_reciprocal =
                        std::max(worst_reciprocal,
                                 max_abs_diff(o, texsim_trilinear(tex.chain, setup, u, v, rc)));
                    const LevelChoice wc = oiio_levels(tex.chain, dsdx, dtdx, dsdy, dtdy,
                                                       conservative, LevelRule::WidthOnly);
                    worst_width_only =
                        std::max(worst_width_only,
                                 max_abs_diff(o, texsim_trilinear(tex.chain, setup, u, v, wc)));
                    const LevelChoice oc =
                        oiio_levels(tex.chain, dsdx, dtdx, dsdy, dtdy, !conservative);
                    worst_other = std::max(
                        worst_other, max_abs_diff(o, texsim_trilinear(tex.chain, setup, u, v, oc)));
                    // MipModeOneLevel: the coarser of the two levels (m), alone.
                    const auto o1 = oiio.lookup(tex.file, one_level, s, t, dsdx, dtdx, dsdy, dtdy);
                    one_level_worst = std::max(
                        one_level_worst,
                        max_abs_diff(o1, texsim_bilinear(tex.chain, setup, u, v, lc.coarse)));
                    if (lc.fine != lc.coarse)
                        one_level_finer = std::max(
                            one_level_finer,
                            max_abs_diff(o1, texsim_bilinear(tex.chain, setup, u, v, lc.fine)));
                    if (lc.blend > 0 && lc.blend < 1) ++blended;
                    ++level_hits[std::size_t(lc.coarse)];
                    ++lookups;
                };
                for (int k = 0; k < 3000; ++k) {
                    const float s = std::ldexp(float(rng() >> 14), -16) - 1.5f;
                    const float t = std::ldexp(float(rng() >> 14), -16) - 1.5f;
                    // Filter widths log-uniform from a half texel of level 0 (magnification)
                    // to 2 (past the coarsest level): 2^−7 … 2^1 for 64×64, 2^−5 … 2^1 for
                    // 64×16 (OpenImageIO measures against min(w, h)).
                    const float a = std::exp2(lo + (1.0f - lo) * unit());
                    if (k % 3 == 0) {
                        one(s, t, a, 0, 0, a); // isotropic
                    } else {
                        // Anisotropic, signed, with cross terms: conservative (max) and
                        // non-conservative (min) choose different levels.
                        const float b = a * (0.25f + 0.75f * unit());
                        const float c = a * (unit() - 0.5f) * 0.5f, d = b * (unit() - 0.5f) * 0.5f;
                        if (k % 2 == 0)
                            one(s, t, a, d, c, b);
                        else
                            one(s, t, d, b, a, c);
                    }
                }
                // Exact level boundaries: width·res_m = 1 (the coarser level alone) and
                // = 1/2 (the finer alone).
                for (int m = 0; m < tex.chain.levels_count(); ++m) {
                    const MipLevel& l = tex.chain.levels[std::size_t(m)];
                    const float d = 1.0f / float(std::min(l.width, l.height));
                    for (const float f : {1.0f, 0.5f, 0.75f})
                        one(0.3f + 0.01f * float(m), 0.7f, d * f, 0, 0, d * f);
                }
                MESSAGE(w << "x" << h << " " << std::string(to_string(wrap)) << " conservative "
                          << conservative << ": " << lookups << " lookups (" << blended
                          << " blending two levels), max |OIIO − golden| = " << worst
                          << "; with 2 − 1/r: " << worst_reciprocal
                          << "; with res = width: " << worst_width_only
                          << "; with the other conservative_filter: " << worst_other
                          << "; MipModeOneLevel vs level m: " << one_level_worst
                          << " (vs m − 1: " << one_level_finer << ")");
                CHECK(worst <= kTol);
                CHECK(blended > lookups / 3);
                for (int m = 1; m < tex.chain.levels_count(); ++m) {
                    const MipLevel &a = tex.chain.levels[std::size_t(m - 1)],
                                   &b = tex.chain.levels[std::size_t(m)];
                    // Levels the rule can reach: min(w, h) drops there, and the coarsest.
                    if (std::min(b.width, b.height) < std::min(a.width, a.height) ||
                        m + 1 == tex.chain.levels_count())
                        CHECK(level_hits[std::size_t(m)] > 0);
                }
                CHECK(one_level_worst <= kTol);
                CHECK(worst_reciprocal > 1); // the blend is linear in width, not 2 − 1/r
                CHECK(worst_other > 1);      // conservative_filter: max vs min of the axes
                CHECK(one_level_finer > 1);  // OneLevel takes m, not m − 1
                if (w != h) CHECK(worst_width_only > 1); // res_m = min(w_m, h_m), not w_m
            }
        }
    }
}

// Non-power-of-two sizes: OpenImageIO (like Vulkan) maps s ∈ [0, 1] onto each level's own
// width, x = s·w_L − 0.5; texsim (SPEC §4.3) uses u·2^−L − 0.5 = s·w_0·2^−L − 0.5. They agree
// wherever w_L·2^L = w_0 (and likewise for h), and differ at levels where ⌊w/2⌋ dropped a
// texel. The test pins both facts: texsim's golden fed the level's own scale agrees with
// OpenImageIO at every level, and its own coordinates agree at the exact levels; the
// divergence at the others is reported as a warning (docs/oiio_crosscheck.md).
TEST_CASE("oiio: non-power-of-two 40x24, level by level (MipModeOneLevel)") {
    ScratchDir dir;
    Oiio oiio;
    const Texture tex = make_texture_file(dir, 40, 24, 4024);
    REQUIRE(tex.chain.levels_count() == 6); // 40×24 20×12 10×6 5×3 2×1 1×1
    const AddressSetup setup = setup_for(tex.chain, Wrap::Repeat);
    const TextureOpt opt = make_opt(Wrap::Repeat, TextureOpt::MipModeOneLevel);
    const auto st = coordinates(40, 24, 2440, 3000);
    const MipLevel& l0 = tex.chain.levels[0];
    for (int L = 0; L < tex.chain.levels_count(); ++L) {
        const MipLevel& l = tex.chain.levels[std::size_t(L)];
        CAPTURE(L);
        // A filter of 3/4 texel at level L (of its shorter side) makes OIIO choose level L.
        const float d = 0.75f / float(std::min(l.width, l.height));
        if (L > 0 && oiio_levels(tex.chain, d, 0, 0, d, true).coarse != L) continue;
        const float dd = L == 0 ? 0.0f : d;
        const bool exact = (l.width << L) == l0.width && (l.height << L) == l0.height;
        double own_scale = 0, spec_scale = 0;
        for (const auto& c : st) {
            const float s = c[0], t = c[1];
            const auto o = oiio.lookup(tex.file, opt, s, t, dd, 0, 0, dd);
            // u such that u·2^−L = s·w_L: the level's own scale. s·w is rounded to float as
            // OpenImageIO does (texel centres (i + 0.5)/40 are not exact floats).
            const double ul = std::ldexp(double(s * float(l.width)), L),
                         vl = std::ldexp(double(t * float(l.height)), L);
            own_scale =
                std::max(own_scale, max_abs_diff(o, texsim_bilinear(tex.chain, setup, ul, vl, L)));
            spec_scale = std::max(
                spec_scale,
                max_abs_diff(o, texsim_bilinear(tex.chain, setup, double(s * float(l0.width)),
                                                double(t * float(l0.height)), L)));
        }
        MESSAGE("40x24 level " << L << " (" << l.width << "x" << l.height
                               << "): max |OIIO − golden| " << own_scale << " at s·w_L; "
                               << spec_scale << " at u·2^−L");
        CHECK(own_scale <= kTol);
        if (exact)
            CHECK(spec_scale <= kTol);
        else
            WARN_MESSAGE(spec_scale <= kTol,
                         "texsim's u·2^−L differs from OpenImageIO's s·w_L at this level");
    }
}
