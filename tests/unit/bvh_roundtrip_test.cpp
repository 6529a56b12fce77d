// Round trips through the BVH writer keep every world matrix: BVH → BVH and BVH → posec JSON → BVH
// on every real file in the test data, and non-BVH joints (quaternion, axis hinge, screw) written as
// Euler channels in every order.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include <glm/geometric.hpp>

#include "model/euler.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/joint_edits.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

namespace fs = std::filesystem;

std::vector<Affine> evaluate(const Skeleton& skeleton, const Clip& clip) {
  std::vector<Affine> world(clip.frame_count() * skeleton.joint_count());
  evaluate_clip(skeleton, clip, 0, clip.frame_count(), world, 1);
  return world;
}

// Diagonal of the bounding box of the joints' positions in frame 0.
double height(const std::vector<Affine>& world, std::size_t joints) {
  glm::dvec3 lo(1e300), hi(-1e300);
  for (std::size_t j = 0; j < joints; ++j) {
    for (int r = 0; r < 3; ++r) {
      lo[r] = std::min(lo[r], world[j](r, 3));
      hi[r] = std::max(hi[r], world[j](r, 3));
    }
  }
  return glm::length(hi - lo);
}

double max_difference(const std::vector<Affine>& a, const std::vector<Affine>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    for (int k = 0; k < 12; ++k) worst = std::max(worst, std::abs(a[i].m[k] - b[i].m[k]));
  }
  return worst;
}

class Scratch {
 public:
  Scratch() : dir_(fs::temp_directory_path() / ("posec-rt-" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~Scratch() { fs::remove_all(dir_); }
  [[nodiscard]] std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  fs::path dir_;
};

BvhDocument write_and_read_bvh(const Scratch& scratch, const Skeleton& skeleton, const Clip& clip,
                               const std::string& order) {
  const std::string path = scratch.path("rt.bvh");
  {
    OutputFile out(path);
    BvhWriteOptions options;
    options.euler_order = order;
    write_bvh(out, skeleton, clip, options);
    out.commit();
  }
  return read_bvh(test::read_text(path), path, {}, {});
}

TEST(BvhRoundTrip, EveryRealFileKeepsItsWorldMatrices) {
  const auto files = test::bvh_data_files();
  if (files.empty()) GTEST_SKIP() << "no BVH test data (set POSEC_TEST_DATA)";
  Scratch scratch;
  BvhReadOptions options;
  options.trust_frame_data = true;  // one real file declares one frame fewer than it has
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const BvhDocument original = read_bvh(test::read_text(file), file.string(), options, {});
    const auto expected = evaluate(original.skeleton, original.clip);
    const double tolerance = 1e-9 * height(expected, original.skeleton.joint_count());

    const BvhDocument direct = write_and_read_bvh(scratch, original.skeleton, original.clip, original.euler_order);
    EXPECT_LE(max_difference(expected, evaluate(direct.skeleton, direct.clip)), tolerance);

    // Through posec JSON: a skeleton file and a pose CSV, read back and written as BVH.
    {
      OutputFile skeleton_out(scratch.path("rt.skeleton.json"));
      skeleton_out.write(write_skeleton_json(original.skeleton));
      skeleton_out.commit();
      OutputFile pose_out(scratch.path("rt.pose.csv"));
      write_pose_csv(pose_out, original.skeleton, original.clip);
      pose_out.commit();
    }
    const Skeleton skeleton = read_skeleton_json(test::read_text(scratch.path("rt.skeleton.json")), "rt.skeleton.json");
    const Clip clip = read_pose_csv(test::read_text(scratch.path("rt.pose.csv")), "rt.pose.csv", skeleton, {}, {});
    EXPECT_LE(max_difference(expected, evaluate(skeleton, clip)), tolerance);
    // A CSV carries its frame rate in its time column, snapped to a whole number within 1e-4; a
    // single frame carries none.
    if (clip.frame_count() > 1) {
      EXPECT_NEAR(clip.rate.fps(), original.clip.rate.fps(), 1e-4);
    }
    const BvhDocument through_json = write_and_read_bvh(scratch, skeleton, clip, original.euler_order);
    EXPECT_LE(max_difference(expected, evaluate(through_json.skeleton, through_json.clip)), tolerance);
    EXPECT_EQ(through_json.skeleton.joint_count(), original.skeleton.joint_count());
  }
}

const char* kRigidJoints = R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "deg"},
  "joints": [
    {"name": "root", "type": "free", "rotation": "quaternion", "offset": [0, 1, 0]},
    {"name": "tilt", "parent": "root", "type": "hinge", "axis": [1, 2, 2], "offset": [0, 0.5, 0]},
    {"name": "drill", "parent": "tilt", "type": "screw", "axis": [0, 1, 1], "pitch": 0.2, "offset": [0.1, 0, 0]},
    {"name": "slide", "parent": "drill", "type": "prismatic", "axis": [1, 1, 0], "offset": [0, 0.3, 0]},
    {"name": "tip", "parent": "slide", "type": "fixed", "offset": [0, 0.2, 0]}]})";

