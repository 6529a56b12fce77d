// The glTF writer's skin and mesh (gltf_write_skin.hpp): the inverse bind matrices, and a mesh
// that shows the skeleton (a thin double pyramid per bone, or each joint's box), skinned to it.
#include "formats/gltf_write_skin.hpp"

#include <cmath>
#include <cstdint>

#include "posec/base/error.hpp"
#include "posec/model/skin_mesh.hpp"

namespace posec::gltf_write {

namespace {

Affine inverse(const Affine& m, bool& ok) {
  const double a[9] = {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
  const double det = a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
                     a[2] * (a[3] * a[7] - a[4] * a[6]);
  ok = std::abs(det) > 1e-300;
  Affine r;
  if (!ok) return r;
  const double inv[9] = {(a[4] * a[8] - a[5] * a[7]) / det, (a[2] * a[7] - a[1] * a[8]) / det,
                         (a[1] * a[5] - a[2] * a[4]) / det, (a[5] * a[6] - a[3] * a[8]) / det,
                         (a[0] * a[8] - a[2] * a[6]) / det, (a[2] * a[3] - a[0] * a[5]) / det,
                         (a[3] * a[7] - a[4] * a[6]) / det, (a[1] * a[6] - a[0] * a[7]) / det,
                         (a[0] * a[4] - a[1] * a[3]) / det};
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) r(row, c) = inv[row * 3 + c];
    r(row, 3) = -(inv[row * 3] * m(0, 3) + inv[row * 3 + 1] * m(1, 3) + inv[row * 3 + 2] * m(2, 3));
  }
  return r;
}

// A thin double pyramid from each joint to each child, weighted to the parent.
void bone_mesh(const Skeleton& skeleton, const std::vector<Affine>& world, MeshData& mesh) {
  const std::size_t n = skeleton.joints().size();
  for (std::size_t j = 0; j < n; ++j) {
    const auto parent = skeleton.joints()[j].parent;
    if (parent < 0) continue;
    const Affine& pw = world[static_cast<std::size_t>(parent)];
    const Vec3 a = {pw(0, 3), pw(1, 3), pw(2, 3)};
    const Vec3 b = {world[j](0, 3), world[j](1, 3), world[j](2, 3)};
    const Vec3 d = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(length > 1e-9)) continue;
    const Vec3 dir = {d[0] / length, d[1] / length, d[2] / length};
    const Vec3 helper = std::abs(dir[1]) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
    Vec3 u = {dir[1] * helper[2] - dir[2] * helper[1], dir[2] * helper[0] - dir[0] * helper[2],
              dir[0] * helper[1] - dir[1] * helper[0]};
    const double un = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    u = {u[0] / un, u[1] / un, u[2] / un};
    const Vec3 v = {dir[1] * u[2] - dir[2] * u[1], dir[2] * u[0] - dir[0] * u[2], dir[0] * u[1] - dir[1] * u[0]};
    const double w = 0.08 * length;
    const std::uint32_t base = mesh.count();
    const auto joint = static_cast<std::uint16_t>(parent);
    mesh.vertex(a, joint);
    mesh.vertex(b, joint);
    const double ring[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    for (const auto& r : ring) {
      const Vec3 p = {a[0] + 0.2 * d[0] + w * (r[0] * u[0] + r[1] * v[0]),
                      a[1] + 0.2 * d[1] + w * (r[0] * u[1] + r[1] * v[1]),
                      a[2] + 0.2 * d[2] + w * (r[0] * u[2] + r[1] * v[2])};
      mesh.vertex(p, joint);
    }
    for (std::uint32_t k = 0; k < 4; ++k) {
      const std::uint32_t r0 = base + 2 + k;
      const std::uint32_t r1 = base + 2 + (k + 1) % 4;
      mesh.indices.insert(mesh.indices.end(), {base, r1, r0, base + 1, r0, r1});
    }
  }
}

// Each joint's "box" (in its own frame), weighted to the joint, placed at the bind pose. The
// corners come from the boxes' doubles, not the shared mesh's floats, so that they are placed
// before they are rounded.
void box_mesh(const Skeleton& skeleton, const std::vector<Affine>& world, double length, MeshData& mesh) {
  const SkinnedMesh boxes = joint_box_mesh(skeleton);
  const std::vector<std::uint32_t> joint_of = skin_joint_indices(skeleton, boxes);
  const std::uint32_t base = mesh.count();
  for (std::size_t v = 0; v < boxes.vertex_count(); ++v) {
    const std::uint32_t j = joint_of[boxes.joints[v * boxes.influences]];
    const Box& box = *skeleton.spec(j).box;
    const std::size_t corner = v % 8;
    const glm::dvec3 local((corner & 1) != 0 ? box.max.x : box.min.x, (corner & 2) != 0 ? box.max.y : box.min.y,
                           (corner & 4) != 0 ? box.max.z : box.min.z);
    const glm::dvec3 p = transform_point(world[j], local * length);
    mesh.vertex({p.x, p.y, p.z}, static_cast<std::uint16_t>(j));
  }
  for (const std::uint32_t index : boxes.triangles) mesh.indices.push_back(base + index);
}

// Skin: inverse bind matrices, column-major.
std::vector<float> inverse_bind_matrices(const std::string& path, const Skeleton& skeleton,
                                         const std::vector<Affine>& bind_world) {
  const std::size_t n = skeleton.joints().size();
  std::vector<float> ibm(n * 16);
  for (std::size_t j = 0; j < n; ++j) {
    bool ok = false;
    const Affine inv = inverse(bind_world[j], ok);
    if (!ok) {
      throw InputError(in_file(path, "joint \"" + skeleton.joints()[j].name +
                                         "\" has a singular bind matrix (a zero scale at the bind pose)"));
    }
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) {
        ibm[j * 16 + static_cast<std::size_t>(c) * 4 + static_cast<std::size_t>(r)] =
            r == 3 ? (c == 3 ? 1.0f : 0.0f) : static_cast<float>(inv(r, c));
      }
    }
  }
  return ibm;
}

