// Forward kinematics: each channel right-multiplies the joint's matrix in place, then
// W_joint = W_parent · L_joint in one pass over joints in topological order. This is the scalar
// reference; whole clips go through the batched kernel in fk_batch.cpp.
#include "posec/model/fk.hpp"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

#include "model/fk_batch.hpp"

namespace posec {

Affine operator*(const Affine& a, const Affine& b) {
  Affine r;
  for (int row = 0; row < 3; ++row) {
    const double a0 = a.m[row * 4 + 0];
    const double a1 = a.m[row * 4 + 1];
    const double a2 = a.m[row * 4 + 2];
    for (int c = 0; c < 4; ++c) {
      r.m[row * 4 + c] = a0 * b.m[c] + a1 * b.m[4 + c] + a2 * b.m[8 + c];
    }
    r.m[row * 4 + 3] += a.m[row * 4 + 3];
  }
  return r;
}

namespace {

// M ← M · R3 where R3 is a 3×3 matrix (row-major); the translation column is unchanged.
void multiply_linear(Affine& m, const double r[9]) {
  for (int row = 0; row < 3; ++row) {
    const double a0 = m.m[row * 4 + 0];
    const double a1 = m.m[row * 4 + 1];
    const double a2 = m.m[row * 4 + 2];
    for (int c = 0; c < 3; ++c) m.m[row * 4 + c] = a0 * r[c] + a1 * r[3 + c] + a2 * r[6 + c];
  }
}

// M ← M · T(v): the translation moves by M's linear part applied to v.
void multiply_translate(Affine& m, double vx, double vy, double vz) {
  for (int row = 0; row < 3; ++row) {
    m.m[row * 4 + 3] += m.m[row * 4 + 0] * vx + m.m[row * 4 + 1] * vy + m.m[row * 4 + 2] * vz;
  }
}

// M ← M · R about coordinate axis k: only the other two columns mix.
void multiply_rotate_coordinate(Affine& m, int k, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  // For Rx the plane is (y, z); for Ry it is (z, x); for Rz (x, y): R[p][p] = c, R[p][q] = -s,
  // R[q][p] = s, R[q][q] = c.
  const int p = (k + 1) % 3;
  const int q = (k + 2) % 3;
  for (int row = 0; row < 3; ++row) {
    const double mp = m.m[row * 4 + p];
    const double mq = m.m[row * 4 + q];
    m.m[row * 4 + p] = mp * c + mq * s;
    m.m[row * 4 + q] = -mp * s + mq * c;
  }
}

void multiply_rotate_axis(Affine& m, const glm::dvec3& a, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double t = 1.0 - c;
  const double r[9] = {
      a.x * a.x * t + c,       a.x * a.y * t - a.z * s, a.x * a.z * t + a.y * s,
      a.x * a.y * t + a.z * s, a.y * a.y * t + c,       a.y * a.z * t - a.x * s,
      a.x * a.z * t - a.y * s, a.y * a.z * t + a.x * s, a.z * a.z * t + c};
  multiply_linear(m, r);
}

// M ← M · (k·I + (s − k)·a·aᵀ): s along a, k across.
void multiply_axial_scale(Affine& m, const Axis& axis, double along, double across) {
  if (axis.index >= 0) {
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < 3; ++c) m.m[row * 4 + c] *= c == axis.index ? along : across;
    }
    return;
  }
  const glm::dvec3& a = axis.direction;
  const double d = along - across;
  const double r[9] = {across + d * a.x * a.x, d * a.x * a.y, d * a.x * a.z,
                       d * a.y * a.x, across + d * a.y * a.y, d * a.y * a.z,
                       d * a.z * a.x, d * a.z * a.y, across + d * a.z * a.z};
  multiply_linear(m, r);
}

void multiply_quaternion(Affine& m, double x, double y, double z, double w) {
  const double norm = std::sqrt(x * x + y * y + z * z + w * w);
  if (!(norm > 0.0)) return;  // readers reject zero quaternions; stay finite regardless
  x /= norm;
  y /= norm;
  z /= norm;
  w /= norm;
  const double r[9] = {1 - 2 * y * y - 2 * z * z, 2 * x * y - 2 * w * z, 2 * x * z + 2 * w * y,
                       2 * x * y + 2 * w * z, 1 - 2 * x * x - 2 * z * z, 2 * y * z - 2 * w * x,
                       2 * x * z - 2 * w * y, 2 * y * z + 2 * w * x, 1 - 2 * x * x - 2 * y * y};
  multiply_linear(m, r);
}

