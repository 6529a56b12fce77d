// Joint edits keep every remaining joint's world matrix: each edit is checked by evaluating the
// original and the edited skeleton on the same poses (the edited Φ gathered by edited_frames) and
// comparing joint by joint, by name, on the samples' skeletons (every joint type) with random poses
// within limits and on the real BVH files with their own frames. Then the refusals and the errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/joint_edits.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

constexpr double kRelative = 1e-12;

Skeleton sample(const std::string& path) {
  return read_skeleton_json(test::read_text(test::source_dir() / "samples" / path), path);
}

std::vector<std::string> sample_paths() {
  return {"arm/arm.skeleton.json", "humanoid/humanoid.skeleton.json", "showcase/showcase.skeleton.json"};
}

// What a joint of the original is called after strip_prefix and renames (the test's own reading of
// the rules, to match joints by name).
std::string edited_name(std::string name, const JointEdits& edits) {
  if (!edits.strip_prefix.empty() && name.starts_with(edits.strip_prefix)) {
    name = name.substr(edits.strip_prefix.size());
  }
  for (const auto& [from, to] : edits.renames) {
    if (from == name) return to;
  }
  return name;
}

double matrix_scale(const Affine& m) {
  double scale = 1.0;
  for (const double v : m.m) scale = std::max(scale, std::abs(v));
  return scale;
}

// Every joint of the edited skeleton has the world matrix its namesake has in the original, for
// each pose (rows of the original's Φ), through the scalar and the batched FK.
void expect_same_world(const Skeleton& original, const JointEdits& edits, const EditedSkeleton& edited,
                       std::span<const double> poses, std::size_t count) {
  std::map<std::string, std::size_t> original_of;
  for (std::size_t j = 0; j < original.joint_count(); ++j) {
    original_of[edited_name(original.joints()[j].name, edits)] = j;
  }
  FrameValues edited_poses;
  edited_frames(edited, poses, count, edited_poses);
  const Skeleton& after = edited.skeleton;
  std::vector<Affine> batched(count * after.joint_count());
  evaluate_poses(after, edited_poses, batched);
  std::vector<Affine> before(original.joint_count());
  std::vector<Affine> world(after.joint_count());
  for (std::size_t f = 0; f < count; ++f) {
    evaluate_pose(original, std::span(poses).subspan(f * original.dof_count(), original.dof_count()), before);
    evaluate_pose(after, std::span(edited_poses).subspan(f * after.dof_count(), after.dof_count()), world);
    for (std::size_t j = 0; j < after.joint_count(); ++j) {
      const std::string& name = after.joints()[j].name;
      const auto it = original_of.find(name);
      ASSERT_NE(it, original_of.end()) << "edited joint " << name << " has no original";
      const Affine& expected = before[it->second];
      const double tolerance = kRelative * matrix_scale(expected);
      for (int e = 0; e < 12; ++e) {
        ASSERT_NEAR(world[j].m[e], expected.m[e], tolerance) << "joint " << name << ", frame " << f << ", entry " << e;
        ASSERT_NEAR(batched[f * after.joint_count() + j].m[e], expected.m[e], 4 * tolerance)
            << "joint " << name << " (batched FK), frame " << f << ", entry " << e;
      }
    }
  }
}

// The edited rest pose, limits and kinds are the sources' own.
void expect_carried_dofs(const Skeleton& original, const EditedSkeleton& edited) {
  ASSERT_EQ(edited.dof_source.size(), edited.skeleton.dof_count());
  const std::vector<double> rest = edited.skeleton.rest_pose();
  for (std::size_t d = 0; d < rest.size(); ++d) {
    const Dof& source = original.dofs()[edited.dof_source[d]];
    const Dof& dof = edited.skeleton.dofs()[d];
    EXPECT_EQ(rest[d], source.rest) << dof.full_name;
    EXPECT_EQ(dof.kind, source.kind) << dof.full_name;
    ASSERT_EQ(dof.limits.has_value(), source.limits.has_value()) << dof.full_name;
    if (dof.limits) {
      EXPECT_EQ(dof.limits->min, source.limits->min) << dof.full_name;
      EXPECT_EQ(dof.limits->max, source.limits->max) << dof.full_name;
    }
  }
}

