// 2D chains (texsim/chain.hpp, docs/stage_chain.md): the offsets against a hand derivation in
// double, their saturation, the moved texture's address against the address unit at the moved
// coordinates, the chain leaving the perspective and LOD outputs alone, and the scene errors.
#include <doctest/doctest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "test_util.hpp"
#include "texsim/chain.hpp"
#include "texsim/scene.hpp"
#include "unit/pipeline.hpp"

using texsim::testing::expect_info_error;
using texsim::testing::read_all;
using texsim::testing::replaced_once;
using texsim::testing::source_path;

namespace {

// The offset of one link in raw TexCoord, derived apart from the code: (s − 128)·amount_raw
// is in 2^−24 texture units, ·size texels, to 8 fraction bits rounded half up (all products
// below 2^53, so the double arithmetic is exact).
std::int64_t expected_offset(int sample, std::int32_t amount_raw, int size) {
    return std::int64_t(std::floor(double(sample - 128) * amount_raw * size / 65536.0 + 0.5));
}

std::int64_t saturated(std::int64_t raw) {
    return std::clamp<std::int64_t>(raw, std::int64_t(texsim::TexCoord::raw_min),
                                    std::int64_t(texsim::TexCoord::raw_max));
}

// The regression scene's text, its image named by an absolute path (the copy is elsewhere).
std::string chain_scene() {
    return replaced_once(read_all(source_path("scenes/regress/plane_chain.json")),
                         "\"../heights.png\"", "\"" + source_path("scenes/heights.png") + "\"");
}

} // namespace

TEST_CASE("chain: u + du saturates to TexCoord, both ways") {
    using texsim::TexCoord;
    const auto raw = [](std::int64_t r) { return TexCoord::from_raw(r); };
    CHECK(texsim::offset_coord(raw(1000), raw(-24)).raw() == 976);
    CHECK(texsim::offset_coord(raw(std::int64_t(TexCoord::raw_max) - 10), raw(100)).raw() ==
          TexCoord::raw_max);
    CHECK(texsim::offset_coord(raw(std::int64_t(TexCoord::raw_min) + 10), raw(-100)).raw() ==
          TexCoord::raw_min);
    CHECK(texsim::offset_coord(raw(TexCoord::raw_max), raw(TexCoord::raw_min)).raw() == -1);
}

TEST_CASE("chain: the offsets of two links, per axis, in the moved texture's texels") {
    // amount 0.05 (raw round(0.05·2^17) = 6554) on u, −0.1 (−13107) on v, a 256 × 128 texture.
    const texsim::ChainLink links[2] = {{0, 0, 6554}, {1, 1, -13107}};
    for (int s : {0, 1, 127, 128, 129, 200, 255}) {
        const texsim::Rgba8 samples[2] = {{std::uint8_t(s), 9, 9, 9},
                                          {9, std::uint8_t(255 - s), 9, 9}};
        const texsim::ChainOffset o = texsim::chain_offset(links, samples, 2, 256, 128);
        INFO("sample " << s);
        CHECK(o.du.raw() == expected_offset(s, 6554, 256));
        CHECK(o.dv.raw() == expected_offset(255 - s, -13107, 128));
        // Two links on one axis add before the rounding.
        const texsim::ChainLink both[2] = {{0, 0, 6554}, {0, 1, -13107}};
        const texsim::ChainOffset b = texsim::chain_offset(both, samples, 2, 256, 128);
        const double units = double(s - 128) * 6554 + double(255 - s - 128) * -13107;
        CHECK(b.du.raw() == std::int64_t(std::floor(units * 256 / 65536.0 + 0.5)));
        CHECK(b.dv.raw() == 0);
    }
}

