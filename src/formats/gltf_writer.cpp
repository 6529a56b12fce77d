// glTF 2.0 writer: nodes for joints (and `.split` helpers for joints that are not T·R·S), a skin, a
// mesh that shows the skeleton, and one animation per clip with every channel sampled per frame.
// The binary data is laid out first, then the JSON names it, then both are written in one pass.
// Each part has its file: gltf_write_nodes, gltf_write_skin, gltf_write_tracks, gltf_write_document.
#include <algorithm>

#include "formats/gltf_joint_space.hpp"
#include "formats/gltf_reduce_tracks.hpp"
#include "formats/gltf_write_document.hpp"
#include "formats/gltf_write_nodes.hpp"
#include "formats/gltf_write_skin.hpp"
#include "formats/gltf_write_tracks.hpp"
#include "posec/base/units.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/version.hpp"

namespace posec {

bool gltf_streamable(const Skeleton& skeleton) {
  return std::all_of(skeleton.joints().begin(), skeleton.joints().end(),
                     [&](const Joint& joint) { return trs_by_construction(skeleton, joint); });
}

void write_gltf(const std::string& path, const Skeleton& skeleton, std::span<const GltfClip> clips,
                const GltfWriteOptions& options) {
  using namespace gltf_write;
  const std::size_t n = skeleton.joints().size();
  if (n > 65535 && options.mesh != GltfMesh::None) {
    throw InputError(in_file(path, "a glTF skinned mesh addresses at most 65535 joints; this skeleton has " +
                                       std::to_string(n) + " (use " + option_ref("no_mesh") + ")"));
  }
  SceneTransform space;
  space.length = metres_per(skeleton.length_unit()) * options.scale;
  space.z_up = options.up == UpAxis::Z;
  const JointSpace joints(skeleton, space);
  const UndrivenTracks undriven = undriven_tracks(skeleton, options.keep_constant);
  const std::vector<double> bind_phi = bind_pose(path, skeleton, clips, options);
  const NodeTree tree = build_node_tree(path, joints, clips, bind_phi, options.split);

  // The binary data in the order of its accessors: skin, mesh, then each animation. Everything it
  // points into lives until the document is written.
  BinaryData data;
  SkinAndMesh skin;
  add_skin_and_mesh(path, skeleton, tree, options.mesh, space.length, data, skin);
  std::vector<ClipTracks> tracks(clips.size());
  ordered_json animations = ordered_json::array();
  const unsigned workers = track_workers(options.threads, n);
  for (std::size_t a = 0; a < clips.size(); ++a) {
    track_clip(clips[a], joints, tree, undriven, options, workers, tracks[a]);
    if (options.optimize) {
      const ReductionOptions reduction{*options.optimize, options.shell_radius.value_or(default_shell_radius(tree)),
                                       options.rotation_bits, options.meshopt, options.cubic, workers};
      const ReducedClip reduced = reduce_clip(tree, tracks[a], reduction);
      animations.push_back(animation_json(clips[a], tree, tracks[a], data, &reduced));
    } else {
      animations.push_back(animation_json(clips[a], tree, tracks[a], data));
    }
  }

  ordered_json doc;
  doc["asset"] = {{"generator", std::string("posec ") + kVersion}, {"version", "2.0"}};
  doc["scene"] = 0;
  add_scene_nodes(doc, tree, !skin.meshes.empty());
  doc["skins"] = skin_json(tree, skin);
  if (!skin.meshes.empty()) doc["meshes"] = std::move(skin.meshes);
  if (!animations.empty()) doc["animations"] = std::move(animations);
  write_document(path, std::move(doc), data, options);
}

}  // namespace posec