void check_edit_on_random_poses(const Skeleton& skeleton, const JointEdits& edits, std::uint64_t seed) {
  const EditedSkeleton edited = edit_joints(skeleton, edits);
  expect_carried_dofs(skeleton, edited);
  std::mt19937_64 rng(seed);
  constexpr std::size_t kPoses = 16;
  std::vector<double> poses = skeleton.rest_pose();
  for (std::size_t p = 1; p < kPoses; ++p) {
    const std::vector<double> pose = test::random_pose(skeleton, rng);
    poses.insert(poses.end(), pose.begin(), pose.end());
  }
  expect_same_world(skeleton, edits, edited, poses, kPoses);
}

std::string message_of(const Skeleton& skeleton, const JointEdits& edits) {
  try {
    (void)edit_joints(skeleton, edits);
  } catch (const InputError& error) {
    for (const Diagnostic& d : error.diagnostics()) {
      EXPECT_TRUE(d.file.empty() && d.line == 0 && !d.has_pointer) << d.to_string();
    }
    return error.what();
  }
  ADD_FAILURE() << "edit_joints did not throw";
  return {};
}

JointEdits drop(std::vector<std::string> names) {
  JointEdits edits;
  edits.drop = std::move(names);
  return edits;
}

JointEdits keep(std::vector<std::string> names) {
  JointEdits edits;
  edits.keep = std::move(names);
  return edits;
}

// The joints a showcase fold must refuse: the screw "drill" (pitch 0.1) can take no joint in.
bool folds_into_drill(const std::string& name, bool keeping) {
  return keeping ? name == "drill" : name == "wrist_quat";
}

TEST(JointEdits, DroppingAnyOneJointOfTheSamplesKeepsTheWorld) {
  for (const std::string& path : sample_paths()) {
    const Skeleton skeleton = sample(path);
    for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
      const std::string& name = skeleton.joints()[j].name;
      SCOPED_TRACE(path + ": drop " + name);
      if (folds_into_drill(name, false)) {
        const std::string message = message_of(skeleton, drop({name}));
        EXPECT_NE(message.find("cannot drop joint \"wrist_quat\": its child \"drill\""), std::string::npos) << message;
        EXPECT_NE(message.find("screw"), std::string::npos) << message;
        continue;
      }
      check_edit_on_random_poses(skeleton, drop({name}), j);
      EXPECT_EQ(edit_joints(skeleton, drop({name})).skeleton.joint_count(), skeleton.joint_count() - 1);
    }
  }
}

TEST(JointEdits, KeepingAnyOneSubtreeOfTheSamplesKeepsTheWorld) {
  for (const std::string& path : sample_paths()) {
    const Skeleton skeleton = sample(path);
    for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
      const std::string& name = skeleton.joints()[j].name;
      SCOPED_TRACE(path + ": keep " + name);
      if (folds_into_drill(name, true)) {
        const std::string message = message_of(skeleton, keep({name}));
        EXPECT_NE(message.find("above the kept joint \"drill\""), std::string::npos) << message;
        continue;
      }
      check_edit_on_random_poses(skeleton, keep({name}), 100 + j);
    }
  }
}

TEST(JointEdits, DroppingChainsFoldsSeveralJointsIntoOne) {
  const Skeleton humanoid = sample("humanoid/humanoid.skeleton.json");
  // hips, spine and chest fold into neck, both clavicles and both upper legs.
  check_edit_on_random_poses(humanoid, drop({"hips", "spine", "chest"}), 1);
  // Every joint with a child except the root: each leaf takes in its whole limb.
  JointEdits inner;
  std::vector<int> children(humanoid.joint_count(), 0);
  for (const Joint& joint : humanoid.joints()) {
    if (joint.parent >= 0) ++children[static_cast<std::size_t>(joint.parent)];
  }
  for (std::size_t j = 1; j < humanoid.joint_count(); ++j) {
    if (children[j] > 0) inner.drop.push_back(humanoid.joints()[j].name);
  }
  check_edit_on_random_poses(humanoid, inner, 2);
  // Keep and drop together: the left arm without its forearm, the chest above folded in.
  JointEdits arm = keep({"upperarm_l"});
  arm.drop = {"forearm_l", "head"};  // head lies outside the kept subtree: nothing more to do
  const EditedSkeleton edited = edit_joints(humanoid, arm);
  EXPECT_EQ(edited.skeleton.joint_count(), 2u);
  check_edit_on_random_poses(humanoid, arm, 3);
  // Kept subtrees inside kept subtrees, and the showcase's every type folded into its tip.
  check_edit_on_random_poses(humanoid, keep({"chest", "upperarm_r", "foot_l"}), 4);
  const Skeleton showcase = sample("showcase/showcase.skeleton.json");
  check_edit_on_random_poses(showcase, drop({"base", "slider", "carriage", "table", "stretch", "box3",
                                             "squash", "skew", "rig"}),
                             5);
  check_edit_on_random_poses(showcase, drop({"base", "turntable", "gimbal", "elbow_euler"}), 6);
}