TEST(BvhRoundTrip, NonBvhJointsBecomeEulerChannelsInEveryOrder) {
  const Skeleton skeleton = read_skeleton_json(kRigidJoints, "rigid.json");
  const Clip clip = read_pose_csv(
      "root.tx,root.qx,root.qy,root.qz,root.qw,tilt.angle,drill.angle,slide.t\n"
      "0,0,0,0,1,0,0,0\n"
      "0.5,0.2,0.3,-0.1,0.9,170,400,0.25\n"
      "-1,0.7,0,0.7,0.1,-175,-720,-0.5\n"
      "2,0,1,0,0,90,90,1\n",
      "rigid.csv", skeleton, {}, {});
  const auto expected = evaluate(skeleton, clip);
  Scratch scratch;
  for (const char* order : {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}) {
    SCOPED_TRACE(order);
    const BvhDocument doc = write_and_read_bvh(scratch, skeleton, clip, order);
    EXPECT_LE(max_difference(expected, evaluate(doc.skeleton, doc.clip)), 1e-9);
  }
}

// A constant translation after a rotation moves with it (the shape joint edits give a joint that
// takes in a dropped parent): the joint is written with position channels, not as a fixed OFFSET.
TEST(BvhRoundTrip, ConstantTranslationsAfterARotationAreWrittenAsPositions) {
  const Skeleton skeleton = read_skeleton_json(R"({"format": "posec-skeleton", "version": 1, "joints": [
      {"name": "root", "type": "ball", "rotation": "zxy", "offset": [0, 1, 0]},
      {"name": "folded", "parent": "root", "type": "custom", "offset": [0, 0.5, 0],
       "channels": ["rz", {"op": "translate", "axis": "y", "value": 0.25}, "rx"]},
      {"name": "tip", "parent": "folded", "type": "fixed", "offset": [0, 0.2, 0]}]})", "folded.json");
  const Clip clip = read_pose_csv("root.rx,root.ry,root.rz,folded.rz,folded.rx\n0,0,0,0,0\n10,20,30,40,50\n-60,5,-15,90,-30\n",
                                  "folded.csv", skeleton, {}, {});
  Scratch scratch;
  const BvhDocument doc = write_and_read_bvh(scratch, skeleton, clip, "zxy");
  EXPECT_LE(max_difference(evaluate(skeleton, clip), evaluate(doc.skeleton, doc.clip)), 1e-12);
}

