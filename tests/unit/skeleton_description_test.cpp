// A skeleton's two forms: the description a file (or code) gives, and the immutable Skeleton built
// from it. Checked against closed forms (an offset rotated by a known hinge angle, lengths scaled by
// the ratio of two units) and against a round trip through a file written in the other unit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "posec/formats/skeleton_json.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/length_units.hpp"
#include "posec/model/skeleton.hpp"
#include "posec/model/skeleton_compare.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

SkeletonDescription arm_description() {
  SkeletonDescription arm{"arm", LengthUnit::Metre, AngleUnit::Degree, {}};
  JointSpec shoulder;
  shoulder.name = "shoulder";
  shoulder.type = JointType::Ball;
  arm.joints.push_back(shoulder);
  JointSpec elbow;
  elbow.name = "elbow";
  elbow.parent = "shoulder";
  elbow.type = JointType::Hinge;
  elbow.axis = Axis::coordinate(0);
  elbow.offset = {0.0, 0.3, 0.0};
  elbow.limits["angle"] = {0.0, 150.0};
  elbow.rest["angle"] = 90.0;
  arm.joints.push_back(elbow);
  JointSpec hand;
  hand.name = "hand";
  hand.parent = "elbow";
  hand.offset = {0.0, 0.25, 0.0};
  arm.joints.push_back(hand);
  return arm;
}

Skeleton showcase() {
  const auto path = test::source_dir() / "samples/showcase/showcase.skeleton.json";
  return read_skeleton_json(test::read_text(path), "showcase.skeleton.json");
}

TEST(SkeletonDescription, BuildsASkeletonThatKeepsIt) {
  Skeleton skeleton;
  ASSERT_TRUE(build_skeleton(arm_description(), skeleton).empty());
  ASSERT_EQ(skeleton.joint_count(), 3u);
  ASSERT_EQ(skeleton.dof_count(), 4u);
  EXPECT_EQ(skeleton.dofs()[3].full_name, "elbow.angle");
  EXPECT_EQ(skeleton.name(), "arm");
  EXPECT_EQ(skeleton.spec(1).limits.at("angle").max, 150.0);
  EXPECT_EQ(skeleton.description().joints.size(), 3u);

  // At rest the elbow is bent 90° about x: the hand's offset (0, 0.25, 0) turns into (0, 0, 0.25).
  std::vector<Affine> world(skeleton.joint_count());
  evaluate_pose(skeleton, skeleton.rest_pose(), world);
  EXPECT_NEAR(world[2](0, 3), 0.0, 1e-15);
  EXPECT_NEAR(world[2](1, 3), 0.3, 1e-15);
  EXPECT_NEAR(world[2](2, 3), 0.25, 1e-15);
}

TEST(SkeletonDescription, ProblemsNameTheJointAndField) {
  SkeletonDescription arm = arm_description();
  arm.joints[2].parent = "wrist";
  Skeleton skeleton;
  const std::vector<SpecProblem> problems = build_skeleton(arm, skeleton);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].joint, 2u);
  EXPECT_EQ(problems[0].field, "/parent");
  EXPECT_NE(problems[0].message.find("unknown parent \"wrist\""), std::string::npos) << problems[0].message;
}

TEST(Skeleton, CopiesShareWhatWasBuilt) {
  Skeleton skeleton;
  ASSERT_TRUE(build_skeleton(arm_description(), skeleton).empty());
  const Skeleton copy = skeleton;  // NOLINT(performance-unnecessary-copy-initialization): the point
  EXPECT_EQ(&copy.joints(), &skeleton.joints());
  EXPECT_EQ(&copy.description(), &skeleton.description());
  EXPECT_EQ(&copy.fk_plan(), &skeleton.fk_plan());
  EXPECT_EQ(skeleton.fk_plan().joint_count(), 3u);
  EXPECT_EQ(Skeleton().joint_count(), 0u);
}

TEST(WithLengthUnit, ScalesEveryLengthAndNothingElse) {
  const Skeleton metres = showcase();
  const Skeleton feet = with_length_unit(metres, LengthUnit::Foot);
  const double k = 1.0 / 0.3048;
  EXPECT_EQ(feet.length_unit(), LengthUnit::Foot);
  EXPECT_EQ(metres.length_unit(), LengthUnit::Metre);  // the original is untouched
  ASSERT_EQ(feet.joint_count(), metres.joint_count());
  for (std::size_t j = 0; j < metres.joint_count(); ++j) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(feet.joints()[j].offset[i], metres.joints()[j].offset[i] * k);
    }
  }
  for (std::size_t d = 0; d < metres.dof_count(); ++d) {
    const Dof& was = metres.dofs()[d];
    const Dof& now = feet.dofs()[d];
    const double factor = was.kind == DofKind::Length ? k : 1.0;
    EXPECT_DOUBLE_EQ(now.rest, was.rest * factor) << now.full_name;
    ASSERT_EQ(now.limits.has_value(), was.limits.has_value());
    if (was.limits) {
      EXPECT_DOUBLE_EQ(now.limits->max, was.limits->max * factor) << now.full_name;
    }
  }
  // Every world position scales by k, every rotation stays, at rest.
  std::vector<Affine> in_metres(metres.joint_count());
  std::vector<Affine> in_feet(feet.joint_count());
  evaluate_pose(metres, metres.rest_pose(), in_metres);
  evaluate_pose(feet, feet.rest_pose(), in_feet);
  for (std::size_t j = 0; j < metres.joint_count(); ++j) {
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(in_feet[j](r, 3), in_metres[j](r, 3) * k, 1e-12 * k) << metres.joints()[j].name;
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(in_feet[j](r, c), in_metres[j](r, c), 1e-12);
    }
  }
}

TEST(WithLengthUnit, IsWhatItsOwnFileReadsBackAs) {
  const Skeleton feet = with_length_unit(showcase(), LengthUnit::Foot);
  const Skeleton read_back = read_skeleton_json(write_skeleton_json(feet), "feet.skeleton.json");
  EXPECT_EQ(first_difference(feet, read_back), std::nullopt);
}

}  // namespace
}  // namespace posec