// The mesh's accessors and its JSON (none when the mesh has no triangles).
ordered_json mesh_json(const Skeleton& skeleton, const MeshData& mesh, BinaryData& data) {
  ordered_json meshes = ordered_json::array();
  if (mesh.indices.empty()) return meshes;
  std::vector<float> lo(3, INFINITY), hi(3, -INFINITY);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], mesh.positions[i]);
    hi[i % 3] = std::max(hi[i % 3], mesh.positions[i]);
  }
  const std::size_t vertices = mesh.count();
  const int position = data.add_accessor(mesh.positions.data(), mesh.positions.size() * 4, kArrayBuffer, kFloat,
                                         vertices, "VEC3", &lo, &hi);
  const int joints = data.add_accessor(mesh.joints.data(), mesh.joints.size() * 2, kArrayBuffer, kUnsignedShort,
                                       vertices, "VEC4");
  const int weights =
      data.add_accessor(mesh.weights.data(), mesh.weights.size() * 4, kArrayBuffer, kFloat, vertices, "VEC4");
  const int indices = data.add_accessor(mesh.indices.data(), mesh.indices.size() * 4, kElementArrayBuffer,
                                        kUnsignedInt, mesh.indices.size(), "SCALAR");
  meshes.push_back({{"name", skeleton.joints().empty() ? "skeleton" : skeleton.name().empty() ? "skeleton" : skeleton.name()},
                    {"primitives", ordered_json::array({{{"attributes", {{"POSITION", position}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}},
                                                        {"indices", indices},
                                                        {"mode", 4}}})}});
  return meshes;
}

}  // namespace

void add_skin_and_mesh(const std::string& path, const Skeleton& skeleton, const NodeTree& tree, GltfMesh kind,
                       double length, BinaryData& data, SkinAndMesh& out) {
  out.inverse_bind = inverse_bind_matrices(path, skeleton, tree.bind_world);
  out.inverse_bind_accessor = data.add_accessor(out.inverse_bind.data(), out.inverse_bind.size() * 4, 0, kFloat,
                                                skeleton.joints().size(), "MAT4");
  if (kind == GltfMesh::Bones) bone_mesh(skeleton, tree.bind_world, out.mesh);
  if (kind == GltfMesh::Boxes) box_mesh(skeleton, tree.bind_world, length, out.mesh);
  out.meshes = mesh_json(skeleton, out.mesh, data);
}

ordered_json skin_json(const NodeTree& tree, const SkinAndMesh& skin) {
  ordered_json skin_joints = ordered_json::array();
  for (const int node : tree.joint_node) skin_joints.push_back(node);
  return ordered_json::array({{{"inverseBindMatrices", skin.inverse_bind_accessor}, {"joints", skin_joints}}});
}

}  // namespace posec::gltf_write
