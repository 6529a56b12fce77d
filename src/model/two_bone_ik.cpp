// Closed-form two-bone IK (two_bone_ik.hpp).
#include "posec/model/two_bone_ik.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <glm/gtc/quaternion.hpp>

namespace posec {

namespace {

glm::dvec3 turn_vector(const Affine& w, const glm::dvec3& v) {
  return {w.m[0] * v.x + w.m[1] * v.y + w.m[2] * v.z, w.m[4] * v.x + w.m[5] * v.y + w.m[6] * v.z,
          w.m[8] * v.x + w.m[9] * v.y + w.m[10] * v.z};
}

glm::dquat rotation_of(const Affine& w) {
  glm::dmat3 r;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) r[column][row] = w(row, column);
  }
  return glm::normalize(glm::quat_cast(r));
}

// The shortest rotation taking direction a onto direction b (unit vectors).
glm::dquat rotation_between(const glm::dvec3& a, const glm::dvec3& b) {
  const double c = glm::dot(a, b);
  if (c < -1.0 + 1e-15) {
    // Opposite: half a turn about any axis perpendicular to a.
    glm::dvec3 axis = glm::cross(a, glm::dvec3(1.0, 0.0, 0.0));
    if (glm::length(axis) < 1e-6) axis = glm::cross(a, glm::dvec3(0.0, 1.0, 0.0));
    return glm::angleAxis(std::numbers::pi, glm::normalize(axis));
  }
  const glm::dvec3 axis = glm::cross(a, b);
  return glm::normalize(glm::dquat(1.0 + c, axis.x, axis.y, axis.z));
}

// An IK solver that turns one joint, by its rotation DoFs alone, to a world orientation.
IkSolver joint_turner(const Skeleton& skeleton, std::uint32_t joint, bool respect_limits) {
  IkEffector effector;
  effector.joint = joint;
  effector.position = false;
  effector.orientation = true;
  effector.orientation_tolerance = 1e-13;
  IkSettings settings;
  settings.respect_limits = respect_limits;
  settings.max_iterations = 50;
  settings.movable.assign(skeleton.dof_count(), 0);
  const Joint& j = skeleton.joints()[joint];
  for (std::uint32_t d = j.first_dof; d < j.first_dof + j.dof_count; ++d) {
    const DofKind kind = skeleton.dofs()[d].kind;
    settings.movable[d] = kind == DofKind::Angle || kind == DofKind::QuaternionComponent ? 1 : 0;
  }
  return IkSolver(skeleton, {effector}, settings);
}

bool is_parent(const Skeleton& skeleton, std::uint32_t parent, std::uint32_t child) {
  return skeleton.joints()[child].parent == static_cast<std::int32_t>(parent);
}

// θ with |a − (b + R(u, θ)·v)| = d nearest to 0, or the θ that comes closest: with p = b − a,
// |p + R v|² = |p|² + |v|² + 2·(A cos θ + B sin θ + C).
double bend_angle(const glm::dvec3& p, const glm::dvec3& v, const glm::dvec3& u, double d, double low, double high) {
  const double uv = glm::dot(u, v);
  const double up = glm::dot(u, p);
  const double a = glm::dot(p, v) - uv * up;
  const double b = glm::dot(p, glm::cross(u, v));
  const double c = uv * up;
  const double r = std::hypot(a, b);
  if (r == 0.0) return 0.0;
  const double wanted = (d * d - glm::dot(p, p) - glm::dot(v, v)) / 2.0 - c;
  const double phase = std::atan2(b, a);
  const double spread = std::acos(std::clamp(wanted / r, -1.0, 1.0));
  double best = 0.0;
  double best_cost = INFINITY;
  for (const double candidate : {phase + spread, phase - spread}) {
    // The turn nearest to no turn, within the limits when it can be.
    const double turn = std::remainder(candidate, 2.0 * std::numbers::pi);
    const double kept = std::clamp(turn, low, high);
    const double cost = std::abs(kept - turn) * 1e6 + std::abs(kept);
    if (cost < best_cost) {
      best_cost = cost;
      best = kept;
    }
  }
  return best;
}

}  // namespace

TwoBoneSolver::TwoBoneSolver(const Skeleton& skeleton, TwoBoneJoints joints, double tolerance, bool respect_limits)
    : skeleton_(skeleton),
      joints_(joints),
      tolerance_(tolerance),
      respect_limits_(respect_limits),
      root_turn_(joint_turner(skeleton, joints.root, respect_limits)),
      mid_turn_(joint_turner(skeleton, joints.mid, respect_limits)),
      tip_turn_(joint_turner(skeleton, joints.tip, respect_limits)) {
  if (!is_parent(skeleton, joints.root, joints.mid) || !is_parent(skeleton, joints.mid, joints.tip)) {
    throw std::invalid_argument("a two-bone chain is a joint, its child and its grandchild");
  }
  auto rotation_dofs = [&](std::uint32_t joint) {
    const Joint& j = skeleton.joints()[joint];
    std::vector<std::uint32_t> dofs;
    for (std::uint32_t d = j.first_dof; d < j.first_dof + j.dof_count; ++d) {
      const DofKind kind = skeleton.dofs()[d].kind;
      if (kind == DofKind::Angle || kind == DofKind::QuaternionComponent) dofs.push_back(d);
    }
    return dofs;
  };
  if (rotation_dofs(joints.root).size() < 3) {
    throw std::invalid_argument("the root of a two-bone chain must turn every way (a ball joint: three angles or a quaternion)");
  }
  const std::vector<std::uint32_t> mid = rotation_dofs(joints.mid);
  const Joint& mid_joint = skeleton.joints()[joints.mid];
  if (mid.size() == 1) {
    // A hinge: the one rotation channel that reads the DoF gives the axis.
    for (std::uint32_t c = mid_joint.first_channel; c < mid_joint.first_channel + mid_joint.channel_count; ++c) {
      const Channel& ch = skeleton.channels()[c];
      if (ch.op == ChannelOp::Rotate && ch.dof == static_cast<std::int32_t>(mid.front())) {
        mid_hinge_ = ch.dof;
        mid_hinge_radians_ = ch.coefficient;
        mid_hinge_axis_ = ch.axis.direction;
      }
    }
    if (mid_hinge_ < 0 || mid_joint.channel_count != 1) {
      throw std::invalid_argument("the middle joint of a two-bone chain must be a hinge or a ball joint");
    }
  } else if (mid.size() < 3) {
    throw std::invalid_argument("the middle joint of a two-bone chain must be a hinge or a ball joint");
  }
  world_.resize(skeleton.joint_count());
}

