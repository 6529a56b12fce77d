// diff compares animations in time: frame times are part of what it compares, and a glTF (or,
// with --resample, any side) is evaluated at the other side's times. Its report says what it did
// not compare, prints both values of every offender, and lists every tolerance.
#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// A root that moves steadily along x with a child that turns steadily about z: linear in time, so
// that any rate of it, interpolated back, is the same animation.
std::string steady_clip(int frames, const std::string& frame_time) {
  std::string text =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Arm\n\t{\n\t\tOFFSET 10 0 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 5 0 0\n\t\t}\n\t}\n}\nMOTION\nFrames: " +
      std::to_string(frames) + "\nFrame Time: " + frame_time + "\n";
  for (int f = 0; f < frames; ++f) {
    text += std::to_string(0.5 * f) + " 90 0 0 0 0 " + std::to_string(2.0 * f) + " 0 0\n";
  }
  return text;
}

TEST_F(Cli, DiffComparesFrameTimes) {
  write_file(dir_ / "clip.bvh", steady_clip(9, "0.01"));
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "fps60.bvh", "--fps", "50"}).status, 0);
  Result run = posec({"diff", "clip.bvh", "fps60.bvh"});
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_NE(run.out.find("frame times differ in 8 frames"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("frame 8  time  A 0.08  B 0.16  difference 0.08 s"), std::string::npos) << run.out;
  // Two world CSVs whose time columns differ.
  ASSERT_EQ(posec({"compile", "clip.bvh", "-o", "a.csv"}).status, 0);
  ASSERT_EQ(posec({"compile", "fps60.bvh", "-o", "b.csv"}).status, 0);
  run = posec({"diff", "a.csv", "b.csv"});
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_NE(run.out.find("frame times differ"), std::string::npos) << run.out;
  // A generous --time-tol accepts them.
  run = posec({"diff", "a.csv", "b.csv", "--time-tol", "1"});
  EXPECT_EQ(run.status, 0) << run.out;
}

