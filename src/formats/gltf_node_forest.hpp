// The glTF reader's node forest: each node's one parent (children checked: in range, not itself,
// one parent each, no cycle), the nodes in depth-first order, and which nodes become joints (the
// first skin's, the default scene's node forest, or the tree under --root).
#pragma once

#include <string>
#include <vector>

#include "formats/gltf_model.hpp"

namespace posec::gltf_read {

struct NodeForest {
  std::vector<int> parent;  // per node; -1 for a root
  std::vector<int> order;   // every node, depth first, a parent before its children
};

// Throws InputError at the child link at fault.
[[nodiscard]] NodeForest read_node_forest(const gltf_input::Model& model, const std::string& path);

// Per node, whether it is a joint: the tree under the node `root` names (the last node of that
// name, else an index as "3", "node3" or "/nodes/3"); when `root` is empty, the first skin's joints,
// or in a file without skins, every node of the default scene's forest (of the file, when it has no
// scene). Throws InputError when there is no such node.
[[nodiscard]] std::vector<bool> choose_joints(const gltf_input::Model& model, const NodeForest& forest,
                                              const std::string& root, const std::string& path);

}  // namespace posec::gltf_read
