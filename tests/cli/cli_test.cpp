// Runs the built `posec` as a user would and checks its outputs, messages and exit statuses.
// Expected world matrices come from tests/expected, made by the closed-form oracle
// (tests/oracle/closed_form_fk.py), never captured from posec itself.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// Same header, same frame/joint columns, every number within tolerance of the oracle's.
void expect_csv_near(const std::string& actual, const fs::path& expected_file, double tolerance) {
  const auto a = parse_csv(actual);
  const auto e = parse_csv(slurp(expected_file));
  ASSERT_EQ(a.size(), e.size()) << expected_file;
  ASSERT_FALSE(e.empty());
  EXPECT_EQ(a[0], e[0]) << "header";
  double worst = 0.0;
  for (std::size_t r = 1; r < e.size(); ++r) {
    ASSERT_EQ(a[r].size(), e[r].size()) << "row " << r;
    EXPECT_EQ(a[r][0], e[r][0]) << "frame, row " << r;
    EXPECT_EQ(a[r][2], e[r][2]) << "joint, row " << r;
    for (std::size_t c = 1; c < e[r].size(); ++c) {
      if (c == 2) continue;
      const double x = std::stod(a[r][c]);
      const double y = std::stod(e[r][c]);
      worst = std::max(worst, std::abs(x - y));
      EXPECT_NEAR(x, y, tolerance) << expected_file.filename() << " row " << r << " column " << c;
    }
  }
  ::testing::Test::RecordProperty("max_abs_difference", std::to_string(worst));
}

constexpr double kTolerance = 1e-12;

struct SampleCase {
  const char* skeleton;
  const char* pose;  // empty: rest pose
  const char* expected;
};

TEST_F(Cli, SamplesMatchTheClosedFormOracle) {
  const SampleCase cases[] = {
      {"arm/arm.skeleton.json", "arm/wave.pose.json", "arm_wave.world.csv"},
      {"arm/arm.skeleton.json", "arm/wave.pose.csv", "arm_wave.world.csv"},
      {"arm/arm.skeleton.json", "", "arm_rest.world.csv"},
      {"humanoid/humanoid.skeleton.json", "humanoid/walk.pose.json", "humanoid_walk.world.csv"},
      {"humanoid/humanoid.skeleton.json", "humanoid/walk.pose.csv", "humanoid_walk.world.csv"},
      {"showcase/showcase.skeleton.json", "showcase/sweep.pose.json", "showcase_sweep.world.csv"},
      {"showcase/showcase.skeleton.json", "showcase/sweep.pose.csv", "showcase_sweep.world.csv"},
      {"showcase/showcase.skeleton.json", "", "showcase_rest.world.csv"},
  };
  for (const SampleCase& c : cases) {
    SCOPED_TRACE(std::string(c.skeleton) + " " + c.pose);
    std::vector<std::string> args = {"compile", sample(c.skeleton)};
    if (*c.pose != '\0') args.push_back(sample(c.pose));
    args.insert(args.end(), {"-o", "out.csv"});
    const Result run = posec(args);
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(run.err, "");
    expect_csv_near(slurp(dir_ / "out.csv"), kSource / "tests/expected" / c.expected, kTolerance);
  }
}

TEST_F(Cli, PositionsLayoutAndStdout) {
  const Result run = posec({"compile", sample("humanoid/humanoid.skeleton.json"),
                         sample("humanoid/walk.pose.json"), "-o", "-", "--to", "csv", "--csv",
                         "positions"});
  ASSERT_EQ(run.status, 0) << run.err;
  expect_csv_near(run.out, kSource / "tests/expected/humanoid_walk.positions.csv", kTolerance);
}

TEST_F(Cli, PoseFromStdin) {
  const Result run = posec({"compile", sample("arm/arm.skeleton.json"), "-", "-o", "out.csv"},
                        slurp(kSource / "samples/arm/wave.pose.csv"));
  ASSERT_EQ(run.status, 0) << run.err;
  expect_csv_near(slurp(dir_ / "out.csv"), kSource / "tests/expected/arm_wave.world.csv", kTolerance);
}

