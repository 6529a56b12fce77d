// The IK solver against answers known without it: a 7-DoF arm's random in-limit poses (targets from
// closed-form matrices written here, Rz/Ry products), the analytic closest pose of a straight
// two-link arm and a far target, limits that stop a joint, orientation targets on quaternion and
// Euler ball joints of every joint type of the showcase, and the closed-form two-bone chain.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "posec/formats/skeleton_json.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/ik.hpp"
#include "posec/model/two_bone_ik.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

Skeleton sample(const std::string& name) {
  const auto path = test::source_dir() / "samples" / name;
  return read_skeleton_json(test::read_text(path), path.filename().string());
}

Skeleton from_json(const std::string& text) { return read_skeleton_json(text, "test.skeleton.json"); }

std::uint32_t joint(const Skeleton& skeleton, const std::string& name) { return *skeleton.find_joint(name); }

std::vector<Affine> world_of(const Skeleton& skeleton, std::span<const double> phi) {
  std::vector<Affine> world(skeleton.joint_count());
  evaluate_pose(skeleton, phi, world);
  return world;
}

// The arm7 tool's position in closed form: T(0,0,0.34)·Rz(q1)·Ry(q2)·T(0,0,0.2)·Rz(q3)·T(0,0,0.2)·
// Ry(q4)·T(0,0,0.2)·Rz(q5)·T(0,0,0.2)·Ry(q6)·Rz(q7)·(0,0,0.126).
glm::dvec3 arm7_tool(const std::vector<double>& q) {
  auto rz = [](double t) { return glm::dmat3(std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1); };
  auto ry = [](double t) { return glm::dmat3(std::cos(t), 0, -std::sin(t), 0, 1, 0, std::sin(t), 0, std::cos(t)); };
  const glm::dvec3 up(0.0, 0.0, 0.2);
  glm::dvec3 p(0.0, 0.0, 0.126);
  p = rz(q[6]) * p;
  p = ry(q[5]) * p;
  p = rz(q[4]) * (up + p);
  p = ry(q[3]) * (up + p);
  p = rz(q[2]) * (up + p);
  p = up + p;
  p = ry(q[1]) * p;
  p = rz(q[0]) * p;
  return glm::dvec3(0.0, 0.0, 0.34) + p;
}

TEST(Ik, Arm7RandomReachableTargetsAreReachedWithinLimits) {
  const Skeleton arm = sample("arm7/arm7.skeleton.json");
  IkEffector tool;
  tool.joint = joint(arm, "tool");
  IkSettings settings;
  settings.position_tolerance = 1e-9;
  IkSolver solver(arm, {tool}, settings);
  std::mt19937_64 rng(7);
  int solved = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> q(7);
    for (std::size_t d = 0; d < 7; ++d) {
      const Limits& limits = *arm.dofs()[d].limits;
      q[d] = std::uniform_real_distribution<double>(limits.min, limits.max)(rng);
    }
    IkGoal goal;
    goal.position = arm7_tool(q);
    std::vector<double> phi = arm.rest_pose();
    const IkResult result = solver.solve(std::span<const IkGoal>(&goal, 1), phi);
    // Reached as the closed form sees it, not only as the solver says.
    const double miss = glm::length(arm7_tool(phi) - goal.position);
    EXPECT_EQ(result.converged, miss <= 1e-9 * 1.0001) << t;
    solved += miss <= 1e-9 ? 1 : 0;
    for (std::size_t d = 0; d < 7; ++d) {
      const Limits& limits = *arm.dofs()[d].limits;
      EXPECT_GE(phi[d], limits.min);
      EXPECT_LE(phi[d], limits.max);
    }
  }
  EXPECT_GE(solved, trials * 97 / 100);
}

