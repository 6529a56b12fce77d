// The batched forward-kinematics kernel: one SIMD lane per frame, several frames per pass, matrices
// held as structure of arrays (12 vectors, entry-major). Compiled once per instruction set with
// Highway's foreach_target (plain x86-64 as SCALAR, one frame per pass, or EMU128 with clang;
// SSSE3 and SSE4, 2 frames; AVX2, 4; AVX-512, 8) and chosen at run time (simd_targets.hpp), so
// one binary runs on any x86-64 and uses the best the processor has.
//
// It computes, per frame, W_j = W_parent · T(offset_j) · C1 · … · Cn: the channels right-multiply
// the parent's world matrix directly instead of building L_j first and multiplying it in, the same
// product associated differently (the scalar reference is evaluate_pose in fk.cpp). The channel
// ops are channel_ops-inl.h's, on vectors; this file holds what is the kernel's own: Φ in
// structure of arrays, the fast path for joints of coordinate-axis ops, the parents' matrices in
// scratch, the transposed stores. Sines and cosines come from Highway's contrib/math (see
// simd_sin_cos-inl.h for the lanes it leaves to the standard library). Lanes never interact: a
// frame's result depends only on its own Φ, not on its neighbours in the batch or on where the
// batch starts, so splitting a clip over threads cannot change any bit.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/fk_batch.cpp"
#include "hwy/foreach_target.h"  // must precede highway.h

#include "hwy/highway.h"
#include "model/channel_ops-inl.h"
#include "model/simd_sin_cos-inl.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "model/fk_batch.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"

HWY_BEFORE_NAMESPACE();
namespace posec {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
namespace ops = channel_ops;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using Lanes = ops::VectorNumber<D>;

constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

// The 12 entries of a 3×4 affine matrix, m[r * 4 + c], one frame per lane.
struct Mat {
  V m[12];
};

// Φ of one batch as structure of arrays: DoF k of lane i at soa[k * lanes + i]. Lane i holds frame
// min(i, valid - 1) of the rows at `values` (stride doubles apart), so a partial batch repeats its
// last frame. Copied with plain loads and stores: hardware gathers are slow on many processors.
class PhiBatch {
 public:
  PhiBatch(const double* values, std::size_t stride, std::size_t valid, std::size_t lanes,
           double* soa)
      : soa_(soa), lanes_(lanes) {
    const double* rows[kMaxLanes];
    for (std::size_t i = 0; i < lanes; ++i) rows[i] = values + std::min(i, valid - 1) * stride;
    for (std::size_t k = 0; k < stride; ++k) {
      for (std::size_t i = 0; i < lanes; ++i) soa[k * lanes + i] = rows[i][k];
    }
  }
  // DoF k of every lane, as the channel ops read Φ.
  [[nodiscard]] HWY_INLINE V dof(std::int32_t k) const {
    return hn::Load(D(), soa_ + static_cast<std::size_t>(k) * lanes_);
  }

