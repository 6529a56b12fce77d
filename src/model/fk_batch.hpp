// The batched (SIMD, several frames per pass) forward-kinematics kernel behind evaluate_poses and
// evaluate_clip; see fk_batch.cpp.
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
  const Channel* channel = nullptr;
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
struct FkPlan {
  std::vector<FkJointPlan> joints;
  std::vector<FkOp> ops;
};
[[nodiscard]] FkPlan make_fk_plan(const Skeleton& skeleton);

// World matrices for `count` frames whose Φ rows start at `values`, `stride` doubles apart, into
// world (count × joints, frame-major), on the calling thread.
void evaluate_poses_batched(const Skeleton& skeleton, const double* values, std::size_t stride,
                            std::size_t count, Affine* world);

// Frames per pass and the instruction set chosen for this processor ("AVX3", "AVX2", "SSE4", …).
[[nodiscard]] std::size_t batch_lanes();
[[nodiscard]] const char* batch_target_name();

}  // namespace posec::detail