TEST(Ik, RestartsLeaveALocalMinimum) {
  // From rest, this target leads into a constrained local minimum (three DoFs on their limits);
  // a restart from elsewhere within the limits reaches it, the same for the same seed.
  const Skeleton arm = sample("arm7/arm7.skeleton.json");
  IkEffector tool;
  tool.joint = joint(arm, "tool");
  IkGoal goal;
  goal.position = {-0.1246490555792156, 0.21149277602957484, -0.016794149262124997};
  IkSettings settings;
  settings.position_tolerance = 1e-9;
  std::vector<double> phi = arm.rest_pose();
  IkSolver plain(arm, {tool}, settings);
  EXPECT_FALSE(plain.solve(std::span<const IkGoal>(&goal, 1), phi).converged);
  settings.restarts = 8;
  IkSolver restarting(arm, {tool}, settings);
  std::vector<double> first = arm.rest_pose();
  std::vector<double> second = arm.rest_pose();
  EXPECT_TRUE(restarting.solve(std::span<const IkGoal>(&goal, 1), first, 42).converged);
  EXPECT_LT(glm::length(arm7_tool(first) - goal.position), 1e-9);
  (void)restarting.solve(std::span<const IkGoal>(&goal, 1), second, 42);
  EXPECT_EQ(first, second);
  for (std::size_t d = 0; d < 7; ++d) {
    EXPECT_GE(first[d], arm.dofs()[d].limits->min);
    EXPECT_LE(first[d], arm.dofs()[d].limits->max);
  }
}

Skeleton two_link(const std::string& elbow_limits) {
  return from_json(R"({"format": "posec-skeleton", "version": 1, "units": {"length": "m", "angle": "deg"},
    "joints": [
      {"name": "shoulder", "type": "hinge", "axis": "z"},
      {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "z", "offset": [1, 0, 0], "rest": {"angle": 20})" +
                   elbow_limits + R"(},
      {"name": "tip", "parent": "elbow", "type": "fixed", "offset": [1, 0, 0]}]})");
}

TEST(Ik, UnreachableTargetGivesTheAnalyticClosestPoseWithinLimits) {
  // The far target (5, 5): the arm points at it as straight as its elbow's limit lets it, 10°
  // bent, so the shoulder turns to 45° − 5°.
  const Skeleton arm = two_link(R"(, "limits": {"angle": [10, 150]})");
  IkEffector tip;
  tip.joint = joint(arm, "tip");
  IkSolver solver(arm, {tip});
  IkGoal goal;
  goal.position = {5.0, 5.0, 0.0};
  std::vector<double> phi = arm.rest_pose();
  const IkResult result = solver.solve(std::span<const IkGoal>(&goal, 1), phi);
  EXPECT_FALSE(result.converged);
  EXPECT_FALSE(result.effectors[0].reached);
  EXPECT_NEAR(phi[0], 40.0, 1e-5);
  EXPECT_EQ(phi[1], 10.0);  // at the limit exactly, never past it
  const double reach = 2.0 * std::cos(5.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(result.effectors[0].position_error, std::hypot(5.0, 5.0) - reach, 1e-9);
}

TEST(Ik, UnlimitedUnreachableTargetStraightensTheArm) {
  const Skeleton arm = two_link("");
  IkEffector tip;
  tip.joint = joint(arm, "tip");
  IkSolver solver(arm, {tip});
  IkGoal goal;
  goal.position = {0.0, -3.0, 0.0};
  std::vector<double> phi = arm.rest_pose();
  (void)solver.solve(std::span<const IkGoal>(&goal, 1), phi);
  EXPECT_NEAR(std::remainder(phi[0] + 90.0, 360.0), 0.0, 1e-5);
  EXPECT_NEAR(std::remainder(phi[1], 360.0), 0.0, 1e-5);
  for (const double v : phi) EXPECT_TRUE(std::isfinite(v));
}

TEST(Ik, LockedDofsDoNotMove) {
  const Skeleton arm = sample("arm7/arm7.skeleton.json");
  IkEffector tool;
  tool.joint = joint(arm, "tool");
  IkSettings settings;
  settings.movable.assign(arm.dof_count(), 1);
  settings.movable[0] = 0;  // shoulder_yaw
  IkSolver solver(arm, {tool}, settings);
  IkGoal goal;
  goal.position = arm7_tool({0.0, 0.6, 0.2, 0.9, 0.0, 0.3, 0.0});
  std::vector<double> phi = arm.rest_pose();
  const IkResult result = solver.solve(std::span<const IkGoal>(&goal, 1), phi);
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(phi[0], 0.0);
}

bool rotation_is_rigid(const Affine& w) {
  double worst = 0.0;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      double dot = 0.0;
      for (int r = 0; r < 3; ++r) dot += w(r, a) * w(r, b);
      worst = std::max(worst, std::abs(dot - (a == b ? 1.0 : 0.0)));
    }
  }
  return worst < 1e-12;
}

