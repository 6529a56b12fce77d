// Forward kinematics, the scalar reference: each channel right-multiplies the joint's matrix in
// place (the ops of channel_ops-inl.h on plain doubles), then W_joint = W_parent · L_joint in one
// pass over joints in topological order. Also the public batched entry points: the plan, the
// workspace and the split of a clip over threads; the kernel itself is fk_batch.cpp.
#include "posec/model/fk.hpp"

#include "posec/base/parallel.hpp"

#include "hwy/highway.h"
#include "model/channel_ops-inl.h"
#include "model/frame_phi.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include "model/affine_product.hpp"
#include "model/fk_batch.hpp"

namespace posec {

namespace ops = HWY_NAMESPACE::channel_ops;
using Scalar = ops::ScalarNumber;

Affine operator*(const Affine& a, const Affine& b) {
  Affine r;
  multiply_affine(a, b, r);
  return r;
}

Affine local_matrix(const Skeleton& skeleton, std::size_t joint_index,
                    std::span<const double> phi) {
  const Joint& joint = skeleton.joints()[joint_index];
  Affine m;
  m.m[3] = joint.offset.x;
  m.m[7] = joint.offset.y;
  m.m[11] = joint.offset.z;
  const Channel* channels = skeleton.channels().data() + joint.first_channel;
  const FramePhi frame{phi};
  for (std::uint32_t i = 0; i < joint.channel_count; ++i) ops::apply_channel<Scalar>(m.m, channels[i], frame);
  return m;
}

void evaluate_pose(const Skeleton& skeleton, std::span<const double> phi, std::span<Affine> world) {
  const std::size_t n = skeleton.joints().size();
  for (std::size_t j = 0; j < n; ++j) {
    const Affine local = local_matrix(skeleton, j, phi);
    const std::int32_t parent = skeleton.joints()[j].parent;
    world[j] = parent < 0 ? local : world[static_cast<std::size_t>(parent)] * local;
  }
}

// ---------------------------------------------------------------------------------------------
// The plan and the workspace

FkPlan::FkPlan(const Skeleton& skeleton)
    : program_(std::make_shared<const detail::FkProgram>(detail::make_fk_program(skeleton))) {}

std::size_t FkPlan::joint_count() const { return program_->joints.size(); }
std::size_t FkPlan::dof_count() const { return program_->dof_count; }

FkWorkspace::FkWorkspace() = default;
FkWorkspace::~FkWorkspace() = default;
FkWorkspace::FkWorkspace(FkWorkspace&&) noexcept = default;
FkWorkspace& FkWorkspace::operator=(FkWorkspace&&) noexcept = default;

namespace detail {

void FkWorkspaceAccess::reserve_workers(FkWorkspace& workspace, std::size_t workers) {
  if (workspace.buffers_.size() < workers) workspace.buffers_.resize(workers);
}

double* FkWorkspaceAccess::scratch(FkWorkspace& workspace, std::size_t worker, std::size_t doubles) {
  // Highway's aligned Load and Store need the widest vector's alignment (64 bytes for AVX-512); a
  // vector's storage is only 16-aligned, so it is 7 doubles longer and used from its first
  // 64-byte boundary.
  constexpr std::size_t kAlignDoubles = 8;
  std::vector<double>& buffer = workspace.buffers_[worker];
  if (buffer.size() < doubles + kAlignDoubles - 1) buffer.resize(doubles + kAlignDoubles - 1);
  const auto address = reinterpret_cast<std::uintptr_t>(buffer.data());
  const std::size_t skip = (64 - address % 64) % 64 / sizeof(double);
  return buffer.data() + skip;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// The batched entry points

void evaluate_poses(const FkPlan& plan, std::span<const double> phis, std::span<Affine> world,
                    FkWorkspace& workspace) {
  const std::size_t dofs = plan.dof_count();
  const std::size_t joints = plan.joint_count();
  if (joints == 0) return;
  // No Φ to read: every frame is the rest pose; the count comes from world.
  static constexpr double kNone[1] = {0.0};
  const double* values = dofs == 0 ? kNone : phis.data();
  const std::size_t frames = dofs == 0 ? world.size() / joints : phis.size() / dofs;
  if (frames == 0) return;
  detail::FkWorkspaceAccess::reserve_workers(workspace, 1);
  double* scratch =
      detail::FkWorkspaceAccess::scratch(workspace, 0, detail::batch_scratch_doubles(plan.program(), dofs));
  detail::evaluate_poses_batched(plan.program(), values, dofs, frames, world.data(), scratch);
}

void evaluate_poses(const Skeleton& skeleton, std::span<const double> phis, std::span<Affine> world) {
  if (skeleton.joints().empty()) return;
  FkWorkspace workspace;
  evaluate_poses(skeleton.fk_plan(), phis, world, workspace);
}

const char* fk_simd_target() { return detail::batch_target_name(); }
std::size_t fk_batch_frames() { return detail::batch_lanes(); }

void evaluate_clip(const FkPlan& plan, const Clip& clip, std::size_t first_frame, std::size_t frame_count,
                   std::span<Affine> world, FkWorkspace& workspace, unsigned threads) {
  const std::size_t joints = plan.joint_count();
  if (frame_count == 0 || joints == 0) return;
  const std::size_t stride = clip.dof_count;
  static constexpr double kNone[1] = {0.0};
  const double* values = stride == 0 ? kNone : clip.values.data() + first_frame * stride;
  const std::size_t scratch_doubles = detail::batch_scratch_doubles(plan.program(), stride);
  auto run = [&](std::size_t worker, std::size_t begin, std::size_t end) {
    if (begin < end) {
      double* scratch = detail::FkWorkspaceAccess::scratch(workspace, worker, scratch_doubles);
      detail::evaluate_poses_batched(plan.program(), values + begin * stride, stride, end - begin,
                                     world.data() + begin * joints, scratch);
    }
  };
  threads = resolve_threads(threads);
  // A worker is worth starting for a few tens of microseconds of work (≥ 16384 joint-frames at a
  // few ns each). Frames are independent and each frame's result depends only on its own Φ, so the
  // split cannot change the result.
  const std::size_t work = frame_count * joints;
  const std::size_t workers =
      std::min<std::size_t>({threads, frame_count, std::max<std::size_t>(1, work / 16384)});
  detail::FkWorkspaceAccess::reserve_workers(workspace, workers);
  if (workers <= 1) {
    run(0, 0, frame_count);
    return;
  }
  // Ranges in whole batches (the widest is 8 frames), so that only the last one has a partial pass.
  constexpr std::size_t kAlign = 8;
  const std::size_t per = ((frame_count + workers - 1) / workers + kAlign - 1) / kAlign * kAlign;
  parallel_for(workers, static_cast<unsigned>(workers), [&](std::size_t w) {
    const std::size_t begin = std::min(frame_count, w * per);
    run(w, begin, std::min(frame_count, begin + per));
  });
}

void evaluate_clip(const Skeleton& skeleton, const Clip& clip, std::size_t first_frame,
                   std::size_t frame_count, std::span<Affine> world, unsigned threads) {
  if (frame_count == 0 || skeleton.joints().empty()) return;
  FkWorkspace workspace;
  evaluate_clip(skeleton.fk_plan(), clip, first_frame, frame_count, world, workspace, threads);
}

}  // namespace posec
