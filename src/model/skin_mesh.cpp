// Skinned meshes (skin_mesh.hpp).
#include "posec/model/skin_mesh.hpp"

#include "posec/base/error.hpp"

namespace posec {

SkinnedMesh joint_box_mesh(const Skeleton& skeleton) {
  // Corner k of a box has x from bit 0, y from bit 1, z from bit 2 (set: the maximum); two
  // triangles per face, wound outward.
  static constexpr std::uint32_t kFaces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                                  {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  SkinnedMesh mesh;
  for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
    const auto& box = skeleton.spec(j).box;
    if (!box) continue;
    const auto skin_joint = static_cast<std::uint32_t>(mesh.joint_names.size());
    mesh.joint_names.push_back(skeleton.joints()[j].name);
    mesh.inverse_bind.emplace_back();
    const auto base = static_cast<std::uint32_t>(mesh.vertex_count());
    for (int corner = 0; corner < 8; ++corner) {
      mesh.positions.push_back(static_cast<float>((corner & 1) != 0 ? box->max.x : box->min.x));
      mesh.positions.push_back(static_cast<float>((corner & 2) != 0 ? box->max.y : box->min.y));
      mesh.positions.push_back(static_cast<float>((corner & 4) != 0 ? box->max.z : box->min.z));
      mesh.joints.insert(mesh.joints.end(), {skin_joint, 0, 0, 0});
      mesh.weights.insert(mesh.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    for (const auto& face : kFaces) {
      mesh.triangles.insert(mesh.triangles.end(), {base + face[0], base + face[1], base + face[2]});
    }
  }
  return mesh;
}

std::vector<std::uint32_t> skin_joint_indices(const Skeleton& skeleton, const SkinnedMesh& mesh) {
  std::vector<std::uint32_t> indices;
  indices.reserve(mesh.joint_names.size());
  for (const std::string& name : mesh.joint_names) {
    const auto j = skeleton.find_joint(name);
    if (!j) throw InputError(in_options("the mesh's skin joint \"" + name + "\" is not a joint of the skeleton drawn"));
    indices.push_back(static_cast<std::uint32_t>(*j));
  }
  return indices;
}

}  // namespace posec
