// The glTF reader's animation: the one --animation picks, and its translation, rotation and scale
// channels read into samplers that evaluate at any time (LINEAR, STEP, CUBICSPLINE; rotations
// slerped and kept unit).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "formats/gltf_model.hpp"
#include "posec/base/error.hpp"

namespace posec::gltf_read {

// One animation sampler, read and ready to evaluate at any time.
struct Sampler {
  std::vector<double> times;
  std::vector<double> values;  // keys × width (× 3 for CUBICSPLINE: in-tangent, value, out-tangent)
  int width = 0;
  std::string interpolation = "LINEAR";
  bool rotation = false;
  std::string pointer;          // of the sampler
  std::string channel_pointer;  // of the channel that uses it

  // The value at time t (held before the first key and after the last) into out[0 … width).
  void sample(double t, double* out) const;
};

// The channels of the animation read: (node, "translation" | "rotation" | "scale") → sampler.
struct AnimationChannels {
  std::map<std::pair<int, std::string>, Sampler> samplers;
  std::string pointer;  // of the animation; empty when there is none
};

// The animation `wanted` names (a name, or an index), the first when `wanted` is empty, or nothing
// when the file has none. Throws InputError for a name two animations share or none has (listing
// what the file holds), and for a wanted animation in a file without any.
[[nodiscard]] const gltf_input::Animation* choose_animation(const gltf_input::Model& model, const std::string& wanted,
                                                            const std::string& path);

// The T, R and S channels of `animation` (none when null) that target a node `read_node` marks
// (the others move no joint and are not read), their keyframes checked: input and output of
// matching length, times not decreasing (a repeated time is a jump there, with a warning). Throws
// InputError.
[[nodiscard]] AnimationChannels read_channels(const gltf_input::Model& model, const gltf_input::Animation* animation,
                                              const std::vector<bool>& read_node, const std::string& path,
                                              const Warnings& warnings);

}  // namespace posec::gltf_read
