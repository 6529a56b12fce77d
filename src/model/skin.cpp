// Linear blend skinning (skin.hpp), the kernel compiled per instruction set by Highway's
// foreach_target: per vertex, each influence's transform of the vertex as one 4-lane multiply-add
// per column, the influences blended by their weights; no gathers, so that it runs at the speed
// of the arithmetic.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/skin.cpp"
#include "hwy/foreach_target.h"  // must precede highway.h

#include "hwy/highway.h"

#include <cstddef>
#include <cstdint>

#include "model/skin_scalar.hpp"
#include "posec/model/skin.hpp"

HWY_BEFORE_NAMESPACE();
namespace posec {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

// Vertices [0, count) of a mesh of 4 influences.
void SkinFour(const SkinMatrix* matrices, const float* positions, const std::uint32_t* joints, const float* weights,
              std::size_t count, float* out) {
#if HWY_TARGET == HWY_SCALAR
  // One lane only (GCC's plain x86-64 baseline): the sums as the scalar reference makes them.
  for (std::size_t v = 0; v < count; ++v) {
    detail::skin_vertex_scalar(matrices, positions + 3 * v, joints + 4 * v, weights + 4 * v, 4, out + 3 * v);
  }
#else
  const hn::Full128<float> d;
  for (std::size_t v = 0; v < count; ++v) {
    const float* p = positions + 3 * v;
    const auto x = hn::Set(d, p[0]);
    const auto y = hn::Set(d, p[1]);
    const auto z = hn::Set(d, p[2]);
    auto sum = hn::Zero(d);
    for (std::size_t k = 0; k < 4; ++k) {
      const SkinMatrix& m = matrices[joints[4 * v + k]];
      auto posed = hn::MulAdd(hn::Load(d, m.column[0]), x, hn::Load(d, m.column[3]));
      posed = hn::MulAdd(hn::Load(d, m.column[1]), y, posed);
      posed = hn::MulAdd(hn::Load(d, m.column[2]), z, posed);
      sum = hn::MulAdd(posed, hn::Set(d, weights[4 * v + k]), sum);
    }
    if (v + 1 < count) {
      // Lane 3 is 0; it lands on the next vertex's x, written next.
      hn::StoreU(sum, d, out + 3 * v);
    } else {
      alignas(16) float last[4];
      hn::Store(sum, d, last);
      for (int r = 0; r < 3; ++r) out[3 * v + static_cast<std::size_t>(r)] = last[r];
    }
  }
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace posec
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include <stdexcept>
#include <string>

#include "model/simd_targets.hpp"

namespace posec {

namespace {

const simd::Kernel<decltype(&HWY_STATIC_DISPATCH(SkinFour))> kSkinFour = POSEC_SIMD_KERNEL(SkinFour);

void check_sizes(std::span<const SkinMatrix> matrices, const SkinnedVertices& mesh, std::span<float> out) {
  const std::size_t n = mesh.vertex_count();
  if (mesh.positions.size() % 3 != 0 || out.size() != mesh.positions.size() || mesh.influences == 0 ||
      mesh.joints.size() != n * mesh.influences || mesh.weights.size() != n * mesh.influences) {
    throw std::invalid_argument("skin_vertices: positions, joints, weights and out do not agree in size");
  }
  for (const std::uint32_t j : mesh.joints) {
    if (j >= matrices.size()) {
      throw std::invalid_argument("skin_vertices: influence of skin joint " + std::to_string(j) + " of " +
                                  std::to_string(matrices.size()));
    }
  }
}

void skin_one(std::span<const SkinMatrix> matrices, const SkinnedVertices& mesh, std::size_t v, float* out) {
  const std::size_t k = mesh.influences;
  detail::skin_vertex_scalar(matrices.data(), mesh.positions.data() + 3 * v, mesh.joints.data() + k * v,
                             mesh.weights.data() + k * v, k, out + 3 * v);
}

}  // namespace

void skin_matrices(std::span<const Affine> world, std::span<const std::uint32_t> skin_joints,
                   std::span<const Affine> inverse_bind, std::span<SkinMatrix> out) {
  if (skin_joints.size() != inverse_bind.size() || out.size() != skin_joints.size()) {
    throw std::invalid_argument("skin_matrices: skin joints, inverse bind matrices and out do not agree in size");
  }
  for (std::size_t i = 0; i < skin_joints.size(); ++i) {
    if (skin_joints[i] >= world.size()) throw std::invalid_argument("skin_matrices: skin joint out of range");
    const Affine m = world[skin_joints[i]] * inverse_bind[i];
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 3; ++r) out[i].column[c][r] = static_cast<float>(m(r, c));
      out[i].column[c][3] = 0.0f;
    }
  }
}

void skin_vertices(std::span<const SkinMatrix> matrices, const SkinnedVertices& mesh, std::span<float> out) {
  check_sizes(matrices, mesh, out);
  const std::size_t n = mesh.vertex_count();
  if (n == 0) return;
  if (mesh.influences != 4) {
    for (std::size_t v = 0; v < n; ++v) skin_one(matrices, mesh, v, out.data());
    return;
  }
  kSkinFour.choose()(matrices.data(), mesh.positions.data(), mesh.joints.data(), mesh.weights.data(), n, out.data());
}

void skin_vertices_scalar(std::span<const SkinMatrix> matrices, const SkinnedVertices& mesh, std::span<float> out) {
  check_sizes(matrices, mesh, out);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) skin_one(matrices, mesh, v, out.data());
}

}  // namespace posec

#endif  // HWY_ONCE
