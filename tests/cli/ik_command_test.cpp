// `posec ik`: exit statuses, its outputs in several formats, the report, the same bytes for any
// -j, the two-bone option, and every kind of bad target input: each a clear message with where
// and nothing written.
#include <cmath>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// Two hinges about z, 1 m each, the elbow limited to 10°..150°, and a fixed tip.
const char* kTwoLink = R"({"format": "posec-skeleton", "version": 1, "units": {"length": "m", "angle": "deg"},
  "joints": [{"name": "shoulder", "type": "hinge", "axis": "z"},
             {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "z", "offset": [1, 0, 0],
              "limits": {"angle": [10, 150]}, "rest": {"angle": 20}},
             {"name": "tip", "parent": "elbow", "type": "fixed", "offset": [1, 0, 0]}]})";

class Ik : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    write_file(dir_ / "arm.skeleton.json", kTwoLink);
  }
  // Position targets of every joint of a sample clip, as `compile --csv positions` writes them.
  void positions_of(const std::string& skeleton, const std::string& pose, const std::string& out) {
    const Result r = posec({"compile", sample(skeleton), sample(pose), "--csv", "positions", "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
  }
};

TEST_F(Ik, ReachedTargetsExitZeroAndReproduceThePositions) {
  positions_of("humanoid/humanoid.skeleton.json", "humanoid/walk.pose.csv", "P.csv");
  Result r = posec({"ik", sample("humanoid/humanoid.skeleton.json"), "P.csv", "-o", "fit.csv", "--csv", "positions"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  r = posec({"diff", "P.csv", "fit.csv"});
  EXPECT_EQ(r.status, 0) << r.out;
}

TEST_F(Ik, WritesEveryOutputFormat) {
  positions_of("arm/arm.skeleton.json", "arm/wave.pose.csv", "P.csv");
  for (const std::string out : {"fit.bvh", "fit.glb", "fit.gltf", "fit.csv"}) {
    const Result r = posec({"ik", sample("arm/arm.skeleton.json"), "P.csv", "-o", out});
    EXPECT_EQ(r.status, 0) << out << ": " << r.err;
    EXPECT_TRUE(fs::exists(dir_ / out)) << out;
  }
  const Result r = posec({"ik", sample("arm/arm.skeleton.json"), "P.csv", "-o", "fit.skeleton.json", "--poses", "fit.pose.csv"});
  EXPECT_EQ(r.status, 0) << r.err;
  const auto poses = parse_csv(slurp(dir_ / "fit.pose.csv"));
  EXPECT_EQ(poses.size(), 13u);  // the header and 12 frames
}

TEST_F(Ik, UnreachableTargetExitsOneWithTheClosestPoseAndAWarning) {
  write_file(dir_ / "far.csv", "frame,time,joint,x,y,z\n0,0,tip,5,5,0\n");
  const Result r = posec({"ik", "arm.skeleton.json", "far.csv", "-o", "out.skeleton.json", "--poses", "out.pose.csv",
                          "--report", "report.csv"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("1 target(s) in 1 of 1 frame(s) not reached"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("joint \"tip\" at frame 0"), std::string::npos) << r.err;
  const auto pose = parse_csv(slurp(dir_ / "out.pose.csv"));
  ASSERT_EQ(pose.size(), 2u);
  EXPECT_NEAR(std::stod(pose[1][1]), 40.0, 1e-5);  // the shoulder: 45° − 5°
  EXPECT_EQ(pose[1][2], "10");                      // the elbow at its limit
  const auto report = parse_csv(slurp(dir_ / "report.csv"));
  ASSERT_EQ(report.size(), 2u);
  EXPECT_EQ(report[0], (std::vector<std::string>{"frame", "joint", "position_error", "orientation_error", "iterations", "reached"}));
  EXPECT_EQ(report[1][1], "tip");
  EXPECT_EQ(report[1][5], "0");
}

TEST_F(Ik, ReportAsJson) {
  write_file(dir_ / "near.csv", "frame,time,joint,x,y,z\n0,0,tip,1,1,0\n1,0.5,tip,0,1.5,0\n");
  const Result r = posec({"ik", "arm.skeleton.json", "near.csv", "-o", "out.csv", "--report", "report.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string report = slurp(dir_ / "report.json");
  EXPECT_NE(report.find("\"format\":\"posec-ik-report\""), std::string::npos) << report;
  EXPECT_NE(report.find("{\"frame\":1,"), std::string::npos) << report;
  EXPECT_NE(report.find("\"reached\":true"), std::string::npos) << report;
  // Two frames 0.5 s apart: the clip is at 2 fps.
  const auto csv = parse_csv(slurp(dir_ / "out.csv"));
  EXPECT_EQ(csv.back()[1], "0.5");
}

TEST_F(Ik, SameBytesForAnyThreadCount) {
  positions_of("humanoid/humanoid.skeleton.json", "humanoid/walk.pose.csv", "P.csv");
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  for (const std::string& init : std::vector<std::string>{"rest", sample("humanoid/walk.pose.csv")}) {
    ASSERT_EQ(posec({"ik", skeleton, "P.csv", "--init", init, "-j", "1", "-o", "one.bvh"}).status, 0);
    ASSERT_EQ(posec({"ik", skeleton, "P.csv", "--init", init, "-j", "4", "-o", "four.bvh"}).status, 0);
    EXPECT_EQ(slurp(dir_ / "one.bvh"), slurp(dir_ / "four.bvh")) << init;
  }
}

TEST_F(Ik, TwoBoneChainFromTheCommandLine) {
  write_file(dir_ / "foot.csv", "frame,time,joint,x,y,z\n0,0,foot_l,0.15,0.25,0.2\n");
  const Result r = posec({"ik", sample("humanoid/humanoid.skeleton.json"), "foot.csv", "-o", "out.csv", "--csv", "positions",
                          "--two-bone", "upperleg_l,lowerleg_l,foot_l", "--pole", "0.09,0.5,2", "--report", "r.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  for (const auto& row : parse_csv(slurp(dir_ / "out.csv"))) {
    if (row.size() == 6 && row[2] == "foot_l") {
      EXPECT_NEAR(std::stod(row[3]), 0.15, 1e-12);
      EXPECT_NEAR(std::stod(row[4]), 0.25, 1e-12);
      EXPECT_NEAR(std::stod(row[5]), 0.2, 1e-12);
    }
  }
}

TEST_F(Ik, JsonTargetsWithOrientationsWeightsAndTolerances) {
  write_file(dir_ / "reach.json", R"({"format": "posec-ik-targets", "version": 1, "fps": 30,
    "effectors": [
      {"joint": "hand_l", "position": [[0.35, 1.0, 0.3], null, [0.45, 1.2, 0.25]], "tolerance": {"position": 1e-6}},
      {"joint": "foot_l", "position": [0.09, 0.1, 0.1], "orientation": [0, 0, 0, 1], "weight": {"orientation": 0.5}},
      {"joint": "head", "orientation": [0, 0.1305262, 0, 0.9914449]}]})");
  const Result r = posec({"ik", sample("humanoid/humanoid.skeleton.json"), "reach.json", "-o", "out.csv", "--report", "r.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = parse_csv(slurp(dir_ / "r.csv"));
  // Frame 1 has no hand target: two rows for it, three for the others.
  EXPECT_EQ(report.size(), 1u + 3 + 2 + 3);
}

struct BadInput {
  const char* name;
  const char* targets;
  const char* message;
};

class IkBadInput : public Ik, public ::testing::WithParamInterface<BadInput> {};

TEST_P(IkBadInput, ClearErrorExitTwoNothingWritten) {
  const BadInput& c = GetParam();
  const bool json = c.targets[0] == '{';
  const std::string name = json ? "targets.json" : "targets.csv";
  write_file(dir_ / name, c.targets);
  const Result r = posec({"ik", "arm.skeleton.json", name, "-o", "out.csv", "--report", "r.csv"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  EXPECT_EQ(r.err.rfind("posec: error: ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "r.csv"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, IkBadInput,
    ::testing::Values(
        BadInput{"UnknownJoint", "frame,time,joint,x,y,z\n0,0,tpi,1,1,0\n", "targets.csv:2: joint \"tpi\": no such joint in the skeleton (did you mean \"tip\"?)"},
        BadInput{"NaN", "frame,time,joint,x,y,z\n0,0,tip,nan,1,0\n", "targets.csv:2:9: coordinate is nan: targets must be finite"},
        BadInput{"Inf", "frame,time,joint,x,y,z\n0,0,tip,1,inf,0\n", "targets.csv:2:11: coordinate is inf: targets must be finite"},
        BadInput{"NotANumber", "frame,time,joint,x,y,z\n0,0,tip,1,x,0\n", "targets.csv:2:11: coordinate \"x\" is not a number"},
        BadInput{"Header", "frame,joint,x,y,z\n", "targets.csv:1:1: not a world CSV header"},
        BadInput{"FieldCount", "frame,time,joint,x,y,z\n0,0,tip,1,1\n", "targets.csv:2:1: 5 fields where the header has 6"},
        BadInput{"FramesOutOfOrder", "frame,time,joint,x,y,z\n1,0.1,tip,1,1,0\n0,0,tip,1,1,0\n", "rows must be in frame order"},
        BadInput{"TimesNotOneRate", "frame,time,joint,x,y,z\n0,0,tip,1,1,0\n1,0.1,tip,1,1,0\n2,0.35,tip,1,1,0\n",
                 "targets.csv:4:1: time 0.35 of frame 2 is not 0.2: a target file's times must be of one frame rate"},
        BadInput{"TwoTargetsOneFrame", "frame,time,joint,x,y,z\n0,0,tip,1,1,0\n0,0,tip,1,1,0\n", "has a second target in frame 0"},
        BadInput{"ZeroQuaternion", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tip", "orientation": [0, 0, 0, 0]}]})",
                 "targets.json: /effectors/0/orientation: a zero quaternion is no orientation"},
        BadInput{"WeightNotPositive", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tip", "position": [1, 1, 0], "weight": {"position": 0}}]})",
                 "targets.json: /effectors/0/weight/position: weight must be > 0"},
        BadInput{"ToleranceNotPositive", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tip", "position": [1, 1, 0], "tolerance": {"orientation": -1}}]})",
                 "/effectors/0/tolerance/orientation: tolerance must be > 0"},
        BadInput{"JsonUnknownJoint", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tpi", "position": [1, 1, 0]}]})",
                 "targets.json: /effectors/0/joint: joint \"tpi\": no such joint in the skeleton (did you mean \"tip\"?)"},
        BadInput{"JsonNaN", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tip", "position": [1, NaN, 0]}]})",
                 "targets.json:1:"},
        BadInput{"JsonFrameCounts", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tip", "position": [[1, 1, 0], [1, 1, 0]], "orientation": [[0, 0, 0, 1]]}]})",
                 "every per-frame target array must have one entry per frame"},
        BadInput{"JsonUnknownKey", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tip", "positon": [1, 1, 0]}]})",
                 "/effectors/0"},
        BadInput{"JsonNoTarget", R"({"format": "posec-ik-targets", "version": 1, "effectors": [{"joint": "tip"}]})",
                 "an effector needs a \"position\" or an \"orientation\" target"}),
    [](const ::testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

TEST_F(Ik, FramesWithoutTargetsKeepThePreviousPoseSaidOnce) {
  write_file(dir_ / "gaps.csv", "frame,time,joint,x,y,z\n0,0,tip,1,1,0\n3,0.1,tip,0,1.5,0\n");
  const Result r = posec({"ik", "arm.skeleton.json", "gaps.csv", "-o", "out.skeleton.json", "--poses", "out.pose.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("posec: warning: gaps.csv: 2 frame(s) have no targets; each keeps the pose of the frame before"), std::string::npos)
      << r.err;
  const auto pose = parse_csv(slurp(dir_ / "out.pose.csv"));
  ASSERT_EQ(pose.size(), 5u);
  EXPECT_EQ(pose[1][1], pose[2][1]);
  EXPECT_EQ(pose[2][1], pose[3][1]);
  EXPECT_EQ(pose[3][0], "0.06666666666666667");  // frame 2 at 30 fps (0.1 s / 3 frames)
}

TEST_F(Ik, TargetTimesMustAgreeWithTheStartClip) {
  write_file(dir_ / "start.pose.csv", "time,shoulder.angle,elbow.angle\n0,0,20\n0.5,0,20\n");
  write_file(dir_ / "t.csv", "frame,time,joint,x,y,z\n0,0,tip,1,1,0\n1,0.1,tip,1,1,0\n");
  const Result r = posec({"ik", "arm.skeleton.json", "t.csv", "--init", "start.pose.csv", "-o", "out.csv"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("t.csv:3:1: the targets are at 10 fps and the start clip at 2 fps"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.csv"));
}

TEST_F(Ik, OptionErrors) {
  write_file(dir_ / "t.csv", "frame,time,joint,x,y,z\n0,0,tip,1,1,0\n");
  Result r = posec({"ik", "arm.skeleton.json", "t.csv", "-o", "out.csv", "--effectors", "tpi"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--effectors \"tpi\": t.csv has no targets for it (did you mean \"tip\"?)"), std::string::npos) << r.err;
  r = posec({"ik", "arm.skeleton.json", "t.csv", "-o", "out.csv", "--lock", "elbw"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--lock \"elbw\": no such joint in the skeleton (did you mean \"elbow\"?)"), std::string::npos) << r.err;
  r = posec({"ik", "arm.skeleton.json", "t.csv", "-o", "out.csv", "--two-bone", "shoulder,elbow,tip"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--two-bone and --pole go in pairs"), std::string::npos) << r.err;
  r = posec({"ik", "arm.skeleton.json", "t.csv", "-o", "out.csv", "--two-bone", "shoulder,elbow,tip", "--pole", "0,1,0"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the root of a two-bone chain must turn every way"), std::string::npos) << r.err;
  r = posec({"ik", "arm.skeleton.json", "t.csv", "-o", "t.csv"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("the output would overwrite an input"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.csv"));
}

TEST_F(Ik, LockedJointsKeepTheirStart) {
  write_file(dir_ / "t.csv", "frame,time,joint,x,y,z\n0,0,tip,0.5,1.5,0\n");
  const Result r = posec({"ik", "arm.skeleton.json", "t.csv", "--lock", "elbow", "-o", "o.skeleton.json", "--poses", "o.pose.csv"});
  EXPECT_EQ(r.status, 1) << r.err;  // the shoulder alone cannot reach it
  const auto pose = parse_csv(slurp(dir_ / "o.pose.csv"));
  EXPECT_EQ(pose[1][2], "20");
}

}  // namespace
