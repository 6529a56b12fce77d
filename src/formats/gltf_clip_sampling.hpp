// The glTF reader's clip: the animation's channels sampled into frames of Φ. The frames are the
// keyframes when every channel shares the same evenly spaced ones, else the animation resampled
// (at 30 fps, at --resample's rate, or at the times diff asks for), within a bound on how many
// frames the file's keyframes can justify.
#pragma once

#include <string>
#include <vector>

#include "formats/gltf_animation_channels.hpp"
#include "formats/gltf_joint_chains.hpp"
#include "posec/formats/gltf.hpp"

namespace posec::gltf_read {

// Fills `clip` (its DoF count, rate and frames) for `skeleton`, whose animated DoF groups are
// `sources`. A warning says when the keyframes had to be resampled at 30 fps. Throws InputError
// for too many frames (at the animation's pointer) and for a zero rotation quaternion.
void sample_clip(const Skeleton& skeleton, const std::vector<DofSource>& sources, const AnimationChannels& channels,
                 const GltfReadOptions& options, const std::string& path, const Warnings& warnings, Clip& clip);

}  // namespace posec::gltf_read
