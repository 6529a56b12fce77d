// Forward kinematics: local matrices from Φ, and world matrices W_joint = W_parent · L_joint over
// whole clips.
//
// Two ways to call the batched path. The plain one (evaluate_poses and evaluate_clip on a
// Skeleton) uses the skeleton's own plan, prepared when it was built, and allocates scratch on
// every call. A caller that evaluates chunk after chunk keeps an FkWorkspace, as with Pinocchio's
// Model and Data or ozz's Skeleton and job context:
//
//   const posec::FkPlan& plan = skeleton.fk_plan();   // immutable; share it between threads
//   posec::FkWorkspace workspace;                     // the caller's scratch, reused chunk after chunk
//   for (std::size_t first = 0; first < frames; first += chunk) {
//     const std::size_t count = std::min(chunk, frames - first);
//     posec::evaluate_clip(plan, clip, first, count, world, workspace, threads);
//   }
//
// Both give the same bits: the plain calls make a workspace and call the others.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/model/clip.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

// An affine transform as the top three rows of a 4×4 matrix, row-major: m[r * 4 + c] is row r,
// column c; the fourth row is implicitly [0, 0, 0, 1].
struct Affine {
  double m[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};

  [[nodiscard]] double operator()(int row, int column) const { return m[row * 4 + column]; }
  double& operator()(int row, int column) { return m[row * 4 + column]; }
};

[[nodiscard]] Affine operator*(const Affine& a, const Affine& b);

// Where a joint's frame has its origin: the matrix's translation column.
[[nodiscard]] inline glm::dvec3 origin(const Affine& w) { return {w.m[3], w.m[7], w.m[11]}; }
// The point p of a frame, in the frame's parent space: w · (p, 1).
[[nodiscard]] inline glm::dvec3 transform_point(const Affine& w, const glm::dvec3& p) {
  return {w.m[0] * p.x + w.m[1] * p.y + w.m[2] * p.z + w.m[3], w.m[4] * p.x + w.m[5] * p.y + w.m[6] * p.z + w.m[7],
          w.m[8] * p.x + w.m[9] * p.y + w.m[10] * p.z + w.m[11]};
}

// The local matrix L = T(offset) · C1 · … · Cn of one joint for pose phi (all of Φ).
[[nodiscard]] Affine local_matrix(const Skeleton& skeleton, std::size_t joint,
                                  std::span<const double> phi);

// World matrices of every joint for one pose; world.size() must be the joint count. The scalar
// reference implementation: one channel at a time, std::sin and std::cos.
void evaluate_pose(const Skeleton& skeleton, std::span<const double> phi, std::span<Affine> world);

// World matrices for consecutive poses on the calling thread: phis holds frame_count rows of
// dof_count values (frame_count = phis.size() / dof_count), world receives frame_count × joints
// matrices, frame-major. The batched path: several frames per SIMD pass (structure of arrays),
// sines and cosines from Highway's vector math, the instruction set chosen at run time. Each entry
// equals evaluate_pose's within a few ulps of the matrix's scale (the same product associated
// differently, and a sine or cosine within 3 ulp; angles beyond ±39000 rad, and NaN, fall back to
// std::sin and std::cos lane by lane). A frame's result depends only on its own Φ: not on the other
// frames, on where it falls in a batch, or on the thread.
void evaluate_poses(const Skeleton& skeleton, std::span<const double> phis, std::span<Affine> world);

// The batched path's instruction set on this processor (Highway's names: "AVX3" for AVX-512,
// "AVX2", "SSE4", "SSSE3", and for plain x86-64 "SCALAR" with GCC or "EMU128" with clang) and its
// width in frames per pass.
[[nodiscard]] const char* fk_simd_target();
[[nodiscard]] std::size_t fk_batch_frames();

// World matrices for frames [first_frame, first_frame + frame_count) of a clip, into world
// (frame_count × joints, frame-major), with the batched path of evaluate_poses. Frames are split
// over up to `threads` threads (0: one per core); the result does not depend on the thread count.
void evaluate_clip(const Skeleton& skeleton, const Clip& clip, std::size_t first_frame,
                   std::size_t frame_count, std::span<Affine> world, unsigned threads = 0);

namespace detail {
struct FkProgram;
struct FkWorkspaceAccess;
}  // namespace detail

// A skeleton prepared for the batched path, once: its joints and channels flattened into the
// kernel's program (the common channels, coordinate-axis rotations and translations driven by a
// DoF, as small ops; joints made only of them marked for the kernel's fast path). It copies what
// it needs, so it does not refer to the skeleton after construction. Immutable: one plan may serve
// any number of threads at once, and copies share the program.
class FkPlan {
 public:
  explicit FkPlan(const Skeleton& skeleton);

  [[nodiscard]] std::size_t joint_count() const;
  [[nodiscard]] std::size_t dof_count() const;
  // What the kernel runs (src/model/fk_batch.hpp).
  [[nodiscard]] const detail::FkProgram& program() const { return *program_; }

 private:
  std::shared_ptr<const detail::FkProgram> program_;
};

// The batched path's scratch (each worker's parents' world matrices and its batch of Φ, aligned
// for the widest vector), owned by the caller so that a chunk after the first allocates nothing.
// It grows to the largest skeleton, batch and thread count it has served. One workspace per
// concurrent caller: two calls must not use one workspace at the same time.
class FkWorkspace {
 public:
  FkWorkspace();
  ~FkWorkspace();
  FkWorkspace(FkWorkspace&&) noexcept;
  FkWorkspace& operator=(FkWorkspace&&) noexcept;
  FkWorkspace(const FkWorkspace&) = delete;
  FkWorkspace& operator=(const FkWorkspace&) = delete;

 private:
  friend struct detail::FkWorkspaceAccess;
  // One buffer per worker thread, used from its first 64-byte boundary.
  std::vector<std::vector<double>> buffers_;
};

// evaluate_poses with a plan and the caller's scratch: the same bits, with nothing prepared or
// allocated once the workspace has grown. phis holds frame_count rows of plan.dof_count() values;
// world receives frame_count × plan.joint_count() matrices, frame-major. With no DoFs every
// frame is the rest pose and the frame count comes from world.
void evaluate_poses(const FkPlan& plan, std::span<const double> phis, std::span<Affine> world,
                    FkWorkspace& workspace);

// evaluate_clip with a plan and the caller's scratch (one buffer per worker thread inside the
// workspace; the threads themselves are started per call, for work large enough to pay for it).
// The clip's rows are Φ of the plan's skeleton. The result does not depend on the thread count,
// nor on the workspace's history.
void evaluate_clip(const FkPlan& plan, const Clip& clip, std::size_t first_frame, std::size_t frame_count,
                   std::span<Affine> world, FkWorkspace& workspace, unsigned threads = 0);

}  // namespace posec
