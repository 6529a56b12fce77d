// The glTF reader's node forest (gltf_node_forest.hpp). No recursion: the depth of a node tree is
// the file's to choose.
#include "formats/gltf_node_forest.hpp"

#include <algorithm>
#include <charconv>
#include <string_view>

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

// The node `wanted` names: the last node of that name, else by index as "3", "node3" (the name posec
// gives a node without one) or the JSON pointer "/nodes/3".
std::size_t find_node(const gltf_input::Model& model, const std::string& wanted, const std::string& path) {
  const std::size_t node_count = model.nodes.size();
  for (std::size_t i = node_count; i-- > 0;) {
    if (model.nodes[i].name == wanted) return i;
  }
  std::string_view digits(wanted);
  if (digits.starts_with("/nodes/")) {
    digits.remove_prefix(7);
  } else if (digits.starts_with("node")) {
    digits.remove_prefix(4);
  }
  std::size_t index = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  const bool plain = !digits.empty() && (digits.size() == 1 || digits.front() != '0');
  if (error == std::errc() && end == digits.data() + digits.size() && plain && index < node_count) return index;
  fail(path, "no node named \"" + wanted + "\" (nor a node index, node<i> or /nodes/<i> below " +
                 std::to_string(node_count) + ")");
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
  // The trees under `tops`, in the forest's order (a parent before its children).
  const auto trees_under = [&](const std::vector<bool>& tops) {
    for (int n : forest.order) {
      const auto i = static_cast<std::size_t>(n);
      is_joint[i] = tops[i] || (forest.parent[i] >= 0 && is_joint[static_cast<std::size_t>(forest.parent[i])]);
    }
    return is_joint;
  };
  std::vector<bool> tops(node_count, false);
  if (!root.empty()) {
    tops[find_node(model, root, path)] = true;
    return trees_under(tops);
  }
  if (model.skins.empty()) {
    // Plain nodes: the default scene's node forest, every node a joint.
    if (model.scene < 0) return std::vector<bool>(node_count, true);
    if (model.scene_nodes.empty()) {
      fail_at(path, item("scenes", static_cast<std::size_t>(model.scene)),
              "the default scene " + std::to_string(model.scene) + " has no nodes: nothing to convert");
    }
    for (std::size_t k = 0; k < model.scene_nodes.size(); ++k) {
      const auto n = static_cast<std::size_t>(model.scene_nodes[k]);
      if (forest.parent[n] >= 0) {
        fail_at(path, item("scenes", static_cast<std::size_t>(model.scene)) + "/nodes/" + std::to_string(k),
                "node " + std::to_string(n) + " is not a root (it is a child of node " + std::to_string(forest.parent[n]) +
                    "); a scene lists root nodes");
      }
      tops[n] = true;
    }
    return trees_under(tops);
  }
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