TEST(JointEdits, FoldedDofsAreNamedAfterTheDroppedJoint) {
  const Skeleton humanoid = sample("humanoid/humanoid.skeleton.json");
  const EditedSkeleton edited = edit_joints(humanoid, drop({"spine"}));
  const Skeleton& s = edited.skeleton;
  const std::uint32_t chest = s.find_joint("chest").value();
  EXPECT_EQ(s.spec(chest).type, JointType::Custom);
  EXPECT_EQ(s.joints()[static_cast<std::size_t>(s.joints()[chest].parent)].name, "hips");
  std::vector<std::string> names;
  for (std::uint32_t d = 0; d < s.joints()[chest].dof_count; ++d) {
    const Dof& dof = s.dofs()[s.joints()[chest].first_dof + d];
    names.push_back(dof.full_name);
    EXPECT_EQ(humanoid.dofs()[edited.dof_source[s.joints()[chest].first_dof + d]].name,
              dof.name.starts_with("spine_") ? dof.name.substr(6) : dof.name);
  }
  for (const char* name : {"chest.spine_rx", "chest.spine_ry", "chest.spine_rz", "chest.rx", "chest.ry", "chest.rz"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  }
  // A name already taken in the child gets a number.
  const Skeleton clash = read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "joints": [
      {"name": "a", "type": "hinge", "axis": "z", "offset": [0, 1, 0]},
      {"name": "b", "parent": "a", "type": "custom", "offset": [1, 0, 0],
       "channels": [{"op": "rotate", "axis": "x", "name": "a_angle"}]}]})", "clash.json");
  const EditedSkeleton renamed = edit_joints(clash, drop({"a"}));
  EXPECT_TRUE(renamed.skeleton.find_dof("b.a_angle_2").has_value());
  EXPECT_TRUE(renamed.skeleton.find_dof("b.a_angle").has_value());
  check_edit_on_random_poses(clash, drop({"a"}), 7);
}

TEST(JointEdits, DroppingAJointThatOnlyTranslatesKeepsTheChildsType) {
  const Skeleton skeleton = read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "joints": [
      {"name": "root", "type": "ball", "rotation": "xyz", "offset": [0, 1, 0]},
      {"name": "mount", "parent": "root", "type": "fixed", "offset": [0.5, 0, 0]},
      {"name": "spacer", "parent": "mount", "type": "custom", "offset": [0, 0.25, 0],
       "channels": [{"op": "translate", "axis": [0, 0, 1], "value": 0.125}]},
      {"name": "elbow", "parent": "spacer", "type": "hinge", "axis": "x", "offset": [0, 0, 0.5],
       "limits": {"angle": [0, 150]}, "rest": {"angle": 10}}]})", "mount.json");
  const EditedSkeleton edited = edit_joints(skeleton, drop({"mount", "spacer"}));
  const std::uint32_t index = edited.skeleton.find_joint("elbow").value();
  const Joint& elbow = edited.skeleton.joints()[index];
  EXPECT_EQ(edited.skeleton.spec(index).type, JointType::Hinge);
  EXPECT_EQ(elbow.offset, glm::dvec3(0.5, 0.25, 0.625));
  EXPECT_EQ(edited.skeleton.spec(index).parent, "root");
  check_edit_on_random_poses(skeleton, drop({"mount", "spacer"}), 8);
}