// Position targets for every joint of the showcase (every joint type, quaternion ball joints among
// them) from a random pose, solved from the rest pose, and orientation targets for those whose
// frames stay rigid (a frame that scales or shears has no one orientation to reach).
TEST(Ik, ShowcasePositionAndOrientationTargets) {
  const Skeleton showcase = sample("showcase/showcase.skeleton.json");
  std::mt19937_64 rng(3);
  std::vector<double> truth = test::random_pose(showcase, rng);
  // Not far from rest, so that one start leads to the pose (IK finds a pose, not every pose).
  const std::vector<double> rest = showcase.rest_pose();
  for (std::size_t d = 0; d < truth.size(); ++d) truth[d] = rest[d] + 0.3 * (truth[d] - rest[d]);
  for (const std::uint32_t q : showcase.quaternion_dofs()) {
    const double n = std::sqrt(truth[q] * truth[q] + truth[q + 1] * truth[q + 1] + truth[q + 2] * truth[q + 2] +
                               truth[q + 3] * truth[q + 3]);
    for (int k = 0; k < 4; ++k) truth[q + static_cast<std::uint32_t>(k)] /= n;
  }
  const std::vector<Affine> world = world_of(showcase, truth);
  std::vector<IkEffector> effectors;
  std::vector<IkGoal> goals;
  for (std::uint32_t j = 0; j < showcase.joint_count(); ++j) {
    IkEffector e;
    e.joint = j;
    e.orientation = rotation_is_rigid(world[j]);
    effectors.push_back(e);
    IkGoal g;
    g.position = origin(world[j]);
    glm::dmat3 r;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) r[b][a] = world[j](a, b);
    }
    for (int c = 0; c < 3; ++c) r[c] = glm::normalize(r[c]);
    g.orientation = glm::normalize(glm::quat_cast(r));
    goals.push_back(g);
  }
  IkSolver solver(showcase, effectors);
  std::vector<double> phi = rest;
  const IkResult result = solver.solve(goals, phi);
  EXPECT_TRUE(result.converged) << result.iterations;
  const std::vector<Affine> solved = world_of(showcase, phi);
  for (std::uint32_t j = 0; j < showcase.joint_count(); ++j) {
    EXPECT_LT(glm::length(origin(solved[j]) - goals[j].position), 1e-6) << showcase.joints()[j].name;
  }
  for (const std::uint32_t q : showcase.quaternion_dofs()) {
    EXPECT_NEAR(std::sqrt(phi[q] * phi[q] + phi[q + 1] * phi[q + 1] + phi[q + 2] * phi[q + 2] + phi[q + 3] * phi[q + 3]), 1.0,
                1e-12);
  }
}

TEST(Ik, EulerJointsThroughGimbalLock) {
  // A ball joint of zxy Euler angles turned to x = 90°: z and y turn about one axis there, and
  // angle columns lose a rank; the rotation increments do not.
  const Skeleton ball = from_json(R"({"format": "posec-skeleton", "version": 1, "units": {"length": "m", "angle": "deg"},
    "joints": [{"name": "root", "type": "ball", "rotation": "zxy"},
               {"name": "a", "parent": "root", "type": "fixed", "offset": [1, 0, 0]},
               {"name": "b", "parent": "root", "type": "fixed", "offset": [0, 1, 0]}]})");
  std::vector<IkEffector> effectors(2);
  effectors[0].joint = 1;
  effectors[1].joint = 2;
  for (const double x : {89.0, 90.0, 91.0}) {
    const std::vector<double> truth = {30.0, x, -20.0};
    const std::vector<Affine> world = world_of(ball, truth);
    std::vector<IkGoal> goals(2);
    goals[0].position = origin(world[1]);
    goals[1].position = origin(world[2]);
    std::vector<double> phi = {0.0, 80.0, 0.0};
    IkSolver solver(ball, effectors);
    const IkResult result = solver.solve(goals, phi);
    EXPECT_TRUE(result.converged) << x;
    EXPECT_LE(result.iterations, 12) << x;
  }
}

