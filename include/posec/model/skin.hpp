// Linear blend skinning: a mesh's vertex v, bound to a skin, is posed as Σᵢ wᵢ · Wᵢ · IBMᵢ · v over
// its influences i, Wᵢ the world matrix of the skin joint the influence names and IBMᵢ that joint's
// inverse bind matrix (glTF's skin; the inverse of the joint's world matrix at the bind pose). The
// weights are taken as given (a reader normalises them). Positions, weights and the blended
// matrices are float, as mesh data is; the world matrices they come from are posec's doubles.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "posec/model/fk.hpp"

namespace posec {

// Wᵢ · IBMᵢ of one skin joint as four columns of four floats (the last of each 0): the form the
// kernel blends in.
struct alignas(16) SkinMatrix {
  float column[4][4];
};

// Every skin joint's matrix: world[skin_joints[i]] · inverse_bind[i] into out[i]. Throws
// std::invalid_argument when the sizes disagree or a skin joint is not a joint of `world`.
void skin_matrices(std::span<const Affine> world, std::span<const std::uint32_t> skin_joints,
                   std::span<const Affine> inverse_bind, std::span<SkinMatrix> out);

// A mesh's skinning data, the caller's arrays: positions x, y, z per vertex; per vertex
// `influences` skin-joint indices (into the skin matrices) and as many weights.
struct SkinnedVertices {
  std::span<const float> positions;
  std::span<const std::uint32_t> joints;
  std::span<const float> weights;
  std::size_t influences = 4;
  [[nodiscard]] std::size_t vertex_count() const { return positions.size() / 3; }
};

// The posed positions, x, y, z per vertex, into out. The kernel blends each vertex's matrices with
// SIMD (Highway, the instruction set chosen at run time). Throws std::invalid_argument when the
// sizes disagree or an influence names a matrix there is not.
void skin_vertices(std::span<const SkinMatrix> matrices, const SkinnedVertices& mesh, std::span<float> out);

// The same one scalar sum at a time: the reference the kernel is measured and tested beside.
void skin_vertices_scalar(std::span<const SkinMatrix> matrices, const SkinnedVertices& mesh, std::span<float> out);

}  // namespace posec
