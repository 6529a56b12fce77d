// The batched (SIMD, several frames per pass) forward-kinematics kernel behind evaluate_poses and
// evaluate_clip, and the program an FkPlan holds for it; see fk_batch.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"

namespace posec::detail {

// The skeleton flattened for the kernel: the hot channels (coordinate-axis rotations and
// translations driven by a DoF) as small ops, everything else through the Channel itself.
enum class FkOpKind : std::uint8_t {
  RotateX, RotateY, RotateZ, TranslateX, TranslateY, TranslateZ, Other
};
struct FkOp {
  FkOpKind kind = FkOpKind::Other;
  std::int32_t dof = -1;
  double coefficient = 1.0;
  std::uint32_t channel = 0;  // in FkProgram::channels
};
struct FkJointPlan {
  std::int32_t parent = -1;
  std::uint32_t first_op = 0;
  std::uint32_t op_count = 0;
  double offset[3] = {0.0, 0.0, 0.0};
  // Every op a coordinate-axis rotation or translation, at most kFastRotations of them rotations:
  // the kernel's fast path (sines and cosines first, the matrix kept in registers).
  bool coordinate = false;
  bool has_children = false;  // its world matrices are kept in the batch's scratch for them
};
constexpr std::size_t kFastRotations = 4;
struct FkProgram {
  std::vector<FkJointPlan> joints;
  std::vector<FkOp> ops;
  std::vector<Channel> channels;  // the skeleton's, copied: the program outlives no one
  std::size_t dof_count = 0;
};
[[nodiscard]] FkProgram make_fk_program(const Skeleton& skeleton);

// The scratch evaluate_poses_batched needs for Φ rows of `stride` doubles: the batch's parents'
// world matrices and its Φ, (joints × 12 + stride) × lanes doubles.
[[nodiscard]] std::size_t batch_scratch_doubles(const FkProgram& program, std::size_t stride);

// World matrices for `count` frames whose Φ rows start at `values`, `stride` doubles apart, into
// world (count × joints, frame-major), on the calling thread. scratch: batch_scratch_doubles of
// them, aligned to 64 bytes.
void evaluate_poses_batched(const FkProgram& program, const double* values, std::size_t stride,
                            std::size_t count, Affine* world, double* scratch);

// A workspace's buffer for worker `worker` (0, 1, …), grown to at least `doubles` doubles and
// aligned to 64 bytes. reserve_workers first, from the calling thread, for as many workers as will
// run: each worker then touches only its own buffer.
struct FkWorkspaceAccess {
  static void reserve_workers(FkWorkspace& workspace, std::size_t workers);
  [[nodiscard]] static double* scratch(FkWorkspace& workspace, std::size_t worker, std::size_t doubles);
};

// Frames per pass and the instruction set chosen for this processor ("AVX3", "AVX2", "SSE4", …).
[[nodiscard]] std::size_t batch_lanes();
[[nodiscard]] const char* batch_target_name();

}  // namespace posec::detail