TEST(JointEdits, BvhJointsUnderADroppedJointWithoutChannelsStayBvhJoints) {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Mount\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 0\n"
      "\t\tJOINT Head\n\t\t{\n\t\t\tOFFSET 0 5 2\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\t\tEnd Site\n\t\t\t{\n\t\t\t\tOFFSET 0 8 0\n\t\t\t}\n\t\t}\n\t}\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.1\n1 90 3 10 20 30 40 50 60\n-1 91 2 -10 -20 -30 -40 -50 -60\n";
  const BvhDocument document = read_bvh(text, "mount.bvh", {}, {});
  const JointEdits edits = drop({"Mount"});
  const EditedSkeleton edited = edit_joints(document.skeleton, edits);
  const Skeleton& s = edited.skeleton;
  const Joint& head = s.joints()[s.find_joint("Head").value()];
  EXPECT_EQ(s.spec(s.find_joint("Head").value()).channels.size(), 3u);
  EXPECT_EQ(head.offset, glm::dvec3(0, 15, 2));
  EXPECT_EQ(s.dofs()[head.first_dof].full_name, "Head.rz");
  expect_same_world(document.skeleton, edits, edited, document.clip.values, document.clip.frame_count());
}

TEST(JointEdits, RenamesAndPrefixFollowIntoDofNames) {
  const Skeleton humanoid = sample("humanoid/humanoid.skeleton.json");
  JointEdits edits;
  edits.renames = {{"spine", "chest"}, {"chest", "spine"}, {"hips", "pelvis"}};
  const EditedSkeleton edited = edit_joints(humanoid, edits);
  EXPECT_TRUE(edited.skeleton.find_dof("pelvis.tx").has_value());
  EXPECT_FALSE(edited.skeleton.find_joint("hips").has_value());
  EXPECT_EQ(edited.skeleton.joints()[1].name, "chest");  // the former spine, where it was
  check_edit_on_random_poses(humanoid, edits, 9);
  // Renames name joints after the prefix is stripped; keep and drop name them after renames.
  JointEdits prefixed;
  prefixed.strip_prefix = "upper";
  prefixed.renames = {{"arm_l", "shoulder_l"}};
  prefixed.drop = {"shoulder_l"};
  const EditedSkeleton stripped = edit_joints(humanoid, prefixed);
  EXPECT_TRUE(stripped.skeleton.find_joint("leg_r").has_value());
  EXPECT_FALSE(stripped.skeleton.find_joint("shoulder_l").has_value());
  EXPECT_TRUE(stripped.skeleton.find_dof("forearm_l.shoulder_l_rx").has_value());
  check_edit_on_random_poses(humanoid, prefixed, 10);
  // No edits: the skeleton as it was.
  const EditedSkeleton same = edit_joints(humanoid, JointEdits{});
  EXPECT_TRUE(JointEdits{}.empty());
  EXPECT_EQ(same.skeleton.dof_count(), humanoid.dof_count());
  for (std::size_t d = 0; d < same.dof_source.size(); ++d) EXPECT_EQ(same.dof_source[d], d);
}

TEST(JointEdits, ScrewsOfPitchZeroAndOrderableShearsFold) {
  const Skeleton skeleton = read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"},
    "joints": [
      {"name": "root", "type": "free", "rotation": "quaternion", "offset": [0, 1, 0]},
      {"name": "turn", "parent": "root", "type": "screw", "axis": [0, 1, 1], "pitch": 0, "offset": [0.1, 0, 0]},
      {"name": "skew", "parent": "turn", "type": "shear", "terms": ["xy", "yz", "zx"], "offset": [0, 0.2, 0]},
      {"name": "tip", "parent": "skew", "type": "fixed", "offset": [0, 0.3, 0.1]}]})", "fold.json");
  // "xy", "yz" and "zx" chain round: no order multiplies to the one shear.
  const std::string cycle = message_of(skeleton, drop({"skew"}));
  EXPECT_NE(cycle.find("cannot drop joint \"skew\": its shear terms \"xy\", \"yz\", \"zx\""), std::string::npos) << cycle;
  const Skeleton orderable = read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"},
    "joints": [
      {"name": "root", "type": "free", "rotation": "quaternion", "offset": [0, 1, 0]},
      {"name": "turn", "parent": "root", "type": "screw", "axis": [0, 1, 1], "pitch": 0, "offset": [0.1, 0, 0]},
      {"name": "skew", "parent": "turn", "type": "shear", "terms": ["xy", "yz", "xz"], "offset": [0, 0.2, 0]},
      {"name": "tip", "parent": "skew", "type": "fixed", "offset": [0, 0.3, 0.1]}]})", "fold.json");
  check_edit_on_random_poses(orderable, drop({"root", "turn", "skew"}), 11);
  check_edit_on_random_poses(orderable, drop({"turn"}), 12);
  check_edit_on_random_poses(orderable, keep({"tip"}), 13);
}

