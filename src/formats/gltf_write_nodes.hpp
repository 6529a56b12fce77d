// The glTF writer's node tree: one node per joint, and before it a `.split` helper node for a joint
// whose local matrix is not T·R·S at some frame (the two nodes together hold it exactly); each
// node's rest T·R·S from the bind pose; the "scenes" and "nodes" of the document.
#pragma once

#include <cstddef>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "formats/gltf_joint_space.hpp"
#include "formats/gltf_write_document.hpp"
#include "posec/formats/gltf.hpp"

namespace posec::gltf_write {

struct NodeTree {
  std::vector<bool> split;      // per joint: it has a `.split` helper node
  std::vector<int> joint_node;  // per joint: its own node
  std::vector<int> outer_node;  // per joint: the helper, or its own node
  std::vector<std::string> names;  // per node
  std::vector<int> parent;         // per node; -1 for a scene root
  int common_root = -1;            // the `posec.root` node over several root joints, or -1
  std::set<std::string> taken;     // joint and helper names, for the names posec makes up
  // The bind pose.
  std::vector<Trs> rest;          // per node
  std::vector<Split> rest_split;  // per joint with a helper: its bind matrix split over the two nodes
  std::vector<Affine> bind_world; // per joint, in glTF space

  [[nodiscard]] std::size_t size() const { return names.size(); }
};

// `wanted`, or it with the first number from 2 on that makes it a name not in `taken`.
[[nodiscard]] std::string unique_name(const std::string& wanted, const std::set<std::string>& taken);

// The bind pose Φ: the rest pose, or frame --bind-frame of the first clip. Throws InputError.
[[nodiscard]] std::vector<double> bind_pose(const std::string& path, const Skeleton& skeleton,
                                            std::span<const GltfClip> clips, const GltfWriteOptions& options);

// The nodes for `joints` (the helpers found from the bind pose and every frame of every clip), with
// their rest T·R·S and the bind pose's world matrices. Throws InputError for a joint that needs a
// helper when --no-split forbids them, or when its clip is a feed.
[[nodiscard]] NodeTree build_node_tree(const std::string& path, const JointSpace& joints,
                                       std::span<const GltfClip> clips, std::span<const double> bind_phi,
                                       bool allow_split);

// Adds "scenes" and "nodes" to `doc`, and after the joints' nodes a node for the mesh when there is one.
void add_scene_nodes(ordered_json& doc, const NodeTree& tree, bool with_mesh);

}  // namespace posec::gltf_write