TEST_F(Cli, SameBytesWhateverTheThreadCount) {
  const std::string skeleton = sample("showcase/showcase.skeleton.json");
  const std::string pose = sample("showcase/sweep.pose.json");
  ASSERT_EQ(posec({"compile", skeleton, pose, "-o", "a.csv", "-j", "1"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, pose, "-o", "b.csv", "-j", "2"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, pose, "-o", "c.csv"}).status, 0);
  EXPECT_EQ(slurp(dir_ / "a.csv"), slurp(dir_ / "b.csv"));
  EXPECT_EQ(slurp(dir_ / "a.csv"), slurp(dir_ / "c.csv"));
}

TEST_F(Cli, PrecisionAndNegativeZero) {
  const Result run = posec({"compile", sample("arm/arm.skeleton.json"), "-o", "-", "--to", "csv",
                         "--precision", "4"});
  ASSERT_EQ(run.status, 0) << run.err;
  // elbow at rest (10°): cos 10° = 0.98480775…, written with 4 significant digits.
  EXPECT_NE(run.out.find(",0.9848,-0.1736,1.1,"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("-0,"), std::string::npos) << "-0 must be written as 0";
}

TEST_F(Cli, LimitsClampWarnsOncePerDof) {
  const std::string pose = "frame,elbow.angle\n0,170\n1,160\n2,20\n";
  Result run = posec({"compile", sample("arm/arm.skeleton.json"), "-", "-o", "-", "--to", "csv",
                   "--csv", "positions"}, pose);
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err,
            "posec: warning: <stdin>: elbow.angle: 2 of 3 frames outside [0, 150] deg, clamped\n");
  run = posec({"compile", sample("arm/arm.skeleton.json"), "-", "-o", "out.csv", "--limits",
               "error"}, pose);
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("elbow.angle = 170 at frame 0 is outside its limits [0, 150] deg"),
            std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.csv"));
  run = posec({"compile", sample("arm/arm.skeleton.json"), "-", "-o", "-", "--to", "csv",
               "--quiet"}, pose);
  EXPECT_EQ(run.status, 0);
  EXPECT_EQ(run.err, "");
}

