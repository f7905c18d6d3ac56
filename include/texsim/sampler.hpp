// How an object samples a texture (a Vulkan sampler, roughly): wrap modes, filter, LOD bias and
// clamps, border colour. What the LOD and address stages read of a binding.
#pragma once

#include <cstddef>

#include "texsim/texel.hpp"

namespace texsim {

enum class Wrap { Repeat, MirroredRepeat, ClampToEdge, ClampToBorder };
enum class Filter { Nearest, Bilinear, Trilinear };

// One binding's sampler state.
struct TextureBinding {
    std::size_t texture = 0; // index into Scene::textures
    Wrap wrap_s = Wrap::Repeat;
    Wrap wrap_t = Wrap::Repeat;
    Filter filter = Filter::Trilinear;
    double lod_bias = 0;  // levels, added to lambda
    double min_lod = -16; // clamps on lambda after the bias
    double max_lod = 15.99609375;
    Rgba8 border{0, 0, 0, 0}; // ClampToBorder colour
};

const char* to_string(Wrap w);
const char* to_string(Filter f);

} // namespace texsim
