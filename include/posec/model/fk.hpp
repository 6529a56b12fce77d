// Forward kinematics: local matrices from Φ, and world matrices W_joint = W_parent · L_joint over
// whole clips.
#pragma once

#include <cstddef>
#include <span>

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

}  // namespace posec