TEST(JointEdits, ErrorsSpeakOfJointsAndEdits) {
  const Skeleton humanoid = sample("humanoid/humanoid.skeleton.json");
  EXPECT_EQ(message_of(humanoid, drop({"hipz"})), "no joint named \"hipz\" to drop (did you mean \"hips\"?)");
  EXPECT_EQ(message_of(humanoid, keep({"nek"})), "no joint named \"nek\" to keep (did you mean \"neck\"?)");
  JointEdits edits;
  edits.renames = {{"spin", "torso"}};
  EXPECT_EQ(message_of(humanoid, edits), "no joint named \"spin\" to rename (did you mean \"spine\"?)");
  edits.renames = {{"spine", "chest"}};
  EXPECT_EQ(message_of(humanoid, edits), "renaming joint \"spine\" to \"chest\" clashes with the joint already named so");
  edits.renames = {{"spine", "torso"}, {"neck", "torso"}};
  EXPECT_EQ(message_of(humanoid, edits), "renaming joints \"spine\" and \"neck\" both to \"torso\"");
  edits.renames = {{"spine", "torso"}, {"spine", "back"}};
  EXPECT_EQ(message_of(humanoid, edits), "joint \"spine\" is renamed twice, to \"torso\" and to \"back\"");
  edits.renames = {{"spine", ""}};
  EXPECT_EQ(message_of(humanoid, edits), "joint \"spine\" cannot be renamed to an empty name");
  // Names after renames, and after the prefix is stripped.
  edits.renames = {{"spine", "torso"}};
  edits.drop = {"spine"};
  EXPECT_EQ(message_of(humanoid, edits), "no joint named \"spine\" to drop (it is renamed to \"torso\")");
  JointEdits prefixed;
  prefixed.strip_prefix = "upper";
  prefixed.drop = {"upperarm_l"};
  EXPECT_EQ(message_of(humanoid, prefixed),
            "no joint named \"upperarm_l\" to drop (the prefix \"upper\" is stripped first: did you mean \"arm_l\"?)");
  prefixed.drop.clear();
  prefixed.renames = {{"upperarm_l", "arm"}};
  EXPECT_EQ(message_of(humanoid, prefixed),
            "no joint named \"upperarm_l\" to rename (renames name joints without the prefix \"upper\": did "
            "you mean \"arm_l\"?)");
  // Nothing left.
  std::vector<std::string> all;
  for (const Joint& joint : humanoid.joints()) all.push_back(joint.name);
  EXPECT_EQ(message_of(humanoid, drop(all)), "dropping every joint leaves no skeleton");
  JointEdits nothing = keep({"toe_l", "toe_r"});
  nothing.drop = {"toe_l", "toe_r"};
  EXPECT_EQ(message_of(humanoid, nothing),
            "the joints dropped are all the kept subtrees hold, which leaves no skeleton");
  // Every unknown name at once.
  const std::string both = message_of(humanoid, drop({"hipz", "nek"}));
  EXPECT_NE(both.find("\"hipz\""), std::string::npos) << both;
  EXPECT_NE(both.find("\"nek\""), std::string::npos) << both;
}

TEST(JointEdits, StrippingAPrefixMustLeaveUniqueNames) {
  const Skeleton skeleton = read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "joints": [
      {"name": "rig:Hips", "type": "ball", "rotation": "zxy"},
      {"name": "Hips", "parent": "rig:Hips", "type": "fixed", "offset": [0, 1, 0]},
      {"name": "rig:", "parent": "Hips", "type": "fixed", "offset": [0, 1, 0]}]})", "prefix.json");
  JointEdits edits;
  edits.strip_prefix = "rig:";
  const std::string message = message_of(skeleton, edits);
  EXPECT_NE(message.find("stripping the prefix \"rig:\" gives joints \"rig:Hips\" and \"Hips\" the same name \"Hips\""),
            std::string::npos) << message;
  EXPECT_NE(message.find("stripping the prefix \"rig:\" from joint \"rig:\" leaves an empty name"), std::string::npos)
      << message;
}