TEST_F(Cli, BadPoseFileNamesLineAndColumnAndLeavesNothing) {
  std::ofstream(dir_ / "bad.pose.csv") << "frame,elbow.angle\n0,45\n1,4x5\n";
  const Result run = posec({"compile", sample("arm/arm.skeleton.json"), "bad.pose.csv", "-o", "out.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "posec: error: bad.pose.csv:3:3: expected a number, got \"4x5\"\n");
  EXPECT_EQ(files(), std::vector<std::string>{"bad.pose.csv"});
}

TEST_F(Cli, ExistingOutputSurvivesAFailedRun) {
  std::ofstream(dir_ / "out.csv") << "precious";
  std::ofstream(dir_ / "bad.pose.csv") << "frame,elbow.angel\n0,45\n";
  const Result run = posec({"compile", sample("arm/arm.skeleton.json"), "bad.pose.csv", "-o", "out.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err,
            "posec: error: bad.pose.csv:1:7: unknown DoF \"elbow.angel\" (did you mean "
            "\"elbow.angle\"?)\n");
  EXPECT_EQ(slurp(dir_ / "out.csv"), "precious");
  EXPECT_EQ(files(), (std::vector<std::string>{"bad.pose.csv", "out.csv"}));
}

TEST_F(Cli, RefusesToOverwriteAnInput) {
  fs::copy_file(kSource / "samples/arm/wave.pose.csv", dir_ / "wave.csv");
  const std::string before = slurp(dir_ / "wave.csv");
  const Result run = posec({"compile", sample("arm/arm.skeleton.json"), "wave.csv", "-o", "wave.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("would overwrite an input"), std::string::npos) << run.err;
  EXPECT_EQ(slurp(dir_ / "wave.csv"), before);
}

TEST_F(Cli, BadSkeletonNamesThePointer) {
  std::ofstream(dir_ / "arm.skeleton.json")
      << R"({"format": "posec-skeleton", "version": 1, "joints": [)"
      << R"({"name": "a", "type": "fixed"}, {"name": "b", "parent": "a", "type": "fixed"},)"
      << R"({"name": "c", "parent": "b", "type": "fixed"}, {"name": "d", "type": "hindge"}]})";
  const Result run = posec({"compile", "arm.skeleton.json", "-o", "out.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "posec: error: arm.skeleton.json: /joints/3/type: unknown joint type "
                     "\"hindge\" (did you mean \"hinge\"?)\n");
  EXPECT_FALSE(fs::exists(dir_ / "out.csv"));
}

TEST_F(Cli, SyntaxErrorGivesLineAndColumn) {
  std::ofstream(dir_ / "s.json") << "{\n  \"format\": \"posec-skeleton\"\n  \"version\": 1\n}\n";
  const Result run = posec({"validate", "s.json"});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err.rfind("posec: error: s.json:3:3: syntax error", 0), 0u) << run.err;
}

TEST_F(Cli, UnknownOutputFormatAndMissingTo) {
  Result run = posec({"compile", sample("arm/arm.skeleton.json"), "-o", "out.xyz"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("unknown output format \"xyz\""), std::string::npos) << run.err;
  run = posec({"compile", sample("arm/arm.skeleton.json"), "-o", "-"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("needs --to"), std::string::npos) << run.err;
  EXPECT_EQ(files(), std::vector<std::string>{});
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(posec({}).status, 2);
  EXPECT_EQ(posec({"frobnicate"}).status, 2);
  const Result run = posec({"compile", sample("arm/arm.skeleton.json")});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("posec: error:"), std::string::npos);
}

TEST_F(Cli, HelpAndVersion) {
  Result run = posec({"--version"});
  EXPECT_EQ(run.status, 0);
  EXPECT_EQ(run.out.rfind("posec ", 0), 0u);
  for (const char* command : {"compile", "info", "validate"}) {
    run = posec({command, "--help"});
    EXPECT_EQ(run.status, 0) << command;
    EXPECT_NE(run.out.find("Examples:"), std::string::npos) << command;
    EXPECT_NE(run.out.find("Exit status"), std::string::npos) << command;
  }
  run = posec({"--help"});
  EXPECT_EQ(run.status, 0);
  EXPECT_NE(run.out.find("compile"), std::string::npos);
}

TEST_F(Cli, InfoShowsTreeLayoutAndProducts) {
  const Result run = posec({"info", sample("arm/arm.skeleton.json")});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("  shoulder  ball xyz"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("    elbow  hinge x"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("shoulder: L = T(offset)·Rz(rz)·Ry(ry)·Rx(rx)"), std::string::npos);
  EXPECT_NE(run.out.find("wrist: L = T(offset)·Ry(ry)·Rx(rx)"), std::string::npos);
  EXPECT_NE(run.out.find("3  elbow.angle  angle  10 deg  [0, 150]"), std::string::npos) << run.out;
  const Result json = posec({"info", "--json", sample("arm/arm.skeleton.json")});
  ASSERT_EQ(json.status, 0);
  EXPECT_NE(json.out.find("\"name\": \"elbow.angle\""), std::string::npos);
}

TEST_F(Cli, ValidateReportsEveryFile) {
  std::ofstream(dir_ / "bad1.json") << R"({"format": "posec-skeleton", "version": 2, "joints": []})";
  std::ofstream(dir_ / "bad2.pose.csv") << "frame,x\n0,nan\n";
  Result run = posec({"validate", sample("arm/arm.skeleton.json"), "bad1.json", "bad2.pose.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("bad1.json: /version: unsupported version 2"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("bad1.json: /joints: a skeleton needs at least one joint"), std::string::npos);
  EXPECT_NE(run.err.find("bad2.pose.csv:2:3: \"nan\" is not a finite number"), std::string::npos)
      << run.err;
  run = posec({"validate", "--skeleton", sample("arm/arm.skeleton.json"), sample("arm/wave.pose.json"),
               sample("arm/wave.pose.csv"), sample("arm/arm.skeleton.json")});
  EXPECT_EQ(run.status, 0) << run.err;
}

// validate -j N parses a long BVH's motion, a pose CSV's and a world CSV's rows on N threads: the
// same errors, in the same order, as on one.
TEST_F(Cli, ValidateGivesTheSameErrorsOnAnyNumberOfThreads) {
  {
    std::ofstream bvh(dir_ / "long.bvh");
    bvh << "HIERARCHY\nROOT hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
           "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION\nFrames: 30000\nFrame Time: 0.01\n";
    for (int f = 0; f < 30000; ++f) bvh << (f % 4999 == 7 ? "0.5 x 1.25\n" : "0.5 -0.75 1.25\n");
    std::ofstream pose(dir_ / "long.pose.csv");
    pose << "time,a.rx,b.ry\n";
    for (int f = 0; f < 60000; ++f) pose << f << "," << (f % 7001 == 3 ? "1.2.3" : "0.25") << ",-0.5\n";
    std::ofstream world(dir_ / "long.csv");
    world << "frame,time,joint,x,y,z\n";
    for (int f = 0; f < 90000; ++f) world << f << ",0.5,hips," << (f == 61234 ? "y" : "0.125") << ",1.5,-2.25\n";
  }
  const Result one = posec({"validate", "-j", "1", "long.bvh", "long.pose.csv", "long.csv"});
  EXPECT_EQ(one.status, 2);
  EXPECT_NE(one.err.find("long.bvh:21:5:"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("long.pose.csv:5:3:"), std::string::npos) << one.err;
  EXPECT_NE(one.err.find("long.csv:61236:"), std::string::npos) << one.err;
  for (const char* threads : {"2", "3"}) {
    const Result many = posec({"validate", "-j", threads, "long.bvh", "long.pose.csv", "long.csv"});
    EXPECT_EQ(many.status, 2);
    EXPECT_EQ(many.err, one.err) << threads << " threads";
  }
}

// validate tells a pose JSON from a skeleton by its top-level "format" alone, wherever it stands;
// errors after it are the pose reader's, at the same places a whole-document parse gives.
TEST_F(Cli, ValidateFindsAPoseFileByItsTopLevelFormat) {
  std::ofstream(dir_ / "late.json") << R"({"version": 1, "frames": [], "format": "posec-pose"})";
  std::ofstream(dir_ / "nested.json") << R"({"info": {"format": "posec-pose"}})";
  std::ofstream(dir_ / "broken.json") << "{\"format\": \"posec-pose\",\n  \"frames\": [1,]\n}\n";
  Result run = posec({"validate", "late.json"});  // read as a pose file
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("late.json: /frames: expected a non-empty array of frames"), std::string::npos) << run.err;
  run = posec({"validate", "nested.json"});  // read as a skeleton
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("nested.json: (document): missing required key \"joints\""), std::string::npos)
      << run.err;
  run = posec({"validate", "broken.json"});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err.rfind("posec: error: broken.json:2:16: syntax error", 0), 0u) << run.err;
}

const char* kSmallBvh =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.04\n"
    "0 90 0 0 0 0 0 0 0\n1 91 2 10 20 30 90 0 0\n2 92 4 -10 0 45 0 -30 170\n";

TEST_F(Cli, BvhCompilesItsOwnMotion) {
  std::ofstream(dir_ / "clip.bvh") << kSmallBvh;
  const Result run = posec({"compile", "clip.bvh", "-o", "-", "--to", "csv", "--csv", "positions"});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto rows = parse_csv(run.out);
  ASSERT_EQ(rows.size(), 1u + 3 * 3);
  EXPECT_EQ(rows[3][2], "Spine_end");
  // Frame 0: all rotations zero, root at (0, 90, 0): the end site is 15 above it.
  EXPECT_EQ(rows[3][4], "105");
  EXPECT_EQ(rows[4][1], "0.04");
  const Result dropped = posec({"compile", "clip.bvh", "--no-end-sites", "-o", "-", "--to", "csv", "--csv", "positions"});
  EXPECT_EQ(parse_csv(dropped.out).size(), 1u + 3 * 2);
}

TEST_F(Cli, BvhConvertsToPosecJsonAndBack) {
  std::ofstream(dir_ / "clip.bvh") << kSmallBvh;
  Result run = posec({"convert", "clip.bvh", "-o", "clip.skeleton.json", "--poses", "clip.pose.csv"});
  ASSERT_EQ(run.status, 0) << run.err;
  run = posec({"convert", "clip.skeleton.json", "clip.pose.csv", "-o", "back.bvh"});
  ASSERT_EQ(run.status, 0) << run.err;
  run = posec({"convert", "clip.bvh", "-o", "same.bvh"});
  ASSERT_EQ(run.status, 0) << run.err;
  const Result a = posec({"compile", "clip.bvh", "-o", "-", "--to", "csv"});
  const Result b = posec({"compile", "back.bvh", "-o", "-", "--to", "csv"});
  const Result c = posec({"compile", "same.bvh", "-o", "-", "--to", "csv"});
  const Result d = posec({"compile", "clip.skeleton.json", "clip.pose.csv", "-o", "-", "--to", "csv"});
  ASSERT_EQ(a.status, 0);
  // The same world matrices whichever way the clip went.
  for (const Result* other : {&b, &c, &d}) {
    const auto x = parse_csv(a.out);
    const auto y = parse_csv(other->out);
    ASSERT_EQ(x.size(), y.size());
    for (std::size_t r = 1; r < x.size(); ++r) {
      for (std::size_t k = 3; k < x[r].size(); ++k) EXPECT_NEAR(std::stod(x[r][k]), std::stod(y[r][k]), 1e-9);
    }
  }
  EXPECT_EQ(slurp(dir_ / "same.bvh").rfind("HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n", 0), 0u);
}

TEST_F(Cli, OtherPosesOnABvhSkeleton) {
  std::ofstream(dir_ / "clip.bvh") << kSmallBvh;
  std::ofstream(dir_ / "bend.pose.csv") << "Spine.rz\n90\n";
  const Result run = posec({"compile", "clip.bvh", "bend.pose.csv", "-o", "-", "--to", "csv", "--csv", "positions"});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto rows = parse_csv(run.out);
  ASSERT_EQ(rows.size(), 4u);
  // Hips at the rest value of its position channels (OFFSET), Spine bent 90° about Z.
  EXPECT_EQ(rows[1][4], "90");
  EXPECT_NEAR(std::stod(rows[3][3]), -5.0, 1e-12);
  EXPECT_NEAR(std::stod(rows[3][4]), 100.0, 1e-12);
}

TEST_F(Cli, BrokenBvhGivesLineAndColumn) {
  std::string text = kSmallBvh;
  text.replace(text.find("1 91 2"), 6, "1 9x 2");
  std::ofstream(dir_ / "bad.bvh") << text;
  const Result run = posec({"compile", "bad.bvh", "-o", "out.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "posec: error: bad.bvh:20:3: expected a number, got \"9x\"\n");
  EXPECT_FALSE(fs::exists(dir_ / "out.csv"));
}

TEST_F(Cli, FrameCountMismatchNeedsTrust) {
  std::string text = kSmallBvh;
  text.replace(text.find("Frames: 3"), 9, "Frames: 4");
  std::ofstream(dir_ / "short.bvh") << text;
  Result run = posec({"compile", "short.bvh", "-o", "out.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("short.bvh:17:1: \"Frames: 4\" but the file has 3 motion lines"), std::string::npos) << run.err;
  run = posec({"compile", "short.bvh", "--trust-frame-data", "-o", "out.csv"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("posec: warning: short.bvh:17: \"Frames: 4\" but the file has 3 motion lines"), std::string::npos) << run.err;
}

TEST_F(Cli, ScaleJointsCannotBeBvh) {
  const Result run = posec({"convert", sample("showcase/showcase.skeleton.json"), sample("showcase/sweep.pose.json"), "-o", "s.bvh"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("joint \"stretch\" (scale) scales or shears, which BVH cannot represent"), std::string::npos) << run.err;
  EXPECT_EQ(files(), std::vector<std::string>{});
}

TEST_F(Cli, DiffExitsZeroOneTwo) {
  const std::string golden = (kSource / "tests/expected/arm_wave.world.csv").string();
  Result run = posec({"diff", golden, (kSource / "tests/expected/arm_wave.world.csv").string()});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out.rfind("same: 12 frames, 4 joints", 0), 0u) << run.out;
  // A skeleton and its poses against the golden CSV, and the output of compile through stdin.
  run = posec({"diff", sample("arm/arm.skeleton.json"), golden, "--pose-a", sample("arm/wave.pose.json")});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  std::string csv = slurp(kSource / "tests/expected/arm_wave.world.csv");
  run = posec({"diff", golden, "-"}, csv);
  EXPECT_EQ(run.status, 0) << run.err;
  // One joint moved in one frame.
  const auto at = csv.find("\n5,");
  const auto row_end = csv.find('\n', at + 1);
  std::string row = csv.substr(at + 1, row_end - at - 1);
  const auto last_comma = row.rfind(",0,0,0,1");
  const auto m23 = row.rfind(',', last_comma - 1);
  row = row.substr(0, m23 + 1) + "9" + row.substr(last_comma);
  csv.replace(at + 1, row_end - at - 1, row);
  std::ofstream(dir_ / "moved.csv") << csv;
  run = posec({"diff", golden, "moved.csv"});
  EXPECT_EQ(run.status, 1) << run.err;
  EXPECT_EQ(run.out.rfind("different: 1 of 12 frames and 1 of 4 joints differ", 0), 0u) << run.out;
  EXPECT_NE(run.out.find("  shoulder  frame 5  position"), std::string::npos) << run.out;
  run = posec({"diff", golden, "moved.csv", "--json"});
  EXPECT_EQ(run.status, 1);
  EXPECT_NE(run.out.find("\"same\": false"), std::string::npos) << run.out;
  run = posec({"diff", golden, "moved.csv", "--pos-tol", "100"});
  EXPECT_EQ(run.status, 0) << run.out;
  run = posec({"diff", golden, "no-such-file.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("posec: error: no-such-file.csv: cannot open"), std::string::npos) << run.err;
}

TEST_F(Cli, DiffListsJointsOnOneSide) {
  std::ofstream(dir_ / "clip.bvh") << kSmallBvh;
  const Result run = posec({"diff", "clip.bvh", "clip.bvh", "--pos-tol", "0"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  // A BVH, not only a world CSV, can come from standard input: the input is opened once.
  const Result piped = posec({"diff", "-", "clip.bvh", "--pos-tol", "0"}, kSmallBvh);
  EXPECT_EQ(piped.status, 0) << piped.out << piped.err;
  std::ofstream(dir_ / "a.bvh") << kSmallBvh;
  const Result dropped = posec({"compile", "a.bvh", "--no-end-sites", "-o", "b.csv"});
  ASSERT_EQ(dropped.status, 0);
  const Result diff = posec({"diff", "a.bvh", "b.csv"});
  EXPECT_EQ(diff.status, 1);
  EXPECT_NE(diff.out.find("only in A: Spine_end"), std::string::npos) << diff.out;
}

TEST_F(Cli, BatchWritesWhatSingleRunsWrite) {
  std::ofstream(dir_ / "a.bvh") << kSmallBvh;
  std::string broken = kSmallBvh;
  broken.replace(broken.find("MOTION"), 6, "MOTIO");
  std::ofstream(dir_ / "b.bvh") << broken;
  std::ofstream(dir_ / "c.bvh") << kSmallBvh;
  Result run = posec({"convert", "a.bvh", "b.bvh", "c.bvh", "--out-dir", "out", "--to", "glb", "-j", "2"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("posec: error: b.bvh:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("posec: 2 of 3 written to out, 1 failed"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << "no progress bar on a pipe";
  EXPECT_TRUE(fs::exists(dir_ / "out/a.glb"));
  EXPECT_FALSE(fs::exists(dir_ / "out/b.glb"));
  EXPECT_TRUE(fs::exists(dir_ / "out/c.glb"));
  ASSERT_EQ(posec({"convert", "a.bvh", "-o", "single.glb"}).status, 0);
  EXPECT_EQ(slurp(dir_ / "single.glb"), slurp(dir_ / "out/a.glb"));
  run = posec({"convert", "b.bvh", "a.bvh", "--out-dir", "ff", "--to", "csv", "-j", "1", "--fail-fast"});
  EXPECT_EQ(run.status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "ff/a.csv"));
  EXPECT_NE(run.err.find("1 not started (--fail-fast)"), std::string::npos) << run.err;
  // compile SKELETON POSE… --out-dir: one output per pose file, CSV by default.
  run = posec({"compile", sample("arm/arm.skeleton.json"), sample("arm/wave.pose.csv"), "--out-dir", "poses", "-q"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err, "");
  expect_csv_near(slurp(dir_ / "poses/wave.pose.csv"), kSource / "tests/expected/arm_wave.world.csv", kTolerance);
}

TEST_F(Cli, DepfileListsEveryFileRead) {
  std::ofstream(dir_ / "a b.bvh") << kSmallBvh;
  Result run = posec({"convert", "a b.bvh", "-o", "out.glb", "--depfile", "out.d"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(slurp(dir_ / "out.d"), "out.glb: \\\n  a\\ b.bvh\n");
  run = posec({"compile", sample("arm/arm.skeleton.json"), sample("arm/wave.pose.csv"), "-o", "w.gltf", "--depfile"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(slurp(dir_ / "w.gltf.d"), "w.gltf w.bin: \\\n  " + sample("arm/arm.skeleton.json") + " \\\n  " +
                                          sample("arm/wave.pose.csv") + "\n");
  // A .gltf's external buffer is read too.
  run = posec({"convert", "w.gltf", "-o", "back.csv", "--depfile"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(slurp(dir_ / "back.csv.d").find("w.bin"), std::string::npos) << slurp(dir_ / "back.csv.d");
}

TEST_F(Cli, ProgressBarOnlyOnATerminal) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) not installed";
  std::ofstream(dir_ / "a.bvh") << kSmallBvh;
  std::ofstream(dir_ / "b.bvh") << kSmallBvh;
  const std::string command = "cd " + quote(dir_.string()) + " && script -qec " +
                              quote(quote(POSEC_BINARY) + " convert a.bvh b.bvh --out-dir tty --to csv") +
                              " /dev/null > tty.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string screen = slurp(dir_ / "tty.txt");
  EXPECT_NE(screen.find("2/2"), std::string::npos) << screen;
  EXPECT_NE(screen.find("\r"), std::string::npos) << screen;
  const std::string quiet = "cd " + quote(dir_.string()) + " && script -qec " +
                            quote(quote(POSEC_BINARY) + " -q convert a.bvh b.bvh --out-dir tty2 --to csv") +
                            " /dev/null > tty2.txt 2>&1";
  ASSERT_EQ(std::system(quiet.c_str()), 0);
  EXPECT_EQ(slurp(dir_ / "tty2.txt"), "");
}

TEST_F(Cli, GltfOutputs) {
  Result run = posec({"compile", sample("humanoid/humanoid.skeleton.json"), sample("humanoid/walk.pose.json"),
                      sample("humanoid/walk.pose.csv"), "-o", "walks.glb"});
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string glb = slurp(dir_ / "walks.glb");
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  EXPECT_NE(glb.find("\"generator\":\"posec "), std::string::npos);
  run = posec({"compile", sample("arm/arm.skeleton.json"), sample("arm/wave.pose.json"), "-o", "-", "--to", "gltf",
               "--buffers", "embed", "--name", "Wave"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("\"name\": \"Wave\""), std::string::npos);
  EXPECT_NE(run.out.find("data:application/octet-stream;base64,"), std::string::npos);
  run = posec({"compile", sample("showcase/showcase.skeleton.json"), sample("showcase/sweep.pose.json"), "-o", "s.glb",
               "--no-split"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("joint \"stretch\" is not translation·rotation·scale at frame 1 of sweep"), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "s.glb"));
}

TEST_F(Cli, LengthUnitConvertsOnOutput) {
  std::ofstream(dir_ / "clip.bvh") << kSmallBvh;
  const Result cm = posec({"compile", "clip.bvh", "-o", "-", "--to", "csv", "--csv", "positions"});
  const Result m = posec({"compile", "clip.bvh", "-o", "-", "--to", "csv", "--csv", "positions", "--length-unit", "m"});
  ASSERT_EQ(m.status, 0) << m.err;
  const auto a = parse_csv(cm.out);
  const auto b = parse_csv(m.out);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 1; r < a.size(); ++r) {
    for (std::size_t k = 3; k < 6; ++k) EXPECT_NEAR(std::stod(b[r][k]), std::stod(a[r][k]) * 0.01, 1e-12);
  }
  // The same through a BVH written in metres and a skeleton file that says so.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "m.skeleton.json", "--poses", "m.pose.json", "--length-unit", "m"}).status, 0);
  EXPECT_NE(slurp(dir_ / "m.skeleton.json").find("\"length\": \"m\""), std::string::npos);
  const Result back = posec({"diff", "clip.bvh", "m.skeleton.json", "--pose-b", "m.pose.json"});
  EXPECT_EQ(back.status, 0) << back.out << back.err;
}

TEST_F(Cli, GltfBytesDoNotDependOnThreads) {
  const std::string skeleton = sample("showcase/showcase.skeleton.json");
  const std::string pose = sample("showcase/sweep.pose.json");
  ASSERT_EQ(posec({"compile", skeleton, pose, "-o", "1.glb", "-j", "1"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, pose, "-o", "2.glb", "-j", "2"}).status, 0);
  ASSERT_EQ(posec({"compile", skeleton, pose, "-o", "7.glb", "-j", "7"}).status, 0);
  EXPECT_EQ(slurp(dir_ / "1.glb"), slurp(dir_ / "2.glb"));
  EXPECT_EQ(slurp(dir_ / "1.glb"), slurp(dir_ / "7.glb"));
}

}  // namespace