// The middle joint bends so that the tip is as far from the root as the target (or as near as the
// bones and the hinge's limits allow).
void TwoBoneSolver::bend(const glm::dvec3& target, const glm::dvec3& pole, std::span<double> phi) {
  evaluate_pose(skeleton_, phi, world_);
  const glm::dvec3 a = origin(world_[joints_.root]);
  const glm::dvec3 b = origin(world_[joints_.mid]);
  const glm::dvec3 c = transform_point(world_[joints_.tip], joints_.tip_point);
  const double d = glm::length(target - a);
  if (mid_hinge_ >= 0) {
    const glm::dvec3 u = glm::normalize(turn_vector(world_[joints_.mid], mid_hinge_axis_));
    double low = -INFINITY, high = INFINITY;
    const auto dof = static_cast<std::size_t>(mid_hinge_);
    const std::optional<Limits>& limits = skeleton_.dofs()[dof].limits;
    if (respect_limits_ && limits) {
      // The turn from here that keeps the DoF within its limits, in radians (the coefficient may
      // be negative).
      const double x = (limits->min - phi[dof]) * mid_hinge_radians_;
      const double y = (limits->max - phi[dof]) * mid_hinge_radians_;
      low = std::min(x, y);
      high = std::max(x, y);
    }
    const double turn = bend_angle(b - a, c - b, u, d, low, high);
    phi[dof] += turn / mid_hinge_radians_;
    if (respect_limits_ && limits) phi[dof] = std::clamp(phi[dof], limits->min, limits->max);
    return;
  }
  // A ball: bend in the chain's plane, or in the plane of the root, the target and the pole when
  // the chain is straight.
  glm::dvec3 n = glm::cross(c - b, a - b);
  if (glm::length(n) < 1e-12 * std::max(1.0, glm::dot(c - a, c - a))) n = glm::cross(c - a, pole - a);
  if (glm::length(n) == 0.0) n = glm::cross(c - a, glm::dvec3(0.0, 0.0, 1.0));
  if (glm::length(n) == 0.0) n = glm::dvec3(1.0, 0.0, 0.0);
  n = glm::normalize(n);
  const double turn = bend_angle(b - a, c - b, n, d, -INFINITY, INFINITY);
  const glm::dquat wanted = glm::angleAxis(turn, n) * rotation_of(world_[joints_.mid]);
  IkGoal goal;
  goal.orientation = wanted;
  (void)mid_turn_.solve(std::span<const IkGoal>(&goal, 1), phi);
}

// The root turns the tip onto the line to the target, then about that line until the middle joint
// is on the pole's side.
void TwoBoneSolver::aim(const glm::dvec3& target, const glm::dvec3& pole, std::span<double> phi) {
  evaluate_pose(skeleton_, phi, world_);
  const glm::dvec3 a = origin(world_[joints_.root]);
  const glm::dvec3 b = origin(world_[joints_.mid]);
  const glm::dvec3 c = transform_point(world_[joints_.tip], joints_.tip_point);
  const glm::dvec3 to_tip = c - a;
  const glm::dvec3 to_target = target - a;
  if (glm::length(to_tip) == 0.0 || glm::length(to_target) == 0.0) return;
  const glm::dvec3 line = glm::normalize(to_target);
  const glm::dquat onto = rotation_between(glm::normalize(to_tip), line);
  const glm::dvec3 mid = onto * (b - a);
  // Both the middle joint and the pole seen across the line.
  const glm::dvec3 m = mid - line * glm::dot(mid, line);
  const glm::dvec3 q = (pole - a) - line * glm::dot(pole - a, line);
  glm::dquat twist(1.0, 0.0, 0.0, 0.0);
  if (glm::length(m) > 1e-12 * glm::length(b - a) && glm::length(q) > 0.0) {
    const double angle = std::atan2(glm::dot(glm::cross(m, q), line), glm::dot(m, q));
    twist = glm::angleAxis(angle, line);
  }
  IkGoal goal;
  goal.orientation = glm::normalize(twist * onto * rotation_of(world_[joints_.root]));
  (void)root_turn_.solve(std::span<const IkGoal>(&goal, 1), phi);
}

TwoBoneResult TwoBoneSolver::solve(const glm::dvec3& target, const glm::dvec3& pole, std::span<double> phi,
                                   const glm::dquat* tip_orientation) {
  bend(target, pole, phi);
  aim(target, pole, phi);
  if (tip_orientation != nullptr) {
    // The tip turns about its own origin: its position stays where the chain put it.
    IkGoal goal;
    goal.orientation = *tip_orientation;
    (void)tip_turn_.solve(std::span<const IkGoal>(&goal, 1), phi);
  }
  evaluate_pose(skeleton_, phi, world_);
  TwoBoneResult result;
  result.distance = glm::length(transform_point(world_[joints_.tip], joints_.tip_point) - target);
  result.reached = result.distance <= tolerance_;
  return result;
}

}  // namespace posec