TEST(BvhRoundTrip, RealFilesWithAJointDroppedKeepTheirWorldMatrices) {
  const auto files = test::bvh_data_files();
  if (files.empty()) GTEST_SKIP() << "no BVH data folder (set POSEC_TEST_DATA)";
  Scratch scratch;
  BvhReadOptions options;
  options.trust_frame_data = true;  // one real file declares one frame fewer than it has
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const BvhDocument original = read_bvh(test::read_text(file), file.string(), options, {});
    // The joint in the middle of the longest chain, which rotates and has a child that moves.
    const Skeleton& s = original.skeleton;
    std::vector<int> depth(s.joint_count(), 0);
    std::size_t deepest = 0;
    for (std::size_t j = 1; j < s.joint_count(); ++j) {
      depth[j] = depth[static_cast<std::size_t>(s.joints()[j].parent)] + 1;
      if (depth[j] > depth[deepest]) deepest = j;
    }
    if (depth[deepest] < 2) continue;
    std::size_t middle = deepest;
    for (int up = depth[deepest] / 2; up > 0; --up) middle = static_cast<std::size_t>(s.joints()[middle].parent);
    JointEdits edits;
    edits.drop = {s.joints()[middle].name};
    const EditedSkeleton edited = edit_joints(s, edits);
    Clip clip = original.clip;
    clip.dof_count = edited.skeleton.dof_count();
    edited_frames(edited, original.clip.values, original.clip.frame_count(), clip.values);
    const auto expected = evaluate(edited.skeleton, clip);
    const BvhDocument back = write_and_read_bvh(scratch, edited.skeleton, clip, original.euler_order);
    EXPECT_LE(max_difference(expected, evaluate(back.skeleton, back.clip)),
              1e-9 * height(expected, edited.skeleton.joint_count()));
  }
}

TEST(BvhRoundTrip, ScaleShearAndVolumeAreErrorsNamingTheJoint) {
  Scratch scratch;
  for (const char* type : {R"("scale", "axis": "x")", R"("scale3")", R"("volume", "axis": "y")",
                           R"("shear", "terms": ["xy"])"}) {
    const Skeleton skeleton = read_skeleton_json(
        std::string(R"({"format": "posec-skeleton", "version": 1, "joints": [{"name": "stretchy", "type": )") +
            type + "}]}",
        "s.json");
    Clip clip;
    clip.dof_count = skeleton.dof_count();
    clip.append_frame(skeleton.rest_pose());
    OutputFile out(scratch.path("s.bvh"));
    try {
      write_bvh(out, skeleton, clip, {});
      ADD_FAILURE() << type << " was written";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("joint \"stretchy\""), std::string::npos) << e.what();
    }
  }
}

TEST(Euler, DecompositionRecomposesForEveryOrder) {
  const double angles[][3] = {{10, 20, 30}, {-170, 85, 120}, {45, -89.999, 10}, {0, 90, 0}, {30, -90, 60}, {179, 0, -179}};
  for (const char* order : {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}) {
    for (const auto& a : angles) {
      SCOPED_TRACE(std::string(order) + " " + std::to_string(a[0]) + " " + std::to_string(a[1]));
      const std::string channels = std::string("[\"r") + order[0] + "\", \"r" + order[1] + "\", \"r" + order[2] + "\"]";
      const Skeleton skeleton = read_skeleton_json(
          R"({"format": "posec-skeleton", "version": 1, "joints": [{"name": "j", "type": "custom", "channels": )" +
              channels + "}]}",
          "e.json");
      // Φ in the skeleton's degrees; euler_from_matrix gives radians.
      const std::vector<double> phi = {a[0], a[1], a[2]};
      const Affine m = local_matrix(skeleton, 0, phi);
      const auto e = euler_from_matrix(m, order);
      const double to_degrees = 180.0 / std::numbers::pi;
      const Affine back = local_matrix(skeleton, 0, std::vector<double>{e[0] * to_degrees, e[1] * to_degrees, e[2] * to_degrees});
      for (int k = 0; k < 12; ++k) EXPECT_NEAR(back.m[k], m.m[k], 1e-12) << k;
    }
  }
}

TEST(Euler, NearestTurnUnwraps) {
  EXPECT_NEAR(nearest_turn(-3.1, 3.1), -3.1 + 2 * std::numbers::pi, 1e-15);
  EXPECT_NEAR(nearest_turn(0.5, 0.4), 0.5, 1e-15);
  EXPECT_NEAR(nearest_turn(0.5, 13.0), 0.5 + 4 * std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace posec
