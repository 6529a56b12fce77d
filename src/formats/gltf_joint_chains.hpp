// The glTF reader's joints: each joint node becomes a posec joint whose channels are the T·R·S of
// every node from below its parent joint down to itself (the chain), constants where a node is not
// animated, DoFs where a channel animates it, and a static matrix split exactly into constants.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "formats/gltf_animation_channels.hpp"
#include "formats/gltf_model.hpp"
#include "formats/gltf_node_forest.hpp"
#include "posec/model/skeleton.hpp"

namespace posec::gltf_read {

// An animated DoF group: the node's translation (3 DoFs), rotation (4) or scale (3) from Φ[first_dof].
struct DofSource {
  int node;
  const char* path;  // "translation", "rotation", "scale"
  std::size_t first_dof;
};

struct JointChains {
  std::vector<JointSpec> specs;      // in the forest's depth-first order
  std::vector<std::size_t> spec_node;  // the node of each spec
  std::vector<DofSource> sources;    // in Φ order
};

// The joints of the nodes `is_joint` marks. Joint names are the node names ("nodeN" when empty),
// made unique with "_2", "_3", …; a chain node's DoFs are prefixed with its name and ':'. Throws
// InputError for an animated node that has a matrix, and when there is no joint.
[[nodiscard]] JointChains build_joint_chains(const gltf_input::Model& model, const NodeForest& forest,
                                             const std::vector<bool>& is_joint, const AnimationChannels& channels,
                                             const std::string& path);

}  // namespace posec::gltf_read
