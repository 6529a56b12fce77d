// The glTF writer's skin and the mesh that shows the skeleton: inverse bind matrices from the bind
// pose, and --mesh bones (a thin double pyramid per bone) or boxes (each joint's box), each vertex
// weighted to one joint.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/gltf_write_document.hpp"
#include "formats/gltf_write_nodes.hpp"

namespace posec::gltf_write {

// A mesh's vertices (one joint influence each) and triangles, as written.
struct MeshData {
  std::vector<float> positions;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  std::vector<std::uint32_t> indices;

  void vertex(const Vec3& p, std::uint16_t joint) {
    push_pos(p);
    // One influence; unused ones are joint 0 with weight 0, as glTF asks.
    joints.insert(joints.end(), {joint, 0, 0, 0});
    weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
  }
  void push_pos(const Vec3& p) {
    for (double v : p) positions.push_back(static_cast<float>(v));
  }
  [[nodiscard]] std::uint32_t count() const { return static_cast<std::uint32_t>(positions.size() / 3); }
};

// The skin's and the mesh's data, kept alive until the document is written.
struct SkinAndMesh {
  std::vector<float> inverse_bind;  // joints × 16, column-major
  int inverse_bind_accessor = -1;
  MeshData mesh;
  ordered_json meshes = ordered_json::array();  // the document's "meshes": empty without a mesh
};

// Adds the inverse bind matrices' accessor, then the mesh's, to `data`. Throws InputError for a
// joint whose bind matrix is singular.
void add_skin_and_mesh(const std::string& path, const Skeleton& skeleton, const NodeTree& tree, GltfMesh kind,
                       double length, BinaryData& data, SkinAndMesh& out);

// The document's "skins": one skin of every joint's node.
[[nodiscard]] ordered_json skin_json(const NodeTree& tree, const SkinAndMesh& skin);

}  // namespace posec::gltf_write
