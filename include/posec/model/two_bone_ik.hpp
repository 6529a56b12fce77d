// Two-bone IK in closed form (hip–knee–ankle, shoulder–elbow–wrist), as game engines offer it: the
// middle joint bends until the tip is as far from the root as the target (the law of cosines), the
// root then turns the tip onto the line to the target and twists about it to put the middle joint
// on the pole's side. Each joint's DoFs are then set to the rotation it needs: a hinge's angle
// directly (the bend is about its axis), a ball's (Euler angles or a quaternion) by a short solve
// of that joint's own DoFs to its orientation, exact to rounding.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "posec/model/fk.hpp"
#include "posec/model/ik.hpp"

namespace posec {

struct TwoBoneJoints {
  std::uint32_t root = 0;
  std::uint32_t mid = 0;
  std::uint32_t tip = 0;
  glm::dvec3 tip_point{0.0};  // the effector's point in the tip's frame
};

struct TwoBoneResult {
  bool reached = false;    // the tip within the tolerance of the target
  double distance = 0.0;   // from the tip to the target, after solving
};

class TwoBoneSolver {
 public:
  // Throws std::invalid_argument when mid is not a child of root or tip of mid, or when a joint
  // cannot rotate as the chain needs (the mid joint: a hinge or a ball; the root: a ball).
  TwoBoneSolver(const Skeleton& skeleton, TwoBoneJoints joints, double tolerance, bool respect_limits);

  // Sets the root's and middle joint's DoFs of phi and, given an orientation for the tip, the tip
  // joint's own rotation DoFs to turn it so; the rest of phi stays as it is.
  TwoBoneResult solve(const glm::dvec3& target, const glm::dvec3& pole, std::span<double> phi,
                      const glm::dquat* tip_orientation = nullptr);

 private:
  void bend(const glm::dvec3& target, const glm::dvec3& pole, std::span<double> phi);
  void aim(const glm::dvec3& target, const glm::dvec3& pole, std::span<double> phi);

  Skeleton skeleton_;
  TwoBoneJoints joints_;
  double tolerance_;
  bool respect_limits_;
  std::int32_t mid_hinge_ = -1;  // the middle joint's one angle DoF when it is a hinge
  double mid_hinge_radians_ = 1.0;  // radians per unit of that DoF
  glm::dvec3 mid_hinge_axis_{1.0, 0.0, 0.0};  // in the middle joint's frame
  IkSolver root_turn_;
  IkSolver mid_turn_;
  IkSolver tip_turn_;
  std::vector<Affine> world_;
};

}  // namespace posec
