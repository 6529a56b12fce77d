// A skinned mesh as posec draws it: triangles whose vertices follow the skeleton's joints by linear
// blend skinning (skin.hpp). Its skin names its joints, so that it holds across the adapters that
// rename or drop joints; skin_joint_indices finds them in the skeleton a picture is drawn from.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"
#include "posec/model/skin.hpp"

namespace posec {

struct SkinnedMesh {
  std::vector<float> positions;          // x, y, z per vertex, at the bind pose
  std::vector<std::uint32_t> joints;     // `influences` per vertex: indices into joint_names
  std::vector<float> weights;            // as many, each vertex's summing to 1
  std::size_t influences = 4;
  std::vector<std::uint32_t> triangles;  // three vertex indices each, counter-clockwise seen from outside
  std::vector<std::string> joint_names;  // the skin's joints
  std::vector<Affine> inverse_bind;      // one per skin joint

  [[nodiscard]] std::size_t vertex_count() const { return positions.size() / 3; }
  [[nodiscard]] SkinnedVertices vertices() const { return {positions, joints, weights, influences}; }
};

// Every joint's box (JointSpec::box, in the joint's own frame) as 12 triangles bound wholly to that
// joint: corners given in the joint's frame, so that each inverse bind matrix is the identity.
// Box b (in joint order) is vertices 8·b + k, corner k taking x, y, z from bits 0, 1, 2 of k (set:
// the box's maximum). Empty when no joint has a box.
[[nodiscard]] SkinnedMesh joint_box_mesh(const Skeleton& skeleton);

// The skeleton's index of each of the mesh's skin joints. Throws InputError naming the first skin
// joint the skeleton does not have.
[[nodiscard]] std::vector<std::uint32_t> skin_joint_indices(const Skeleton& skeleton, const SkinnedMesh& mesh);

}  // namespace posec