 private:
  const double* soa_;
  std::size_t lanes_;
};

// A coordinate op's angle or distance for every lane.
HWY_INLINE V op_value(D d, const detail::FkOp& op, const PhiBatch& phi) {
  return hn::Mul(hn::Set(d, op.coefficient), phi.dof(op.dof));
}

// The parent's world matrix (from the batch's scratch) times T(offset), or T(offset) for a root.
HWY_INLINE Mat joint_start(D d, const detail::FkJointPlan& joint, const double* scratch, std::size_t lanes) {
  const V ox = hn::Set(d, joint.offset[0]);
  const V oy = hn::Set(d, joint.offset[1]);
  const V oz = hn::Set(d, joint.offset[2]);
  if (joint.parent < 0) {
    const V zero = hn::Zero(d);
    const V one = hn::Set(d, 1.0);
    return Mat{{one, zero, zero, ox, zero, one, zero, oy, zero, zero, one, oz}};
  }
  Mat a;
  const double* p = scratch + static_cast<std::size_t>(joint.parent) * 12 * lanes;
  for (int i = 0; i < 12; ++i) a.m[i] = hn::Load(d, p + static_cast<std::size_t>(i) * lanes);
  ops::translate<Lanes>(a.m, ox, oy, oz);
  return a;
}

// M ← M · R or M · T for one coordinate-axis op; value is the translation, (c, s) the rotation's.
HWY_INLINE void coordinate_op(Mat& a, detail::FkOpKind kind, V value, V c, V s) {
  const int k = static_cast<int>(kind);
  if (kind <= detail::FkOpKind::RotateZ) {
    ops::rotate_coordinate<Lanes>(a.m, k, c, s);
  } else if (kind <= detail::FkOpKind::TranslateZ) {
    ops::translate_coordinate<Lanes>(a.m, k - static_cast<int>(detail::FkOpKind::TranslateX), value);
  }
}

// A joint whose ops are all coordinate-axis rotations and translations (every BVH joint): all its
// sines and cosines first, then the products. Sin and Cos need some twenty constants and
// temporaries; computed while the matrix is live, they pushed its twelve vectors out to the stack.
HWY_INLINE Mat coordinate_joint(D d, const detail::FkJointPlan& joint, const detail::FkOp* ops,
                                const PhiBatch& phi, const double* scratch, std::size_t lanes) {
  V sines[detail::kFastRotations];
  V cosines[detail::kFastRotations];
  std::size_t r = 0;
  for (std::uint32_t k = 0; k < joint.op_count; ++k) {
    if (ops[k].kind <= detail::FkOpKind::RotateZ) {
      simd::sin_cos(d, op_value(d, ops[k], phi), sines[r], cosines[r]);
      ++r;
    }
  }
  Mat a = joint_start(d, joint, scratch, lanes);
  r = 0;
  for (std::uint32_t k = 0; k < joint.op_count; ++k) {
    const detail::FkOp& op = ops[k];
    if (op.kind <= detail::FkOpKind::RotateZ) {
      coordinate_op(a, op.kind, hn::Zero(d), cosines[r], sines[r]);
      ++r;
    } else {
      coordinate_op(a, op.kind, op_value(d, op, phi), hn::Zero(d), hn::Zero(d));
    }
  }
  return a;
}

// The lanes' matrices written as one Affine per lane, at target[0], target[stride], … (lanes ≥
// valid are dropped). With 4 or 8 lanes each matrix row is a 4 × lanes transpose in registers:
// InterleaveLower/Upper pair the lanes' entries within 128-bit blocks, OddEvenBlocks joins the
// blocks into 4-entry rows; a vector then holds the rows of lanes k and k + 4. Going through
// memory instead (StoreInterleaved4, then copies) stalls on store forwarding.
HWY_INLINE void store_affines(D d, const Mat& a, Affine* target, std::size_t stride, std::size_t valid) {
#if HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  constexpr std::size_t kLanes = hn::MaxLanes(D());
  for (int r = 0; r < 3; ++r) {
    const V* m = a.m + r * 4;
    const V lo01 = hn::InterleaveLower(d, m[0], m[1]);
    const V hi01 = hn::InterleaveUpper(d, m[0], m[1]);
    const V lo23 = hn::InterleaveLower(d, m[2], m[3]);
    const V hi23 = hn::InterleaveUpper(d, m[2], m[3]);
    const V rows[4] = {hn::OddEvenBlocks(hn::SwapAdjacentBlocks(lo23), lo01),
                       hn::OddEvenBlocks(hn::SwapAdjacentBlocks(hi23), hi01),
                       hn::OddEvenBlocks(lo23, hn::SwapAdjacentBlocks(lo01)),
                       hn::OddEvenBlocks(hi23, hn::SwapAdjacentBlocks(hi01))};
    for (std::size_t k = 0; k < 4; ++k) {
      if constexpr (kLanes == 4) {
        if (k < valid) hn::StoreU(rows[k], d, target[k * stride].m + r * 4);
      } else {
        const hn::Half<D> dh;
        if (k < valid) hn::StoreU(hn::LowerHalf(dh, rows[k]), dh, target[k * stride].m + r * 4);
        if (k + 4 < valid) hn::StoreU(hn::UpperHalf(dh, rows[k]), dh, target[(k + 4) * stride].m + r * 4);
      }
    }
  }
#else
  HWY_ALIGN double rows[3][4 * kMaxLanes];
  for (int r = 0; r < 3; ++r) {
    hn::StoreInterleaved4(a.m[r * 4], a.m[r * 4 + 1], a.m[r * 4 + 2], a.m[r * 4 + 3], d, rows[r]);
  }
  for (std::size_t i = 0; i < valid; ++i) {
    for (int r = 0; r < 3; ++r) std::memcpy(target[i * stride].m + r * 4, rows[r] + 4 * i, 4 * sizeof(double));
  }
#endif
}

}  // namespace

