// Joints of three Euler angles stepping by rotation increments (ik.hpp): which joints, the turn of
// a step, and the branch of the angles.
#include <array>
#include <cmath>
#include <string_view>

#include <glm/gtc/quaternion.hpp>

#include "model/euler.hpp"
#include "posec/model/ik.hpp"

namespace posec {

// Joints whose rotation is three Euler angles (consecutive rotations about distinct coordinate
// axes, the joint's last channels), free to move and without limits, in a skeleton that neither
// scales nor shears: they step by a rotation increment in the joint's frame instead, so that the
// solve has no gimbal lock (near it, Euler-angle columns lose a rank, and the solver crawls).
void IkSolver::find_euler_joints(const JacobianColumns& columns) {
  for (const Channel& ch : skeleton_.channels()) {
    if (ch.op == ChannelOp::Scale || ch.op == ChannelOp::Volume || ch.op == ChannelOp::Shear) return;
  }
  std::vector<std::int32_t> column_of(skeleton_.dof_count(), -1);
  for (std::size_t c = 0; c < columns.dof.size(); ++c) {
    if (columns.increment_axis[c] < 0) column_of[columns.dof[c]] = static_cast<std::int32_t>(c);
  }
  column_euler_.assign(column_dof_.size(), -1);
  for (std::uint32_t j = 0; j < skeleton_.joint_count(); ++j) {
    const Joint& joint = skeleton_.joints()[j];
    if (joint.channel_count < 3) continue;
    EulerJoint euler;
    euler.joint = j;
    bool usable = true;
    int axes_seen = 0;
    for (int k = 0; k < 3 && usable; ++k) {
      const Channel& ch = skeleton_.channels()[joint.first_channel + joint.channel_count - 3 + static_cast<std::uint32_t>(k)];
      usable = ch.op == ChannelOp::Rotate && ch.dof >= 0 && ch.axis.index >= 0 && (axes_seen & (1 << ch.axis.index)) == 0 &&
               ch.coefficient != 0.0;
      if (!usable) break;
      axes_seen |= 1 << ch.axis.index;
      const auto dof = static_cast<std::uint32_t>(ch.dof);
      const std::int32_t column = column_of[dof];
      usable = column >= 0 && column_movable_[static_cast<std::size_t>(column)] != 0 &&
               !(settings_.respect_limits && skeleton_.dofs()[dof].limits);
      euler.order[k] = static_cast<char>('x' + ch.axis.index);
      euler.dof[static_cast<std::size_t>(k)] = dof;
      euler.column[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(column);
      euler.coefficient[static_cast<std::size_t>(k)] = ch.coefficient;
    }
    // The rest of the joint's channels must come before, and not read these DoFs.
    for (std::uint32_t c = joint.first_channel; usable && c < joint.first_channel + joint.channel_count - 3; ++c) {
      const Channel& ch = skeleton_.channels()[c];
      for (const std::uint32_t dof : euler.dof) usable = usable && ch.dof != static_cast<std::int32_t>(dof);
      usable = usable && (ch.op == ChannelOp::Translate || ch.op == ChannelOp::Rotate);
    }
    if (!usable) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      column_euler_[euler.column[k]] = static_cast<std::int32_t>(euler_joints_.size());
      column_axis_[euler.column[k]] = static_cast<std::int8_t>(k);
      column_unit_[euler.column[k]] = 1.0;
    }
    euler_joints_.push_back(euler);
  }
}

// R ← R·exp([δθ]×), as Euler angles again: of the two sets that give R, the one nearest the
// angles before (each angle within a turn of its old value), so that curves do not jump.
void IkSolver::turn_euler(const EulerJoint& euler, std::span<const double> from, std::span<double> to) const {
  glm::dvec3 old;
  glm::dmat3 r(1.0);
  for (int k = 0; k < 3; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    old[k] = euler.coefficient[kk] * from[euler.dof[kk]];
    glm::dvec3 axis(0.0);
    axis[euler.order[k] - 'x'] = 1.0;
    r = r * glm::mat3_cast(glm::angleAxis(old[k], axis));
  }
  const glm::dvec3 turn(step_[euler.column[0]], step_[euler.column[1]], step_[euler.column[2]]);
  const double angle = glm::length(turn);
  if (angle == 0.0) return;
  r = r * glm::mat3_cast(glm::angleAxis(angle, turn / angle));
  Affine m;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) m(row, column) = r[column][row];
  }
  const std::array<double, 3> a = euler_from_matrix(m, std::string_view(euler.order, 3));
  const glm::dvec3 best = nearest_euler({a[0], a[1], a[2]}, old);
  for (std::size_t k = 0; k < 3; ++k) to[euler.dof[k]] = best[static_cast<int>(k)] / euler.coefficient[k];
}

// Of the Euler angles equal to `angles` as a rotation (the two sets, each angle give or take
// turns), those nearest `reference`.
glm::dvec3 IkSolver::nearest_euler(const glm::dvec3& angles, const glm::dvec3& reference) {
  const double pi = 3.14159265358979323846;
  const glm::dvec3 branches[2] = {angles, {angles[0] + pi, pi - angles[1], angles[2] + pi}};
  glm::dvec3 best(0.0);
  double best_distance = INFINITY;
  for (const glm::dvec3& branch : branches) {
    glm::dvec3 near;
    double distance = 0.0;
    for (int k = 0; k < 3; ++k) {
      near[k] = nearest_turn(branch[k], reference[k]);
      distance += std::abs(near[k] - reference[k]);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = near;
    }
  }
  return best;
}

// Each Euler joint's angles as the set nearest those it started from: the iterations may wander
// (a root that jumps far turns on the way) and come back by the other set, which would be a flip
// from the frame before.
void IkSolver::keep_euler_branches(std::span<const double> start, std::span<double> phi) const {
  for (const EulerJoint& euler : euler_joints_) {
    glm::dvec3 angles, reference;
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      angles[k] = euler.coefficient[kk] * phi[euler.dof[kk]];
      reference[k] = euler.coefficient[kk] * start[euler.dof[kk]];
    }
    const glm::dvec3 best = nearest_euler(angles, reference);
    for (std::size_t k = 0; k < 3; ++k) phi[euler.dof[k]] = best[static_cast<int>(k)] / euler.coefficient[k];
  }
}

}  // namespace posec
