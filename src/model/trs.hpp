// Translation–rotation–scale decomposition of affine matrices, and the two-node split that writes
// any other matrix exactly (for formats that animate only T, R and S, such as glTF).
#pragma once

#include <array>
#include <optional>

#include <span>

#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

using Quat = std::array<double, 4>;  // x, y, z, w
using Vec3 = std::array<double, 3>;

struct Trs {
  Vec3 translation{0, 0, 0};
  Quat rotation{0, 0, 0, 1};
  Vec3 scale{1, 1, 1};
};

// The unit quaternion of a rotation matrix's linear part (Shepperd's method, stable everywhere).
[[nodiscard]] Quat quaternion_from_rotation(const double r[9]);

// m = T·R·S with S diagonal, when the columns of m's linear part are orthogonal within `tolerance`
// (relative to their lengths). A negative determinant is carried by a negative x scale.
[[nodiscard]] std::optional<Trs> decompose_trs(const Affine& m, double tolerance = 1e-9);

// How far m's linear part is from R·S: the largest |cos| of the angle between two of its columns.
[[nodiscard]] double trs_residual(const Affine& m);

// Singular value decomposition of a 3×3 matrix (row-major): a = u · diag(sigma) · vᵀ, with u and v
// rotations (det +1); a negative determinant shows as a negative last singular value.
struct Svd3 {
  double u[9];
  Vec3 sigma;
  double v[9];
};
[[nodiscard]] Svd3 svd3(const double a[9]);

// The split of m into outer = T·U·Σ (a TRS) and inner = Vᵀ (a rotation), outer · inner = m.
// `previous`, when given, is the split of the frame before: singular vectors are reordered and
// their signs chosen to follow it, so that both nodes move smoothly from frame to frame.
struct Split {
  Trs outer;
  Quat inner{0, 0, 0, 1};
  Svd3 svd;
};
[[nodiscard]] Split split_matrix(const Affine& m, const Split* previous);

// q or −q, whichever is closer to `previous` (so that interpolation never takes the long way).
// Inline: the glTF writer calls it for every joint of every frame.
[[nodiscard]] inline Quat continuous(const Quat& q, const Quat& previous) {
  const double d = q[0] * previous[0] + q[1] * previous[1] + q[2] * previous[2] + q[3] * previous[3];
  return d < 0.0 ? Quat{-q[0], -q[1], -q[2], -q[3]} : q;
}

// Spherical linear interpolation from unit quaternion a (s = 0) to b (s = 1), the shorter way
// round; the result is normalised.
[[nodiscard]] Quat slerp(const Quat& a, const Quat& b, double s);

// a ⊗ b: the rotation a·b.
[[nodiscard]] Quat multiply(const Quat& a, const Quat& b);

// Whether a joint's local matrix is T·R·S whatever its DoFs: its channels are translations, then
// rotations (about any axis, or quaternions), then scales along its own X, Y or Z (BVH joints,
// hinges, balls, free joints, scale joints).
[[nodiscard]] bool trs_by_construction(const Skeleton& skeleton, const Joint& joint);

// For such a joint, its local transform for pose phi as T·R·S straight from the channels, without
// forming and decomposing the matrix: the translation is the offset plus the translations, the
// rotation the product of the channels' unit quaternions (normalised), the scale the product of the
// scales. trs_matrix of it equals local_matrix to rounding.
[[nodiscard]] Trs local_trs(const Skeleton& skeleton, std::size_t joint, std::span<const double> phi);

// A TRS as local_trs_batch writes it: translation x y z, rotation x y z w, scale x y z.
inline constexpr std::size_t kTrsComponents = 10;

// local_trs of `count` frames whose Φ rows start at `values`, `stride` doubles apart, several
// frames at a time in SIMD lanes (trs_batch.cpp), as structure of arrays: component k of frame i
// at out[k * out_stride + i] (out_stride ≥ count), as the writer reads a track. The same steps as
// local_trs; the sines and cosines within a few ulp of std::sin and std::cos.
void local_trs_batch(const Skeleton& skeleton, std::size_t joint, const double* values, std::size_t stride,
                     std::size_t count, double* out, std::size_t out_stride);

// Frame i of local_trs_batch's output.
[[nodiscard]] inline Trs trs_at(const double* soa, std::size_t out_stride, std::size_t i) {
  const auto c = [&](std::size_t k) { return soa[k * out_stride + i]; };
  return {{c(0), c(1), c(2)}, {c(3), c(4), c(5), c(6)}, {c(7), c(8), c(9)}};
}

// local_trs_batch of one frame: local_trs by the batched kernel, so that it compares exactly with
// the frames of a block.
[[nodiscard]] Trs local_trs_one(const Skeleton& skeleton, std::size_t joint, std::span<const double> phi);

// The affine matrix of a TRS.
[[nodiscard]] Affine trs_matrix(const Trs& trs);

// parent · trs_matrix(trs) (parent null: trs_matrix(trs)) into `out`: the glTF reduction's
// verification composes every node of every frame so.
void compose_trs(const Affine* parent, const Trs& trs, Affine& out);

}  // namespace posec