void apply_channel(Affine& m, const Channel& ch, std::span<const double> phi) {
  const double value = ch.dof >= 0 ? ch.coefficient * phi[static_cast<std::size_t>(ch.dof)]
                                   : ch.constant;
  switch (ch.op) {
    case ChannelOp::Translate: {
      const glm::dvec3 v = ch.axis.direction * value;
      multiply_translate(m, v.x, v.y, v.z);
      break;
    }
    case ChannelOp::Rotate:
      if (ch.axis.index >= 0) {
        multiply_rotate_coordinate(m, ch.axis.index, value);
      } else {
        multiply_rotate_axis(m, ch.axis.direction, value);
      }
      break;
    case ChannelOp::Scale:
      multiply_axial_scale(m, ch.axis, value, 1.0);
      break;
    case ChannelOp::Volume:
      multiply_axial_scale(m, ch.axis, value, 1.0 / std::sqrt(value));
      break;
    case ChannelOp::Shear: {
      // H = I + Σ k·E(row, column): column `column` of M·H gains k times column `row` of M.
      const Affine before = m;
      for (int t = 0; t < ch.shear_term_count; ++t) {
        const int row = ch.shear_terms[t] / 3;
        const int column = ch.shear_terms[t] % 3;
        const double k = ch.dof >= 0 ? phi[static_cast<std::size_t>(ch.dof + t)] : ch.constant;
        for (int r = 0; r < 3; ++r) m.m[r * 4 + column] += k * before.m[r * 4 + row];
      }
      break;
    }
    case ChannelOp::Quaternion: {
      if (ch.dof >= 0) {
        const auto d = static_cast<std::size_t>(ch.dof);
        multiply_quaternion(m, phi[d], phi[d + 1], phi[d + 2], phi[d + 3]);
      } else {
        const auto& q = ch.constant_quat;
        multiply_quaternion(m, q[0], q[1], q[2], q[3]);
      }
      break;
    }
  }
}

}  // namespace

Affine local_matrix(const Skeleton& skeleton, std::size_t joint_index,
                    std::span<const double> phi) {
  const Joint& joint = skeleton.joints[joint_index];
  Affine m;
  m.m[3] = joint.offset.x;
  m.m[7] = joint.offset.y;
  m.m[11] = joint.offset.z;
  const Channel* channels = skeleton.channels.data() + joint.first_channel;
  for (std::uint32_t i = 0; i < joint.channel_count; ++i) apply_channel(m, channels[i], phi);
  return m;
}

void evaluate_pose(const Skeleton& skeleton, std::span<const double> phi, std::span<Affine> world) {
  const std::size_t n = skeleton.joints.size();
  for (std::size_t j = 0; j < n; ++j) {
    const Affine local = local_matrix(skeleton, j, phi);
    const std::int32_t parent = skeleton.joints[j].parent;
    world[j] = parent < 0 ? local : world[static_cast<std::size_t>(parent)] * local;
  }
}

void evaluate_poses(const Skeleton& skeleton, std::span<const double> phis, std::span<Affine> world) {
  const std::size_t dofs = skeleton.dofs.size();
  const std::size_t joints = skeleton.joints.size();
  if (joints == 0) return;
  if (dofs == 0) {
    // No Φ to read: every frame is the rest pose; the count comes from world.
    const std::size_t frames = world.size() / joints;
    static constexpr double kNone[1] = {0.0};
    detail::evaluate_poses_batched(skeleton, kNone, 0, frames, world.data());
    return;
  }
  detail::evaluate_poses_batched(skeleton, phis.data(), dofs, phis.size() / dofs, world.data());
}

const char* fk_simd_target() { return detail::batch_target_name(); }
std::size_t fk_batch_frames() { return detail::batch_lanes(); }

void evaluate_clip(const Skeleton& skeleton, const Clip& clip, std::size_t first_frame,
                   std::size_t frame_count, std::span<Affine> world, unsigned threads) {
  const std::size_t joints = skeleton.joints.size();
  if (frame_count == 0 || joints == 0) return;
  const std::size_t stride = clip.dof_count;
  static constexpr double kNone[1] = {0.0};
  const double* values = stride == 0 ? kNone : clip.values.data() + first_frame * stride;
  auto run = [&](std::size_t begin, std::size_t end) {
    if (begin < end) {
      detail::evaluate_poses_batched(skeleton, values + begin * stride, stride, end - begin,
                                     world.data() + begin * joints);
    }
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  // A worker is worth starting for a few tens of microseconds of work (≥ 16384 joint-frames at a
  // few ns each). Frames are independent and each frame's result depends only on its own Φ, so the
  // split cannot change the result.
  const std::size_t work = frame_count * joints;
  const std::size_t workers =
      std::min<std::size_t>({threads, frame_count, std::max<std::size_t>(1, work / 16384)});
  if (workers <= 1) {
    run(0, frame_count);
    return;
  }
  // Ranges in whole batches (the widest is 8 frames), so that only the last one has a partial pass.
  constexpr std::size_t kAlign = 8;
  const std::size_t per = ((frame_count + workers - 1) / workers + kAlign - 1) / kAlign * kAlign;
  std::vector<std::jthread> pool;
  for (std::size_t w = 1; w < workers; ++w) {
    const std::size_t begin = std::min(frame_count, w * per);
    const std::size_t end = std::min(frame_count, begin + per);
    if (begin < end) pool.emplace_back([&run, begin, end] { run(begin, end); });
  }
  run(0, std::min(frame_count, per));
}

}  // namespace posec