TEST_F(Cli, DiffEvaluatesAGltfAtTheOtherSidesTimes) {
  write_file(dir_ / "clip.bvh", steady_clip(9, "0.01"));
  // At 25 fps the glTF keeps every fourth frame; evaluated at 100 fps it is the same motion.
  const Result baked = posec({"convert", "clip.bvh", "-o", "c30.glb", "--resample", "25"});
  ASSERT_EQ(baked.status, 0) << baked.err;
  Result run = posec({"diff", "clip.bvh", "c30.glb"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("note: B (glTF) had 3 frames at 25 fps; evaluated at A's 9 frame times with its own samplers"),
            std::string::npos)
      << run.out;
  // The same the other way round: A is the glTF.
  run = posec({"diff", "c30.glb", "clip.bvh"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("note: A (glTF) had 3 frames"), std::string::npos) << run.out;
  // Two BVHs at different rates need --resample.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "c60.bvh", "--resample", "50"}).status, 0);
  EXPECT_EQ(posec({"diff", "clip.bvh", "c60.bvh"}).status, 1);
  run = posec({"diff", "clip.bvh", "c60.bvh", "--resample"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("evaluated at A's 9 frame times (slerp for rotations, linear otherwise)"), std::string::npos)
      << run.out;
  // A shorter clip held at its end is still a difference.
  write_file(dir_ / "short.bvh", steady_clip(5, "0.01"));
  ASSERT_EQ(posec({"convert", "short.bvh", "-o", "short.glb"}).status, 0);
  run = posec({"diff", "clip.bvh", "short.glb"});
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_NE(run.out.find("B ends at 0.04 s, A at 0.08 s"), std::string::npos) << run.out;
}

TEST_F(Cli, DiffSaysWhatItDidNotCompareAndPrintsBothValues) {
  write_file(dir_ / "clip.bvh", steady_clip(3, "0.04"));
  ASSERT_EQ(posec({"compile", "clip.bvh", "-o", "m.csv"}).status, 0);
  ASSERT_EQ(posec({"compile", "clip.bvh", "-o", "p.csv", "--csv", "positions"}).status, 0);
  Result run = posec({"diff", "m.csv", "p.csv"});
  EXPECT_EQ(run.status, 0) << run.out;
  EXPECT_NE(run.out.find("rotation not compared, scale not compared"), std::string::npos) << run.out;
  // A turned arm: both rotations are printed, as unit quaternions.
  std::string turned = steady_clip(3, "0.04");
  turned.replace(turned.rfind(" 4.000000 0 0\n"), 14, " 94 0 0\n");
  write_file(dir_ / "turned.bvh", turned);
  run = posec({"diff", "clip.bvh", "turned.bvh"});
  EXPECT_EQ(run.status, 1) << run.out;
  EXPECT_NE(run.out.find("Arm  frame 2  rotation  A (0, 0, 0.0348994967, 0.999390827)  B (0, 0, 0.731353702, 0.68199836)"),
            std::string::npos)
      << run.out;
  // JSON: values as number arrays, every tolerance listed.
  run = posec({"diff", "clip.bvh", "turned.bvh", "--json"});
  EXPECT_EQ(run.status, 1);
  const nlohmann::json report = nlohmann::json::parse(run.out);
  EXPECT_TRUE(report["worst"][0]["a"].is_array()) << run.out;
  EXPECT_TRUE(report["worst"][0]["a"][0].is_number()) << run.out;
  for (const char* key : {"position", "rotation_degrees", "scale_relative", "time_seconds"}) {
    EXPECT_TRUE(report["tolerances"].contains(key)) << key << " in " << run.out;
  }
  // Singular where there is one.
  write_file(dir_ / "one.bvh", steady_clip(1, "0.04"));
  run = posec({"diff", "one.bvh", "one.bvh"});
  EXPECT_NE(run.out.find("same: 1 frame, 3 joints"), std::string::npos) << run.out;
  ASSERT_EQ(posec({"compile", "one.bvh", "--no-end-sites", "-o", "cut.csv"}).status, 0);
  run = posec({"diff", "one.bvh", "cut.csv"});
  EXPECT_NE(run.out.find("; 1 joint only in A"), std::string::npos) << run.out;
}

// glTF stores float32: a root far from the origin under a skeleton a few centimetres tall is only
// as exact as float32's step there, which the default tolerance allows for a glTF side.
TEST_F(Cli, DiffAllowsFloat32StepsOnAGltfSide) {
  std::string far =
      "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      "\tJOINT Spine\n\t{\n\t\tOFFSET 0 1.3 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
      "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1.3 0\n\t\t}\n\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.04\n"
      "1460.123 12.7 -3.3 1.1 2.2 3.3 4.4 5.5 6.6\n1460.456 12.6 -3.2 1.2 2.3 3.4 4.5 5.6 6.7\n"
      "1460.789 12.5 -3.1 1.3 2.4 3.5 4.6 5.7 6.8\n";
  write_file(dir_ / "far.bvh", far);
  ASSERT_EQ(posec({"convert", "far.bvh", "-o", "far.glb"}).status, 0);
  Result run = posec({"diff", "far.bvh", "far.glb"});
  EXPECT_EQ(run.status, 0) << run.out;
  run = posec({"diff", "far.bvh", "far.glb", "--json"});
  EXPECT_EQ(nlohmann::json::parse(run.out)["tolerances"]["position_float32_steps"], 4) << run.out;
  run = posec({"diff", "--help"});
  EXPECT_NE(run.out.find("4 float32 steps"), std::string::npos) << run.out;
  for (const fs::path& file : real_bvh_files()) {
    if (file.filename() != "shadermotion_test.bvh") continue;
    ASSERT_EQ(posec({"convert", file.string(), "-o", "shader.glb"}).status, 0);
    run = posec({"diff", file.string(), "shader.glb"});
    EXPECT_EQ(run.status, 0) << run.out;
  }
}

TEST_F(Cli, DiffPicksAGltfAnimation) {
  write_file(dir_ / "walk.pose.csv", slurp(kSource / "samples/arm/wave.pose.csv"));
  write_file(dir_ / "rest.pose.csv", "frame,elbow.angle\n0,45\n");
  ASSERT_EQ(posec({"compile", sample("arm/arm.skeleton.json"), "walk.pose.csv", "rest.pose.csv", "-o", "two.glb"}).status, 0);
  Result run = posec({"diff", sample("arm/arm.skeleton.json"), "two.glb", "--pose-a", "rest.pose.csv", "--animation", "rest"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  run = posec({"diff", sample("arm/arm.skeleton.json"), "two.glb", "--pose-a", "rest.pose.csv", "--animation", "1"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  run = posec({"diff", sample("arm/arm.skeleton.json"), "two.glb", "--pose-a", "rest.pose.csv"});
  EXPECT_EQ(run.status, 1) << run.out << run.err;  // the first animation, the wave
}

}  // namespace
