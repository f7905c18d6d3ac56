// OpenImageIO's TextureSystem on the lookups a scene's pipeline makes, for `texsim bench`: every
// texture lookup of the frame as (s, t) and screen derivatives from the exact plane, against a
// tiled, MIP-mapped TIFF holding texsim's own mip chain (the texels texsim filters; written the
// way tests/test_oiio_crosscheck.cpp does), looked up through a TextureHandle and a per-thread
// info with the binding's wrap and filter (trilinear: InterpBilinear + MipModeTrilinear).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "texsim/texture.hpp"

#include "unit/pipeline.hpp"

namespace texsim::bench {

class OiioLookups {
public:
    // Writes the textures under a fresh temporary folder (removed by the destructor) and
    // collects every lookup of p's frame in scanline order.
    explicit OiioLookups(const Pipeline& p);
    ~OiioLookups();
    OiioLookups(const OiioLookups&) = delete;
    OiioLookups& operator=(const OiioLookups&) = delete;

    std::size_t size() const;
    // Runs every lookup once on the calling thread; returns a checksum of the results.
    double run_once() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Every level of `chain` into one tiled UINT8 TIFF (16×16 tiles, textureformat "Plain
// Texture"). OpenImageIO 2.4's TIFF writer does not advertise "mipmap", so, like maketx, each
// level is an appended subimage, which the TIFF reader presents as MIP levels of subimage 0
// (tests/test_oiio_crosscheck.cpp checks that OpenImageIO reads exactly these bytes).
// std::runtime_error on a failure.
void write_mip_tiff(const std::string& path, const MipChain& chain);

} // namespace texsim::bench
