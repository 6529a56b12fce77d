// The glTF reader's skinned meshes: the triangles of every node that has a mesh and a skin, bound
// to the joints read, for pictures. Other nodes' meshes (not skinned) are not read.
#pragma once

#include <optional>
#include <string>

#include "formats/gltf_joint_chains.hpp"
#include "formats/gltf_model.hpp"
#include "posec/base/error.hpp"
#include "posec/model/skin_mesh.hpp"

namespace posec::gltf_read {

// The skinned meshes as one: their skins' joints named after the joints read, their triangle
// primitives' vertices (positions, up to any number of JOINTS_n/WEIGHTS_n sets) in node order.
// Nothing when no node has a skinned mesh. A skin with a joint that was not read, and a primitive
// that is not triangles or not skinned, is left out with a warning; weights that do not sum to 1
// are normalised with one warning, and vertices whose weights are all 0 are left out with their
// triangles and one warning. Throws InputError (at the JSON pointer to blame) for a vertex that
// names a joint outside its skin, a negative weight, an index past the vertices, and accessors of
// the wrong type or count.
[[nodiscard]] std::optional<SkinnedMesh> read_skinned_meshes(const gltf_input::Model& model, const JointChains& joints,
                                                              const std::string& path, const Warnings& warnings);

}  // namespace posec::gltf_read
