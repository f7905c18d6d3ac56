// The strict loader's part for the volume features (include/texsim/scene_volume.hpp,
// docs/scenes.md): called by load_scene (src/core/scene.cpp) at three points.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/strict_json.hpp"
#include "texsim/scene_volume.hpp"

namespace texsim {

// A path given in a scene file: relative paths are relative to the scene's folder (scene.cpp).
std::string resolve(const std::string& scene_file, const std::string& rel);

// textures.NAME whose `type` is a 3D texture kind (phantom, volume_checker, volume_noise,
// volume_file).
bool is_volume_texture(const JsonNode& texture);
// Appends textures.NAME (a 3D texture) to s.textures.
void parse_volume_texture(const std::string& name, const JsonNode& texture, VolumeSceneDesc& s);
// The top-level keys `transfer_functions` and `lights` (call after the textures).
void parse_volume_scene_keys(JsonObject& top, VolumeSceneDesc& s);
const std::vector<const char*>& volume_scene_keys(); // those keys, for the known-key list
// An object's keys parse_object_shading reads: `material`, `modulate`, `volume`.
const std::vector<const char*>& object_shading_keys();
// An object's `material`, `modulate` and `volume` keys. `free_form`: the object has an object
// space (these need one); `box`: it is a Box (a ray-marched volume needs its closed faces);
// `textures2d`: the 2D texture names (for a clear message when one is referenced here).
ObjectShading parse_object_shading(JsonObject& object, bool free_form, bool box,
                                   const VolumeSceneDesc& s,
                                   const std::map<std::string, std::size_t>& textures2d);

} // namespace texsim