TEST_CASE(
    "chain: the moved texture is addressed at u + du, v + dv, its perspective and LOD unmoved") {
    const texsim::Scene chained =
        texsim::load_scene(source_path("scenes/regress/plane_chain.json"));
    texsim::Scene plain = chained;
    for (texsim::Object& o : plain.objects) o.texture_chain.clear();
    const texsim::Pipeline p(chained), q(plain);
    const texsim::PlaneSetup& plane = p.planes()[0];
    REQUIRE(plane.chain.size() == 2);
    const texsim::MipLevel& l0 = plane.texture->chain->levels[0];
    const texsim::AddressUnit address(chained.hardware);
    const int w = chained.camera.width, h = chained.camera.height;
    int textured = 0, moved = 0, surface = 0;
    // The ellipsoid's globe (256 × 256), its V moved by one link.
    const texsim::Object& ellipsoid = chained.objects[1];
    REQUIRE(ellipsoid.texture_chain.size() == 1);
    const texsim::AddressSetup globe =
        texsim::make_address_setup(p.textures()[ellipsoid.texture->texture], *ellipsoid.texture,
                                   texsim::Layout(chained.hardware.address_layout));
    for (int y = 0; y < h; ++y) {
        auto rows = p.start_row(0, y);
        auto plain_rows = q.start_row(0, y);
        for (int x = 0; x < w; ++x, p.step_row(rows), q.step_row(plain_rows)) {
            const texsim::PixelResult a = p.evaluate(x, y, rows);
            const texsim::PixelResult b = q.evaluate(x, y, plain_rows);
            if (!a.texture) continue;
            INFO("pixel " << x << ", " << y);
            if (a.freeform) {
                // A free form's link reads the same mapped (U, V); the mapping and the LOD are
                // those of the same object without the chain.
                ++surface;
                REQUIRE(a.chain_count == 1);
                REQUIRE(b.freeform);
                CHECK(a.freeform->map.u.raw() == b.freeform->map.u.raw());
                CHECK(a.freeform->map.v.raw() == b.freeform->map.v.raw());
                CHECK(a.texture->lod.lambda.raw() == b.texture->lod.lambda.raw());
                const std::int64_t dv =
                    expected_offset(a.chain[0].sample.tri.color[0],
                                    ellipsoid.texture_chain[0].link.amount_raw, 256);
                CHECK(a.offset.du.raw() == 0);
                CHECK(a.offset.dv.raw() == dv);
                CHECK(a.moved_u.raw() == texsim::mapped_to_texel(a.freeform->map.u, 256).raw());
                CHECK(a.moved_v.raw() ==
                      saturated(texsim::mapped_to_texel(a.freeform->map.v, 256).raw() + dv));
                const texsim::AddressOut at =
                    address.compute(globe, a.moved_u, a.moved_v, a.texture->lod);
                CHECK(at.fine.addr == a.texture->addr.fine.addr);
                CHECK(at.coarse.addr == a.texture->addr.coarse.addr);
                continue;
            }
            ++textured;
            REQUIRE(a.chain_count == 2);
            REQUIRE(b.texture);
            CHECK(b.chain_count == 0);
            CHECK(a.persp.u.raw() == b.persp.u.raw());
            CHECK(a.persp.v.raw() == b.persp.v.raw());
            CHECK(a.texture->lod.lambda.raw() == b.texture->lod.lambda.raw());
            const std::int64_t du =
                expected_offset(a.chain[0].sample.tri.color[0],
                                chained.objects[0].texture_chain[0].link.amount_raw, l0.width);
            const std::int64_t dv =
                expected_offset(a.chain[1].sample.tri.color[1],
                                chained.objects[0].texture_chain[1].link.amount_raw, l0.height);
            CHECK(a.offset.du.raw() == du);
            CHECK(a.offset.dv.raw() == dv);
            CHECK(a.moved_u.raw() == saturated(a.persp.u.raw() + du));
            CHECK(a.moved_v.raw() == saturated(a.persp.v.raw() + dv));
            const texsim::AddressOut at =
                address.compute(plane.texture->address, a.moved_u, a.moved_v, a.texture->lod);
            CHECK(at.fine.i == a.texture->addr.fine.i);
            CHECK(at.fine.j == a.texture->addr.fine.j);
            CHECK(at.fine.addr == a.texture->addr.fine.addr);
            CHECK(at.coarse.addr == a.texture->addr.coarse.addr);
            moved += du != 0 || dv != 0 ? 1 : 0;
        }
    }
    CHECK(textured > w * h / 3);
    CHECK(moved > textured / 2); // the links move most pixels
    CHECK(surface > 50);
}

TEST_CASE("chain: the scene's errors name the key and the value") {
    const std::string s = chain_scene();
    expect_info_error(replaced_once(s, "\"target\": \"offset_u\"", "\"target\": \"color\""),
                      {"objects[0].texture.modulate[0].target", "expected offset_u or offset_v"});
    expect_info_error(replaced_once(s, "\"target\": \"offset_u\"", "\"target\": \"offset_w\""),
                      {"objects[0].texture.modulate[0].target", "offset_w"});
    expect_info_error(replaced_once(s, "\"ref\": \"waves\"", "\"ref\": \"nowhere\""),
                      {"objects[0].texture.modulate[0].texture.ref", "nowhere"});
    expect_info_error(replaced_once(s, "\"channel\": \"r\"", "\"channel\": \"x\""),
                      {"objects[0].texture.modulate[0].channel", "\"x\""});
    expect_info_error(replaced_once(s, "\"amount\": 0.05", "\"amount\": 1.5"),
                      {"objects[0].texture.modulate[0].amount", "1.5"});
    // More links than the hardware has.
    const std::string link = "{ \"target\": \"offset_u\", \"texture\": { \"ref\": \"bands\" } }";
    expect_info_error(replaced_once(s, "\"modulate\": [", "\"modulate\": [" + link + ", "),
                      {"objects[0].texture.modulate", "1 to 2 elements"});
    // A link's texture has no chain of its own.
    expect_info_error(
        replaced_once(s, "\"ref\": \"bands\"", "\"ref\": \"bands\", \"modulate\": [" + link + "]"),
        {"objects[0].texture.modulate[1].texture.modulate", "one link deep"});
}

TEST_CASE("chain: a 3D link is refused, naming the key") {
    const nlohmann::json base =
        nlohmann::json::parse(read_all(source_path("scenes/regress/two_ellipsoids.json")));
    const nlohmann::json link = {{"target", "offset_u"}, {"texture", {{"ref", "floor"}}}};
    {
        nlohmann::json s = base; // objects[2] is the floor plane
        s["textures"]["cells"] = {{"type", "volume_checker"}, {"size", {4, 4, 4}}};
        nlohmann::json l = link;
        l["texture"]["ref"] = "cells";
        s["objects"][2]["texture"]["modulate"] = nlohmann::json::array({l});
        expect_info_error(s.dump(), {"objects[2].texture.modulate[0].texture.ref", "a 3D texture"});
    }
}