TEST(JointEdits, ScrewsOfNonZeroPitchAreRefusedNotApproximated) {
  // Dropped together with the screw below them, the joints above it need no fold.
  const Skeleton showcase = sample("showcase/showcase.skeleton.json");
  check_edit_on_random_poses(showcase, drop({"drill", "wrist_quat", "elbow_euler"}), 16);
  const Skeleton screw = read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "joints": [
      {"name": "drill", "type": "screw", "axis": "z", "pitch": 0.5},
      {"name": "bit", "parent": "drill", "type": "fixed", "offset": [0, 0, 0.1]}]})", "screw.json");
  EXPECT_EQ(message_of(screw, drop({"drill"})),
            "cannot drop joint \"drill\": it is a screw joint of pitch 0.5, whose one DoF drives both its "
            "turn and its advance along the axis, which custom channels cannot express");
  check_edit_on_random_poses(screw, drop({"bit"}), 14);
}

TEST(JointEdits, EditedFramesIsAGatherBlockByBlock) {
  const Skeleton humanoid = sample("humanoid/humanoid.skeleton.json");
  const JointEdits edits = drop({"spine", "forearm_l"});
  const EditedSkeleton edited = edit_joints(humanoid, edits);
  std::mt19937_64 rng(15);
  constexpr std::size_t kFrames = 23;
  std::vector<double> clip;
  for (std::size_t f = 0; f < kFrames; ++f) {
    const std::vector<double> pose = test::random_pose(humanoid, rng);
    clip.insert(clip.end(), pose.begin(), pose.end());
  }
  FrameValues whole;
  edited_frames(edited, clip, kFrames, whole);
  ASSERT_EQ(whole.size(), kFrames * edited.skeleton.dof_count());
  // Blocks of 5 (the last short) give the same rows as the whole clip at once.
  FrameValues pieces;
  FrameValues block;
  for (std::size_t first = 0; first < kFrames; first += 5) {
    const std::size_t count = std::min<std::size_t>(5, kFrames - first);
    edited_frames(edited, std::span(clip).subspan(first * humanoid.dof_count()), count, block);
    pieces.insert(pieces.end(), block.begin(), block.end());
  }
  EXPECT_EQ(pieces, whole);
  // Each value is the source DoF's, by name.
  for (std::size_t d = 0; d < edited.skeleton.dof_count(); ++d) {
    EXPECT_EQ(whole[d], clip[edited.dof_source[d]]) << edited.skeleton.dofs()[d].full_name;
  }
  expect_same_world(humanoid, edits, edited, clip, kFrames);
  FrameValues out;
  EXPECT_THROW(edited_frames(edited, std::span(clip).first(10), 1, out), std::invalid_argument);
}

// Folded joints are plain custom joints: posec JSON writes them and reads them back the same.
TEST(JointEdits, EditedSkeletonsRoundTripThroughPosecJson) {
  const Skeleton showcase = sample("showcase/showcase.skeleton.json");
  const JointEdits edits = drop({"base", "turntable", "gimbal", "elbow_euler", "slider", "table", "skew"});
  const EditedSkeleton edited = edit_joints(showcase, edits);
  const Skeleton back = read_skeleton_json(write_skeleton_json(edited.skeleton), "edited.json");
  EditedSkeleton reread{back, edited.dof_source, edited.source_dof_count};
  check_edit_on_random_poses(showcase, edits, 17);
  std::mt19937_64 rng(18);
  std::vector<double> poses;
  for (int p = 0; p < 8; ++p) {
    const std::vector<double> pose = test::random_pose(showcase, rng);
    poses.insert(poses.end(), pose.begin(), pose.end());
  }
  expect_same_world(showcase, edits, reread, poses, 8);
}

// --- The real BVH files, with their own frames. ---

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

struct Picks {
  std::vector<std::string> first_child_of_root;
  std::vector<std::string> mid_spine;
  std::vector<std::string> limb;
};

