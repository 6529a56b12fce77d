// glTF reader: a skin's joints (or a node tree) become posec joints whose channels are the T·R·S of
// every node between a joint and its parent joint, and the chosen animation is sampled into a clip.
// Each step has its file: gltf_input (container, JSON, checks, buffers), gltf_node_forest,
// gltf_animation_channels, gltf_joint_chains, gltf_clip_sampling, gltf_skinned_mesh.
#include "formats/gltf_animation_channels.hpp"
#include "formats/gltf_clip_sampling.hpp"
#include "formats/gltf_input.hpp"
#include "formats/gltf_joint_chains.hpp"
#include "formats/gltf_node_forest.hpp"
#include "formats/gltf_read_fault.hpp"
#include "formats/gltf_skinned_mesh.hpp"
#include "posec/formats/gltf.hpp"

namespace posec {

namespace {

// The file's name up to its first dot: "walk.anim.glb" is "walk".
std::string skeleton_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = base.find('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

}  // namespace

GltfDocument read_gltf(std::string_view bytes, const std::string& path, const GltfReadOptions& options,
                       const Warnings& warnings) {
  using namespace gltf_read;
  // Container, JSON syntax and every value checked at its location, external buffers read safely.
  const gltf_input::Model model = gltf_input::load(bytes, path, options.read_mesh, warnings);
  GltfDocument document;
  document.external_files = model.external_files;
  const NodeForest forest = read_node_forest(model, path);
  const std::vector<bool> is_joint = choose_joints(model, forest, options.root, path);
  // The nodes whose transforms reach a joint: the joints and every node above one.
  std::vector<bool> above_a_joint = is_joint;
  for (auto n = forest.order.rbegin(); n != forest.order.rend(); ++n) {
    const int parent = forest.parent[static_cast<std::size_t>(*n)];
    if (above_a_joint[static_cast<std::size_t>(*n)] && parent >= 0) above_a_joint[static_cast<std::size_t>(parent)] = true;
  }
  const AnimationChannels channels =
      read_channels(model, choose_animation(model, options.animation, path), above_a_joint, path, warnings);
  const JointChains joints = build_joint_chains(model, forest, is_joint, channels, path);

  // Degrees for files written from it: its joints have no angle DoFs, nor constant rotations other
  // than quaternions.
  const auto problems = build_skeleton(
      {skeleton_name(path), LengthUnit::Metre, AngleUnit::Degree, joints.specs}, document.skeleton);
  if (!problems.empty()) {
    fail_at(path, item("nodes", joints.spec_node[problems.front().joint]),
            "joint \"" + joints.specs[problems.front().joint].name + "\": " + problems.front().message);
  }

  sample_clip(document.skeleton, joints.sources, channels, options, path, warnings, document.clip);
  if (options.read_mesh) document.mesh = read_skinned_meshes(model, joints, path, warnings);
  return document;
}

}  // namespace posec
