// The glTF writer's node tree (gltf_write_nodes.hpp): which joints need a `.split` helper, the nodes
// in joint order (a helper just before its joint), their rest T·R·S, and their JSON.
#include "formats/gltf_write_nodes.hpp"

#include "posec/base/error.hpp"
#include "posec/base/number_format.hpp"

namespace posec::gltf_write {

namespace {

// Which joints need a helper node: those whose local matrix is not T·R·S at some frame.
std::vector<bool> find_split_joints(const std::string& path, const JointSpace& joints, std::span<const GltfClip> clips,
                                    std::span<const double> bind_phi, bool allow_split) {
  const Skeleton& skeleton = joints.skeleton;
  const std::size_t n = skeleton.joints().size();
  std::vector<bool> split(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    if (joints.direct[j]) continue;
    auto check = [&](std::span<const double> phi, const std::string& where) {
      const Affine m = joints.local(j, phi);
      const double residual = trs_residual(m);
      if (residual <= 1e-9 && decompose_trs(m)) return;
      if (!allow_split) {
        throw InputError(in_file(path, "joint \"" + skeleton.joints()[j].name + "\" is not translation·rotation·scale at " +
                                           where + " (columns off orthogonal by " + format_number(residual, 3) +
                                           "); without " + option_ref("no_split") + " posec writes it exactly over two nodes"));
      }
      split[j] = true;
    };
    check(bind_phi, "the bind pose");
    for (const GltfClip& c : clips) {
      if (c.clip == nullptr) {
        throw InputError(in_file(path, "joint \"" + skeleton.joints()[j].name +
                                           "\" is not T·R·S by construction, so its clip cannot be streamed"));
      }
      for (std::size_t f = 0; f < c.clip->frame_count() && !split[j]; ++f) {
        check(c.clip->frame(f), "frame " + std::to_string(f) + " of " + c.name);
      }
    }
  }
  return split;
}

// Nodes: per joint, an optional `.split` helper and the joint's own node.
void add_nodes(const Skeleton& skeleton, NodeTree& tree) {
  const std::size_t n = skeleton.joints().size();
  for (const Joint& joint : skeleton.joints()) tree.taken.insert(joint.name);
  tree.joint_node.resize(n);
  tree.outer_node.resize(n);
  std::size_t roots = 0;
  for (std::size_t j = 0; j < n; ++j) roots += skeleton.joints()[j].parent < 0 ? 1 : 0;
  if (roots > 1) {
    // glTF wants every joint of a skin under one common root.
    tree.common_root = 0;
    tree.names.push_back(unique_name("posec.root", tree.taken));
    tree.parent.push_back(-1);
  }
  for (std::size_t j = 0; j < n; ++j) {
    const auto parent = skeleton.joints()[j].parent;
    const int parent_node = parent < 0 ? tree.common_root : tree.joint_node[static_cast<std::size_t>(parent)];
    if (tree.split[j]) {
      tree.outer_node[j] = static_cast<int>(tree.names.size());
      tree.names.push_back(unique_name(skeleton.joints()[j].name + ".split", tree.taken));
      tree.taken.insert(tree.names.back());
      tree.parent.push_back(parent_node);
      tree.joint_node[j] = static_cast<int>(tree.names.size());
      tree.names.push_back(skeleton.joints()[j].name);
      tree.parent.push_back(tree.outer_node[j]);
    } else {
      tree.outer_node[j] = tree.joint_node[j] = static_cast<int>(tree.names.size());
      tree.names.push_back(skeleton.joints()[j].name);
      tree.parent.push_back(parent_node);
    }
  }
}

// Rest TRS of every node, from the bind pose, and the bind pose's world matrices in glTF space,
// from the same local matrices as the nodes.
void set_bind_pose(const JointSpace& joints, std::span<const double> bind_phi, NodeTree& tree) {
  const std::size_t n = joints.skeleton.joints().size();
  tree.rest.assign(tree.size(), Trs{});
  tree.rest_split.assign(n, Split{});
  for (std::size_t j = 0; j < n; ++j) {
    if (tree.split[j]) {
      tree.rest_split[j] = split_matrix(joints.local(j, bind_phi), nullptr);
      tree.rest[static_cast<std::size_t>(tree.outer_node[j])] = tree.rest_split[j].outer;
      tree.rest[static_cast<std::size_t>(tree.joint_node[j])].rotation = tree.rest_split[j].inner;
    } else {
      tree.rest[static_cast<std::size_t>(tree.joint_node[j])] = joints.local_trs(j, bind_phi);
    }
  }
  tree.bind_world.assign(n, Affine{});
  for (std::size_t j = 0; j < n; ++j) {
    const Affine l = joints.local(j, bind_phi);
    const auto parent = joints.skeleton.joints()[j].parent;
    tree.bind_world[j] = parent < 0 ? l : tree.bind_world[static_cast<std::size_t>(parent)] * l;
  }
}

}  // namespace

std::string unique_name(const std::string& wanted, const std::set<std::string>& taken) {
  std::string name = wanted;
  for (int n = 2; taken.contains(name); ++n) name = wanted + std::to_string(n);
  return name;
}

std::vector<double> bind_pose(const std::string& path, const Skeleton& skeleton, std::span<const GltfClip> clips,
                              const GltfWriteOptions& options) {
  std::vector<double> bind_phi = skeleton.rest_pose();
  if (!options.bind_frame) return bind_phi;
  if (!clips.empty() && clips.front().clip == nullptr) {
    throw InputError(in_file(path, option_ref("bind_frame") + " needs the whole clip; this one is streamed"));
  }
  if (clips.empty() || *options.bind_frame >= clips.front().clip->frame_count()) {
    const std::size_t frames = clips.empty() ? 0 : clips.front().clip->frame_count();
    throw InputError(in_file(path, option_ref("bind_frame") + " " + std::to_string(*options.bind_frame) +
                                       " is past the first clip's last frame (it has " + std::to_string(frames) +
                                       " frame" + (frames == 1 ? "" : "s") + ", 0 to " +
                                       std::to_string(frames == 0 ? 0 : frames - 1) + ")"));
  }
  const auto frame = clips.front().clip->frame(*options.bind_frame);
  bind_phi.assign(frame.begin(), frame.end());
  return bind_phi;
}

NodeTree build_node_tree(const std::string& path, const JointSpace& joints, std::span<const GltfClip> clips,
                         std::span<const double> bind_phi, bool allow_split) {
  NodeTree tree;
  tree.split = find_split_joints(path, joints, clips, bind_phi, allow_split);
  add_nodes(joints.skeleton, tree);
  set_bind_pose(joints, bind_phi, tree);
  return tree;
}

void add_scene_nodes(ordered_json& doc, const NodeTree& tree, bool with_mesh) {
  const std::size_t node_count = tree.size();
  ordered_json scene_nodes = ordered_json::array();
  std::vector<std::vector<int>> children(node_count);
  for (std::size_t i = 0; i < node_count; ++i) {
    if (tree.parent[i] < 0) {
      scene_nodes.push_back(i);
    } else {
      children[static_cast<std::size_t>(tree.parent[i])].push_back(static_cast<int>(i));
    }
  }
  ordered_json nodes = ordered_json::array();
  for (std::size_t i = 0; i < node_count; ++i) {
    ordered_json node;
    node["name"] = tree.names[i];
    if (!children[i].empty()) node["children"] = children[i];
    const Trs& r = tree.rest[i];
    if (r.translation != Vec3{0, 0, 0}) node["translation"] = r.translation;
    if (r.rotation != Quat{0, 0, 0, 1}) node["rotation"] = r.rotation;
    if (r.scale != Vec3{1, 1, 1}) node["scale"] = r.scale;
    nodes.push_back(std::move(node));
  }
  if (with_mesh) {
    scene_nodes.push_back(node_count);
    nodes.push_back({{"name", unique_name("posec.mesh", tree.taken)}, {"mesh", 0}, {"skin", 0}});
  }
  doc["scenes"] = ordered_json::array({{{"nodes", scene_nodes}}});
  doc["nodes"] = std::move(nodes);
}

}  // namespace posec::gltf_write