// Joints to edit in a file whose names posec does not know in advance: the root's first child, a
// spine joint between others (or the middle of the longest chain), the first arm or leg joint with
// children (or the deepest joint with children).
Picks pick_joints(const Skeleton& s) {
  const std::size_t n = s.joint_count();
  std::vector<int> children(n, 0);
  std::vector<int> depth(n, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const std::int32_t p = s.joints()[j].parent;
    if (p >= 0) {
      ++children[static_cast<std::size_t>(p)];
      depth[j] = depth[static_cast<std::size_t>(p)] + 1;
    }
  }
  Picks picks;
  for (std::size_t j = 1; j < n && picks.first_child_of_root.empty(); ++j) {
    if (s.joints()[j].parent == 0) picks.first_child_of_root.push_back(s.joints()[j].name);
  }
  for (std::size_t j = 1; j < n && picks.mid_spine.empty(); ++j) {
    if (lower(s.joints()[j].name).find("spine") != std::string::npos && children[j] > 0) {
      picks.mid_spine.push_back(s.joints()[j].name);
    }
  }
  std::size_t deepest = 0;
  for (std::size_t j = 0; j < n; ++j) {
    if (depth[j] > depth[deepest]) deepest = j;
  }
  if (picks.mid_spine.empty() && depth[deepest] >= 2) {
    std::size_t j = deepest;
    for (int up = depth[deepest] / 2; up > 0; --up) j = static_cast<std::size_t>(s.joints()[j].parent);
    picks.mid_spine.push_back(s.joints()[j].name);
  }
  for (std::size_t j = 1; j < n && picks.limb.empty(); ++j) {
    const std::string name = lower(s.joints()[j].name);
    if ((name.find("arm") != std::string::npos || name.find("leg") != std::string::npos) && children[j] > 0) {
      picks.limb.push_back(s.joints()[j].name);
    }
  }
  if (picks.limb.empty()) {
    std::size_t best = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (children[j] > 0 && depth[j] > depth[best]) best = j;
    }
    picks.limb.push_back(s.joints()[best].name);
  }
  return picks;
}

// At most `limit` of the clip's frames, spread over it.
std::vector<double> some_frames(const Clip& clip, std::size_t limit, std::size_t& count) {
  count = std::min(limit, clip.frame_count());
  std::vector<double> values;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t f = count == 1 ? 0 : k * (clip.frame_count() - 1) / (count - 1);
    const auto frame = clip.frame(f);
    values.insert(values.end(), frame.begin(), frame.end());
  }
  return values;
}

TEST(JointEdits, RealBvhFilesKeepTheirWorldUnderEveryEdit) {
  const auto files = test::bvh_data_files();
  if (files.empty()) GTEST_SKIP() << "no BVH data folder (set POSEC_TEST_DATA)";
  BvhReadOptions options;
  options.trust_frame_data = true;  // one real file declares one frame fewer than it has
  std::size_t checked = 0;
  for (const auto& file : files) {
    SCOPED_TRACE(file.filename().string());
    const BvhDocument document = read_bvh(test::read_text(file), file.string(), options, {});
    const Skeleton& s = document.skeleton;
    std::size_t count = 0;
    const std::vector<double> frames = some_frames(document.clip, 24, count);
    if (count == 0) continue;
    const Picks picks = pick_joints(s);
    std::vector<JointEdits> edits;
    if (!picks.first_child_of_root.empty()) edits.push_back(drop(picks.first_child_of_root));
    if (!picks.mid_spine.empty()) edits.push_back(drop(picks.mid_spine));
    edits.push_back(keep(picks.limb));
    if (s.joint_count() > 1) edits.push_back(drop({s.joints()[0].name}));
    if (!picks.mid_spine.empty()) {
      JointEdits both = keep(picks.limb);
      both.keep.push_back(picks.mid_spine[0]);
      both.drop = picks.limb;
      edits.push_back(both);
    }
    // A mixamo rig without its prefix, its spine gone.
    if (s.joints()[0].name.starts_with("mixamorig:")) {
      JointEdits mixamo;
      mixamo.strip_prefix = "mixamorig:";
      mixamo.drop = {"Spine1"};
      mixamo.renames = {{"Hips", "Pelvis"}};
      edits.push_back(mixamo);
    }
    for (const JointEdits& edit : edits) {
      SCOPED_TRACE("drop " + (edit.drop.empty() ? std::string("-") : edit.drop[0]) + ", keep " +
                   (edit.keep.empty() ? std::string("-") : edit.keep[0]));
      const EditedSkeleton edited = edit_joints(s, edit);
      expect_carried_dofs(s, edited);
      expect_same_world(s, edit, edited, frames, count);
      if (HasFatalFailure()) return;
      ++checked;
    }
  }
  EXPECT_GE(checked, 4 * files.size());
}

}  // namespace
}  // namespace posec
