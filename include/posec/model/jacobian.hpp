// Analytic Jacobians of world poses with respect to Φ.
//
// One pass over the tree (as Pinocchio's computeJointJacobians) gives, for every column, the
// world-frame velocity field a unit change of it produces: a 3×3 matrix A and a vector b such that
// every point x moved by it (every point of a joint below it) moves at dx = A·x + b. For a rotation
// about a unit axis u through o, A = [u]× and b = −[u]×·o; for a translation, A = 0 and b = u. The
// Jacobian of joint k at a point p of its frame is then, column by column, A·x + b with x = W_k·p
// (the linear rows, in the skeleton's length unit) above axial(A) = ½(A₃₂ − A₂₃, A₁₃ − A₃₁, A₂₁ − A₁₂)
// (the angular rows, radians, world frame: exactly the angular velocity when the frames are rigid;
// for frames that scale or shear, the rotation part of dM·M⁻¹ of the joint's 3×3 matrix M).
//
// Columns are Φ's DoFs in order, each the derivative per radian for an angle DoF (whatever unit the
// skeleton stores angles in), per length unit for a translation, per unit for a scale, a shear or a
// quaternion component. A quaternion's four components are differentiated through the
// normalisation the channel applies; JacobianOptions::quaternion_increments replaces them by three
// columns of a rotation increment δθ (R ← exp([δθ]×)·R, about the axes of the frame the rotation is
// applied in), the form inverse kinematics steps in.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

struct JacobianOptions {
  bool quaternion_increments = false;
};

// The columns for a skeleton: names (`<joint>.<dof>` as in Φ; a quaternion increment's three as
// `<joint>.<prefix>.rx`, `.ry`, `.rz`) and, for each, the joint whose DoF it is, the DoF (a
// quaternion increment's: the quaternion's first component) and the increment's axis (0, 1, 2; -1
// for a DoF's own column).
struct JacobianColumns {
  std::vector<std::string> names;
  std::vector<std::uint32_t> joint;
  std::vector<std::uint32_t> dof;
  std::vector<std::int8_t> increment_axis;
};
[[nodiscard]] JacobianColumns jacobian_columns(const Skeleton& skeleton, const JacobianOptions& options = {});

// The per-pose state (Pinocchio's Data): world matrices and every column's velocity field. Reusable
// pose after pose without allocating once sized.
class JacobianWorkspace {
 public:
  // Evaluates the pose: one pass over the tree. Throws std::domain_error naming the joint when a
  // column cannot be differentiated at this pose (a frame scaled to zero, a zero quaternion).
  void compute(const Skeleton& skeleton, std::span<const double> phi, const JacobianOptions& options = {});

  // The 6 × column_count() Jacobian of the point p (in joint's own frame; the origin by default),
  // row-major into out: rows x, y, z (linear), then wx, wy, wz (angular). Columns of DoFs that do not
  // move the joint are 0.
  void joint_jacobian(std::size_t joint, const glm::dvec3& point, std::span<double> out) const;

  [[nodiscard]] std::size_t column_count() const { return columns_.size(); }
  [[nodiscard]] std::span<const Affine> world() const { return world_; }

 private:
  struct Field {
    double a[9];  // row-major
    double b[3];
  };
  // The skeleton last computed for (a copy shares its arrays, so that they outlive any caller's)
  // and its column layout, made again only for another skeleton or other options.
  Skeleton skeleton_;
  bool laid_out_ = false;
  bool increments_ = false;
  std::vector<std::int32_t> column_of_;      // per DoF
  std::vector<std::uint8_t> angle_dof_;      // per DoF: an angle, whose columns are per radian
  std::vector<std::uint32_t> rotations_;     // the channels that rotate by a DoF, in order
  std::vector<double> angles_, sines_, cosines_;
  std::vector<std::uint32_t> first_column_;  // per joint, and one past the last
  // One channel's columns, added to those of the DoFs it reads.
  void add_channel_fields(const Skeleton& skeleton, const Channel& ch, std::span<const double> phi,
                          const JacobianOptions& options,
                          const Affine& f, bool rigid, double per_radian, const std::vector<std::int32_t>& column_of);
  std::vector<Affine> world_;
  std::vector<std::uint8_t> rigid_;  // per joint: its world matrix is a rotation and a translation
  std::vector<Field> columns_;
};

}  // namespace posec
