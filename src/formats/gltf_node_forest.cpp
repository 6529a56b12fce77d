// The glTF reader's node forest (gltf_node_forest.hpp). No recursion: the depth of a node tree is
// the file's to choose.
#include "formats/gltf_node_forest.hpp"

#include <algorithm>

#include "formats/gltf_read_fault.hpp"

namespace posec::gltf_read {

namespace {

std::vector<int> parents(const gltf_input::Model& model, const std::string& path) {
  const std::size_t node_count = model.nodes.size();
  std::vector<int> parent(node_count, -1);
  for (std::size_t i = 0; i < node_count; ++i) {
    const auto& children = model.nodes[i].children;
    for (std::size_t k = 0; k < children.size(); ++k) {
      const int c = children[k];
      const std::string at = item("nodes", i) + "/children/" + std::to_string(k);
      if (c < 0 || static_cast<std::size_t>(c) >= node_count) {
        fail_at(path, at, "node " + std::to_string(i) + " has an invalid child " + std::to_string(c));
      }
      if (static_cast<std::size_t>(c) == i) fail_at(path, at, "node " + std::to_string(i) + " is its own child");
      if (parent[static_cast<std::size_t>(c)] != -1) {
        fail_at(path, at, "node " + std::to_string(c) + " is already a child of node " +
                              std::to_string(parent[static_cast<std::size_t>(c)]) + "; a node has one parent");
      }
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  }
  return parent;
}

// Every node left out of the depth-first order lies on a cycle or below one: names the child link
// that closes one.
[[noreturn]] void fail_on_cycle(const gltf_input::Model& model, const NodeForest& forest, const std::string& path) {
  const std::size_t node_count = model.nodes.size();
  std::vector<bool> reached(node_count, false);
  for (int n : forest.order) reached[static_cast<std::size_t>(n)] = true;
  std::size_t n = 0;
  while (reached[n]) ++n;
  std::vector<bool> seen(node_count, false);
  while (!seen[n]) {
    seen[n] = true;
    n = static_cast<std::size_t>(forest.parent[n]);
  }
  const std::size_t p = static_cast<std::size_t>(forest.parent[n]);
  const auto& children = model.nodes[p].children;
  const auto k = static_cast<std::size_t>(std::find(children.begin(), children.end(), static_cast<int>(n)) - children.begin());
  fail_at(path, item("nodes", p) + "/children/" + std::to_string(k),
          "the node hierarchy has a cycle: node " + std::to_string(n) + ", a child of node " + std::to_string(p) +
              ", is also its ancestor");
}

}  // namespace

NodeForest read_node_forest(const gltf_input::Model& model, const std::string& path) {
  NodeForest forest;
  forest.parent = parents(model, path);
  const std::size_t node_count = model.nodes.size();
  std::vector<int> stack;
  for (std::size_t i = node_count; i-- > 0;) {
    if (forest.parent[i] < 0) stack.push_back(static_cast<int>(i));
  }
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    forest.order.push_back(n);
    const auto& children = model.nodes[static_cast<std::size_t>(n)].children;
    for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
  }
  if (forest.order.size() != node_count) fail_on_cycle(model, forest, path);
  return forest;
}

std::vector<bool> choose_joints(const gltf_input::Model& model, const NodeForest& forest, const std::string& root,
                                const std::string& path) {
  const std::size_t node_count = model.nodes.size();
  std::vector<bool> is_joint(node_count, false);
  if (!root.empty()) {
    int root_node = -1;
    for (std::size_t i = 0; i < node_count; ++i) {
      if (model.nodes[i].name == root) root_node = static_cast<int>(i);
    }
    if (root_node < 0) fail(path, "no node named \"" + root + "\"");
    for (int n : forest.order) {
      for (int a = n; a >= 0; a = forest.parent[static_cast<std::size_t>(a)]) {
        if (a == root_node) {
          is_joint[static_cast<std::size_t>(n)] = true;
          break;
        }
      }
    }
    return is_joint;
  }
  if (model.skins.empty()) fail(path, "no skin to read; name the node tree to read with " + option_ref("root") + " NODE");
  const auto& joints = model.skins.front().joints;
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const int j = joints[k];
    if (j < 0 || static_cast<std::size_t>(j) >= node_count) {
      fail_at(path, "/skins/0/joints/" + std::to_string(k), "skin 0 names a missing node " + std::to_string(j));
    }
    is_joint[static_cast<std::size_t>(j)] = true;
  }
  return is_joint;
}

}  // namespace posec::gltf_read
