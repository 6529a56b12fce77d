// Writers give other tools what they expect, and messages say what exists and where things ended.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

TEST_F(Cli, EveryLeafOfAWrittenBvhHasAnEndSite) {
  // The arm's hand is a fixed leaf: it gets an End Site, and reads back as the same joints.
  Result run = posec({"convert", sample("arm/arm.skeleton.json"), sample("arm/wave.pose.csv"), "-o", "arm.bvh"});
  ASSERT_EQ(run.status, 0) << run.err;
  const std::string bvh = slurp(dir_ / "arm.bvh");
  EXPECT_NE(bvh.find("JOINT hand\n\t\t\t{\n\t\t\t\tOFFSET 0 -8 0\n\t\t\t\tCHANNELS 0\n\t\t\t\tEnd Site\n\t\t\t\t{\n"
                     "\t\t\t\t\tOFFSET 0 0 0\n\t\t\t\t}\n\t\t\t}\n"),
            std::string::npos)
      << bvh;
  run = posec({"info", "arm.bvh"});
  EXPECT_EQ(run.out.find("hand_end"), std::string::npos) << run.out;
  run = posec({"diff", sample("arm/arm.skeleton.json"), "arm.bvh", "--pose-a", sample("arm/wave.pose.csv")});
  EXPECT_EQ(run.status, 0) << run.out;
  // A real End Site at 0 0 0 under a joint without channels stays a joint, written so.
  write_file(dir_ / "zero.bvh",
             "HIERARCHY\nROOT A\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n\tJOINT B\n\t{\n"
             "\t\tOFFSET 0 1 0\n\t\tCHANNELS 0\n\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 2 0\n\t\t}\n\t}\n}\n"
             "MOTION\nFrames: 1\nFrame Time: 0.04\n0 0 0\n");
  ASSERT_EQ(posec({"convert", "zero.bvh", "-o", "z.skeleton.json"}).status, 0);
  ASSERT_EQ(posec({"convert", "z.skeleton.json", "-o", "back.bvh"}).status, 0);
  run = posec({"diff", "zero.bvh", "back.bvh"});
  EXPECT_EQ(run.status, 0) << run.out;
}

TEST_F(Cli, MessagesHaveOnePrefixAndTheRightNumber) {
  Result run = posec({"compile", sample("arm/arm.skeleton.json")});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "posec: error: an output is required: -o FILE, -o -, or --out-dir DIR\n");
  run = posec({"frobnicate"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("unknown command \"frobnicate\""), std::string::npos) << run.err;
}

TEST_F(Cli, MessagesSayWhatExistsAndWhereTheFileEnded) {
  write_file(dir_ / "walk.pose.csv", slurp(kSource / "samples/arm/wave.pose.csv"));
  write_file(dir_ / "rest.pose.csv", "frame,elbow.angle\n0,45\n");
  ASSERT_EQ(posec({"compile", sample("arm/arm.skeleton.json"), "walk.pose.csv", "rest.pose.csv", "-o", "two.glb"}).status, 0);
  Result run = posec({"convert", "two.glb", "-o", "x.csv", "--animation", "3"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("no animation \"3\"; the file has 2: 0 \"walk\", 1 \"rest\""), std::string::npos) << run.err;
  run = posec({"compile", sample("arm/arm.skeleton.json"), sample("arm/wave.pose.csv"), "-o", "x.glb", "--bind-frame", "9999"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--bind-frame 9999 is past the first clip's last frame (it has 12 frames, 0 to 11)"),
            std::string::npos)
      << run.err;
  write_file(dir_ / "cut.bvh", "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHA");
  run = posec({"convert", "cut.bvh", "-o", "x.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("cut.bvh:5:2: the file ends at \"CHA\", in the middle of the hierarchy (\"Hips\" is not closed)"),
            std::string::npos)
      << run.err;
}

TEST_F(Cli, AnimationNamesAreUniqueAndAmbiguousOnesRefused) {
  fs::create_directories(dir_ / "a");
  fs::create_directories(dir_ / "b");
  write_file(dir_ / "a/walk.csv", slurp(kSource / "samples/arm/wave.pose.csv"));
  write_file(dir_ / "b/walk.csv", "frame,elbow.angle\n0,45\n");
  Result run = posec({"compile", sample("arm/arm.skeleton.json"), "a/walk.csv", "b/walk.csv", "-o", "w.gltf", "--buffers", "embed"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.err.find("two clips are named \"walk\"; this one is written as \"walk_2\""), std::string::npos) << run.err;
  const std::string gltf = slurp(dir_ / "w.gltf");
  EXPECT_NE(gltf.find("\"walk_2\""), std::string::npos);
  run = posec({"diff", sample("arm/arm.skeleton.json"), "w.gltf", "--pose-a", "b/walk.csv", "--animation", "walk_2"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  // A file of another tool's, whose animations share a name: the name is refused, the index works.
  std::string shared = gltf;
  shared.replace(shared.find("\"walk_2\""), 8, "\"walk\"");
  write_file(dir_ / "shared.gltf", shared);
  run = posec({"convert", "shared.gltf", "-o", "x.csv", "--animation", "walk"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("2 animations are named \"walk\"; the file has 2: 0 \"walk\", 1 \"walk\"; choose one by its index"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(posec({"convert", "shared.gltf", "-o", "x.csv", "--animation", "1"}).status, 0);
}

TEST_F(Cli, BinaryGlbIsNotWrittenToATerminal) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) not installed";
  const std::string command = "cd " + quote(dir_.string()) + " && script -qec " +
                              quote(quote(POSEC_BINARY) + " compile " + quote(sample("arm/arm.skeleton.json")) +
                                    " -o - --to glb; echo status=$?") +
                              " /dev/null > tty.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const std::string screen = slurp(dir_ / "tty.txt");
  EXPECT_NE(screen.find("a GLB is binary and standard output is a terminal"), std::string::npos) << screen;
  EXPECT_NE(screen.find("status=2"), std::string::npos) << screen;
  EXPECT_EQ(screen.find("glTF"), std::string::npos) << screen;
  // Into a pipe it goes.
  const Result piped = posec({"compile", sample("arm/arm.skeleton.json"), "-o", "-", "--to", "glb"});
  EXPECT_EQ(piped.status, 0);
  EXPECT_EQ(piped.out.substr(0, 4), "glTF");
}

}  // namespace
