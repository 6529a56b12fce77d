// What a glTF file holds, as `posec info` lists it: its animations, skins and nodes.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace posec {

struct GltfAnimationFacts {
  std::size_t index = 0;
  std::string name;
  double duration = 0.0;  // seconds: the latest key time of its samplers (their inputs' max)
  std::size_t channels = 0;
};

struct GltfSkinFacts {
  std::size_t index = 0;
  std::string name;
  std::size_t joints = 0;
};

struct GltfFacts {
  std::vector<GltfAnimationFacts> animations;
  std::vector<GltfSkinFacts> skins;
  std::size_t nodes = 0;
};

// The facts of a GLB or .gltf read already (its JSON alone: no buffer is read). Throws InputError
// when the bytes are not glTF.
[[nodiscard]] GltfFacts read_gltf_facts(std::string_view bytes, const std::string& source);

}  // namespace posec