// World matrices for `count` frames whose Φ rows start at `values`, `stride` doubles apart, into
// world (count × joints, frame-major). `scratch` holds (joints × 12 + stride) × Lanes doubles
// (batch_scratch_doubles), aligned to 64 bytes: the caller's, so that a chunk allocates nothing.
void EvaluatePosesBatched(const detail::FkProgram* program, const double* values, std::size_t stride,
                          std::size_t count, Affine* world, double* scratch) {
  const D d;
  const std::size_t lanes = hn::Lanes(d);
  const std::size_t joints = program->joints.size();
  const detail::FkOp* all_ops = program->ops.data();
  const Channel* channels = program->channels.data();
  for (std::size_t first = 0; first < count; first += lanes) {
    const std::size_t valid = std::min(lanes, count - first);
    const PhiBatch phi(values + first * stride, stride, valid, lanes, scratch + joints * 12 * lanes);
    // The next batch's rows, fetched while this one computes: a whole batch's Φ (lanes × stride
    // doubles) is read in one burst before the joints, too late for the hardware prefetcher.
    if (first + 2 * lanes <= count) {
      const char* next = reinterpret_cast<const char*>(values + (first + lanes) * stride);
      for (std::size_t b = 0; b < lanes * stride * sizeof(double); b += 64) __builtin_prefetch(next + b);
    }
    for (std::size_t j = 0; j < joints; ++j) {
      const detail::FkJointPlan& joint = program->joints[j];
      const detail::FkOp* joint_ops = all_ops + joint.first_op;
      Mat a;
      if (joint.coordinate) {
        a = coordinate_joint(d, joint, joint_ops, phi, scratch, lanes);
      } else {
        a = joint_start(d, joint, scratch, lanes);
        for (std::uint32_t k = 0; k < joint.op_count; ++k) {
          const detail::FkOp& op = joint_ops[k];
          if (op.kind == detail::FkOpKind::Other) {
            ops::apply_channel<Lanes>(a.m, channels[op.channel], phi);
            continue;
          }
          const V value = op_value(d, op, phi);
          V s = hn::Zero(d);
          V c = s;
          if (op.kind <= detail::FkOpKind::RotateZ) simd::sin_cos(d, value, s, c);
          coordinate_op(a, op.kind, value, c, s);
        }
      }
      if (joint.has_children) {  // leaves (end sites, fingertips) are nobody's parent
        double* out = scratch + j * 12 * lanes;
        for (int i = 0; i < 12; ++i) hn::Store(a.m[i], d, out + static_cast<std::size_t>(i) * lanes);
      }
      store_affines(d, a, world + first * joints + j, joints, valid);
    }
  }
}

std::size_t BatchLanes() { return hn::Lanes(D()); }
const char* BatchTargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace posec
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include "model/simd_targets.hpp"

namespace posec {

namespace {

const simd::Kernel<decltype(&HWY_STATIC_DISPATCH(EvaluatePosesBatched))> kEvaluatePosesBatched =
    POSEC_SIMD_KERNEL(EvaluatePosesBatched);
const simd::Kernel<decltype(&HWY_STATIC_DISPATCH(BatchLanes))> kBatchLanes = POSEC_SIMD_KERNEL(BatchLanes);
const simd::Kernel<decltype(&HWY_STATIC_DISPATCH(BatchTargetName))> kBatchTargetName =
    POSEC_SIMD_KERNEL(BatchTargetName);

}  // namespace

namespace detail {

FkProgram make_fk_program(const Skeleton& skeleton) {
  FkProgram program;
  program.joints.reserve(skeleton.joints().size());
  program.ops.reserve(skeleton.channels().size());
  program.channels = skeleton.channels();
  program.dof_count = skeleton.dofs().size();
  for (const Joint& joint : skeleton.joints()) {
    FkJointPlan& j = program.joints.emplace_back();
    j.parent = joint.parent;
    j.first_op = static_cast<std::uint32_t>(program.ops.size());
    j.op_count = joint.channel_count;
    j.offset[0] = joint.offset.x;
    j.offset[1] = joint.offset.y;
    j.offset[2] = joint.offset.z;
    std::size_t rotations = 0;
    bool coordinate = true;
    for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
      const Channel& ch = skeleton.channels()[joint.first_channel + c];
      FkOp& op = program.ops.emplace_back();
      op.channel = joint.first_channel + c;
      op.dof = ch.dof;
      op.coefficient = ch.coefficient;
      if (ch.dof >= 0 && ch.axis.index >= 0) {
        const auto axis = static_cast<std::uint8_t>(ch.axis.index);
        if (ch.op == ChannelOp::Rotate) {
          op.kind = static_cast<FkOpKind>(static_cast<std::uint8_t>(FkOpKind::RotateX) + axis);
        } else if (ch.op == ChannelOp::Translate) {
          op.kind = static_cast<FkOpKind>(static_cast<std::uint8_t>(FkOpKind::TranslateX) + axis);
        }
      }
      coordinate = coordinate && op.kind != FkOpKind::Other;
      rotations += op.kind <= FkOpKind::RotateZ ? 1 : 0;
    }
    j.coordinate = coordinate && rotations <= kFastRotations;
    if (joint.parent >= 0) program.joints[static_cast<std::size_t>(joint.parent)].has_children = true;
  }
  return program;
}

std::size_t batch_scratch_doubles(const FkProgram& program, std::size_t stride) {
  return (program.joints.size() * 12 + stride) * kBatchLanes.choose()();
}

void evaluate_poses_batched(const FkProgram& program, const double* values, std::size_t stride,
                            std::size_t count, Affine* world, double* scratch) {
  if (count == 0 || program.joints.empty()) return;
  kEvaluatePosesBatched.choose()(&program, values, stride, count, world, scratch);
}

std::size_t batch_lanes() { return kBatchLanes.choose()(); }
const char* batch_target_name() { return kBatchTargetName.choose()(); }

}  // namespace detail
}  // namespace posec

#endif  // HWY_ONCE
