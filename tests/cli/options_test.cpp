// One meaning for each option, and nonsense refused with a readable message: --fps relabels every
// input and --resample resamples any; numbers are finite and in the readers' ranges; options that
// contradict the output or do nothing to it are refused or warned of.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// 5 frames at 100 fps: the root moves 1 along x a frame, the child turns 10° about z a frame.
const char* kClip =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Arm\n\t{\n\t\tOFFSET 10 0 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 5 0 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 5\nFrame Time: 0.01\n"
    "0 90 0 0 0 0 0 0 0\n1 90 0 0 0 0 10 0 0\n2 90 0 0 0 0 20 0 0\n3 90 0 0 0 0 30 0 0\n4 90 0 0 0 0 40 0 0\n";

// The frame and time columns of a world CSV's last row.
std::string last_frame(const std::string& csv) {
  const auto rows = parse_csv(csv);
  return rows.back()[0] + "," + rows.back()[1];
}

TEST_F(Cli, FpsRelabelsEveryInputAndResampleResamplesAny) {
  write_file(dir_ / "clip.bvh", kClip);
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "clip.glb"}).status, 0);
  // --fps keeps every frame, glTF included (it used to resample a glTF and drop its last frame).
  for (const char* input : {"clip.bvh", "clip.glb"}) {
    SCOPED_TRACE(input);
    const Result run = posec({"convert", input, "-o", "-", "--to", "csv", "--fps", "25"});
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(last_frame(run.out), "4,0.16");
  }
  // --resample 50: every other frame, the last kept on the grid, from any input.
  for (const char* input : {"clip.bvh", "clip.glb"}) {
    SCOPED_TRACE(input);
    const Result run = posec({"convert", input, "-o", "-", "--to", "csv", "--csv", "positions", "--resample", "50"});
    ASSERT_EQ(run.status, 0) << run.err;
    EXPECT_EQ(last_frame(run.out), "2,0.04");
  }
  // Between frames, rotations are slerped and the rest interpolated: at 400 fps, frame 2 is halfway
  // between the first two.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "fine.bvh", "--resample", "200"}).status, 0);
  const std::string fine = slurp(dir_ / "fine.bvh");
  EXPECT_NE(fine.find("Frames: 9\nFrame Time: 0.005\n"), std::string::npos) << fine;
  EXPECT_NE(fine.find("\n0.5 90 0 0 0 0 5 0 0\n"), std::string::npos) << fine;
  // Both: resampled, then relabelled.
  const Result both = posec({"convert", "clip.bvh", "-o", "-", "--to", "csv", "--resample", "50", "--fps", "10"});
  EXPECT_EQ(last_frame(both.out), "2,0.2");
  // A pose file relabelled and resampled the same way.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "c.skeleton.json", "--poses", "c.pose.json"}).status, 0);
  const Result pose = posec({"compile", "c.skeleton.json", "c.pose.json", "-o", "-", "--to", "csv", "--resample", "50"});
  EXPECT_EQ(last_frame(pose.out), "2,0.04");
}

TEST_F(Cli, NumericOptionsAreFiniteAndInRange) {
  write_file(dir_ / "clip.bvh", kClip);
  const std::vector<std::vector<std::string>> refused = {
      {"convert", "clip.bvh", "-o", "x.bvh", "--fps", "1e-300"},
      {"convert", "clip.bvh", "-o", "x.glb", "--fps", "1e300"},
      {"convert", "clip.bvh", "-o", "x.glb", "--fps", "nan"},
      {"convert", "clip.bvh", "-o", "x.glb", "--fps", "inf"},
      {"convert", "clip.bvh", "-o", "x.glb", "--fps", "-30"},
      {"convert", "clip.bvh", "-o", "x.glb", "--resample", "0"},
      {"convert", "clip.bvh", "-o", "x.glb", "--scale", "nan"},
      {"convert", "clip.bvh", "-o", "x.glb", "--bind-frame", "1.5"},
      {"convert", "clip.bvh", "-o", "x.csv", "--precision", "0"},
      {"diff", "clip.bvh", "clip.bvh", "--pos-tol", "nan"},
      {"diff", "clip.bvh", "clip.bvh", "--rot-tol", "-1"},
      {"diff", "clip.bvh", "clip.bvh", "--time-tol", "inf"},
  };
  for (const auto& args : refused) {
    SCOPED_TRACE(args[args.size() - 2] + " " + args.back());
    const Result run = posec(args);
    EXPECT_EQ(run.status, 2) << run.err;
    EXPECT_LT(run.err.size(), 200u) << run.err;  // ranges written readably, not in 300 digits
    EXPECT_NE(run.err.find("Run `posec " + args[0] + " --help` for usage."), std::string::npos) << run.err;
  }
  Result run = posec({"convert", "clip.bvh", "-o", "x.glb", "--fps", "-30"});
  EXPECT_EQ(run.err, "posec: error: --fps: -30 is outside 1e-06 to 1e+06\nRun `posec convert --help` for usage.\n");
  EXPECT_EQ(files(), std::vector<std::string>{"clip.bvh"});
  // The range's ends are taken, and read back.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "slow.bvh", "--fps", "1e-06"}).status, 0);
  run = posec({"convert", "slow.bvh", "-o", "x.csv"});
  EXPECT_EQ(run.status, 0) << run.err;
}

TEST_F(Cli, OptionsThatContradictOrDoNothingAreRefusedOrWarned) {
  write_file(dir_ / "clip.bvh", kClip);
  Result run = posec({"convert", "clip.bvh", "-o", "x.csv", "--to", "glb"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("x.csv: --to glb contradicts the name's .csv"), std::string::npos) << run.err;
  run = posec({"convert", "clip.bvh", "-o", "x.csv", "--up", "z", "--scale", "2", "--name", "W", "--mesh", "none",
               "--bind-frame", "1"});
  EXPECT_EQ(run.status, 0) << run.err;
  for (const char* option : {"--up", "--scale", "--name", "--mesh", "--bind-frame"}) {
    EXPECT_NE(run.err.find(std::string("posec: warning: ") + option + " applies to glTF output only; it has no effect on csv output"),
              std::string::npos)
        << option << ": " << run.err;
  }
  run = posec({"convert", "clip.bvh", "-o", "-", "--to", "json", "--poses", "-"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("-o and --poses would write two files into one"), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST_F(Cli, EulerOrderReexpressesBvhRotations) {
  write_file(dir_ / "clip.bvh", kClip);
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "xyz.bvh", "--euler-order", "xyz"}).status, 0);
  const std::string xyz = slurp(dir_ / "xyz.bvh");
  EXPECT_NE(xyz.find("CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation"), std::string::npos) << xyz;
  EXPECT_NE(xyz.find("CHANNELS 3 Xrotation Yrotation Zrotation"), std::string::npos) << xyz;
  EXPECT_EQ(xyz.find("Zrotation Xrotation"), std::string::npos) << xyz;
  const Result same = posec({"diff", "clip.bvh", "xyz.bvh"});
  EXPECT_EQ(same.status, 0) << same.out;
  // Without it, a BVH's channels stay as they are.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "kept.bvh"}).status, 0);
  EXPECT_NE(slurp(dir_ / "kept.bvh").find("CHANNELS 3 Zrotation Xrotation Yrotation"), std::string::npos);
}

}  // namespace