TEST(TwoBone, ReachesInOneSolveWithTheMiddleJointOnThePoleSide) {
  const Skeleton humanoid = sample("humanoid/humanoid.skeleton.json");
  TwoBoneJoints chain{joint(humanoid, "upperleg_l"), joint(humanoid, "lowerleg_l"), joint(humanoid, "foot_l"), {0.0, 0.0, 0.0}};
  TwoBoneSolver solver(humanoid, chain, 1e-12, true);
  const glm::dvec3 pole(0.09, 0.5, 2.0);  // in front: the knee bends forward
  for (const glm::dvec3 target : {glm::dvec3(0.15, 0.25, 0.2), glm::dvec3(0.09, 0.5, 0.3), glm::dvec3(-0.1, 0.3, -0.2)}) {
    std::vector<double> phi = humanoid.rest_pose();
    const TwoBoneResult result = solver.solve(target, pole, phi);
    EXPECT_TRUE(result.reached);
    const std::vector<Affine> world = world_of(humanoid, phi);
    EXPECT_LT(glm::length(origin(world[chain.tip]) - target), 1e-12);
    // The knee on the pole's side of the line from hip to target.
    const glm::dvec3 hip = origin(world[chain.root]);
    const glm::dvec3 line = glm::normalize(target - hip);
    const glm::dvec3 knee = origin(world[chain.mid]) - hip;
    const glm::dvec3 side = (pole - hip) - line * glm::dot(pole - hip, line);
    EXPECT_GT(glm::dot(knee - line * glm::dot(knee, line), side), 0.0);
    // The knee hinge within its limits (0°..150°).
    const std::size_t knee_dof = humanoid.joints()[chain.mid].first_dof;
    EXPECT_GE(phi[knee_dof], 0.0);
    EXPECT_LE(phi[knee_dof], 150.0);
  }
}

TEST(TwoBone, OutOfReachPointsTheStraightChainAtTheTarget) {
  const Skeleton humanoid = sample("humanoid/humanoid.skeleton.json");
  TwoBoneJoints chain{joint(humanoid, "upperleg_l"), joint(humanoid, "lowerleg_l"), joint(humanoid, "foot_l"), {0.0, 0.0, 0.0}};
  TwoBoneSolver solver(humanoid, chain, 1e-9, true);
  std::vector<double> phi = humanoid.rest_pose();
  const glm::dvec3 target(0.09, -1.0, 0.5);
  const TwoBoneResult result = solver.solve(target, {0.09, 0.5, 2.0}, phi);
  EXPECT_FALSE(result.reached);
  const std::vector<Affine> world = world_of(humanoid, phi);
  const glm::dvec3 hip = origin(world[chain.root]);
  const glm::dvec3 foot = origin(world[chain.tip]);
  EXPECT_NEAR(glm::length(foot - hip), 0.42 + 0.41, 1e-12);  // straight
  EXPECT_NEAR(glm::dot(glm::normalize(foot - hip), glm::normalize(target - hip)), 1.0, 1e-12);
  EXPECT_NEAR(result.distance, glm::length(target - hip) - 0.83, 1e-12);
}

TEST(TwoBone, RefusesChainsItCannotTurn) {
  const Skeleton arm = sample("arm/arm.skeleton.json");
  // The elbow's parent is a ball (fine), the hand is not the elbow's child.
  EXPECT_THROW(TwoBoneSolver(arm, {joint(arm, "shoulder"), joint(arm, "elbow"), joint(arm, "hand"), {}}, 1e-9, true),
               std::invalid_argument);
  const Skeleton line = two_link("");
  // A hinge root cannot aim the chain anywhere.
  EXPECT_THROW(TwoBoneSolver(line, {0, 1, 2, {}}, 1e-9, true), std::invalid_argument);
}

}  // namespace
}  // namespace posec
