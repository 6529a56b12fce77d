// The glTF writer's view of a joint's local transform: in glTF space (metres times --scale, a Z-up
// root turned to +Y up), as a matrix or as T·R·S, one frame or a block of frames at a time.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "model/trs.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"

namespace posec::gltf_write {

// The joint's local matrix in glTF space: lengths in metres (times --scale), roots turned to +Y up.
struct SceneTransform {
  double length = 1.0;
  bool z_up = false;

  [[nodiscard]] Affine apply(const Affine& local, bool root) const {
    Affine m = local;
    for (int r = 0; r < 3; ++r) m(r, 3) *= length;
    if (!root || !z_up) return m;
    // Z-up to Y-up: (x, y, z) → (x, z, −y), a rotation of −90° about X.
    Affine c;
    c.m[5] = 0;
    c.m[6] = 1;
    c.m[9] = -1;
    c.m[10] = 0;
    return c * m;
  }
  // The same for a block of local transforms already split into T·R·S, frame i of component k at
  // trs[k * stride + i] (local_trs_batch's layout).
  void apply(double* trs, std::size_t stride, std::size_t count, bool root) const {
    if (length != 1.0) {
      for (std::size_t k = 0; k < 3; ++k) {
        for (std::size_t i = 0; i < count; ++i) trs[k * stride + i] *= length;
      }
    }
    if (!root || !z_up) return;
    // The −90° turn about X as a quaternion, applied on the left.
    const double h = std::sqrt(0.5);
    double* const t = trs;
    double* const q = trs + 3 * stride;
    for (std::size_t i = 0; i < count; ++i) {
      const double y = t[stride + i];
      t[stride + i] = t[2 * stride + i];
      t[2 * stride + i] = -y;
      const double x = q[i], qy = q[stride + i], qz = q[2 * stride + i], w = q[3 * stride + i];
      q[i] = h * x - h * w;
      q[stride + i] = h * qy + h * qz;
      q[2 * stride + i] = h * qz - h * qy;
      q[3 * stride + i] = h * w + h * x;
    }
  }
  [[nodiscard]] Trs apply(const Trs& trs, bool root) const {
    double soa[kTrsComponents] = {trs.translation[0], trs.translation[1], trs.translation[2], trs.rotation[0],
                                  trs.rotation[1],    trs.rotation[2],    trs.rotation[3],    trs.scale[0],
                                  trs.scale[1],       trs.scale[2]};
    apply(soa, 1, 1, root);
    return trs_at(soa, 1, 0);
  }
};

// Every joint's local transform at a pose Φ, in glTF space.
struct JointSpace {
  const Skeleton& skeleton;
  SceneTransform space;
  // A joint that is T·R·S by construction gets its TRS from its channels, without the matrix and
  // its decomposition: most of the cost of a long clip.
  std::vector<bool> direct;

  JointSpace(const Skeleton& s, SceneTransform scene) : skeleton(s), space(scene), direct(s.joints().size()) {
    for (std::size_t j = 0; j < direct.size(); ++j) direct[j] = trs_by_construction(skeleton, skeleton.joints()[j]);
  }

  [[nodiscard]] bool root(std::size_t j) const { return skeleton.joints()[j].parent < 0; }

  [[nodiscard]] Affine local(std::size_t j, std::span<const double> phi) const {
    return space.apply(local_matrix(skeleton, j, phi), root(j));
  }

  // The batched kernel even for one frame, so that the rest pose and the frames compare exactly.
  // Only for a joint that is T·R·S at Φ (a `.split` joint is not).
  [[nodiscard]] Trs local_trs(std::size_t j, std::span<const double> phi) const {
    if (!direct[j]) return *decompose_trs(local(j, phi), 1.0);
    return space.apply(local_trs_one(skeleton, j, phi), root(j));
  }
};

}  // namespace posec::gltf_write
