// One sniffing rule for every command, the wrong kind of input named for what it is, and validate
// reading every format and reporting every error it can recover from.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

const char* kClip =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 3 Xposition Yposition Zposition\n"
    "\tEnd Site\n\t{\n\t\tOFFSET 0 5 0\n\t}\n}\nMOTION\nFrames: 3\nFrame Time: 0.04\n0 90 0\n1 91 2\n2 92 4\n";

TEST_F(Cli, GltfIsReadAsGltfWhateverItsName) {
  write_file(dir_ / "clip.bvh", kClip);
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "clip.gltf", "--buffers", "embed"}).status, 0);
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "clip.glb"}).status, 0);
  ASSERT_EQ(posec({"compile", "clip.bvh", "-o", "want.csv"}).status, 0);
  const std::string want = slurp(dir_ / "want.csv");
  // On standard input, and under a name that says nothing.
  Result run = posec({"convert", "-", "-o", "-", "--to", "csv"}, slurp(dir_ / "clip.gltf"));
  EXPECT_EQ(run.status, 0) << run.err;
  fs::copy_file(dir_ / "clip.glb", dir_ / "clip.data");
  run = posec({"convert", "clip.data", "-o", "-", "--to", "csv"});
  EXPECT_EQ(run.status, 0) << run.err;
  run = posec({"diff", "want.csv", "-", "--units-a", "cm"}, slurp(dir_ / "clip.gltf"));
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  // validate reads glTF and GLB as glTF, and a world CSV as one.
  run = posec({"validate", "clip.gltf", "clip.glb", "clip.data", "want.csv"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err, "posec: 4 of 4 files valid\n");
  std::string broken = slurp(dir_ / "clip.gltf");
  broken.replace(broken.find("\"accessors\""), 11, "\"accessorz\"");
  write_file(dir_ / "broken.gltf", broken);
  run = posec({"validate", "broken.gltf"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("posec: error: broken.gltf: /"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("unknown key"), std::string::npos) << run.err;
}

// A glTF without skins: its scene's nodes are the joints, info says so, and --root takes a node by
// name, index, posec's name for it or JSON pointer. (The positions are checked against three.js by
// corpus.gltf_validator.)
TEST_F(Cli, AGltfWithoutSkinsIsReadAsItsSceneNodes) {
  const std::string crane = sample("gltf/crane.gltf");
  Result run = posec({"info", crane});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("6 joints"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("  no skin: every node of the default scene is a joint (--root NODE reads one node's tree)\n"),
            std::string::npos)
      << run.out;
  for (const char* root : {"jib", "2", "node2", "/nodes/2"}) {
    run = posec({"convert", crane, "-o", "-", "--to", "csv", "--csv", "positions", "--root", root});
    EXPECT_EQ(run.status, 0) << root << ": " << run.err;
    EXPECT_EQ(run.out.substr(0, run.out.find('\n', run.out.find('\n') + 1)), "frame,time,joint,x,y,z\n0,0,jib,0,4,0")
        << root;
    EXPECT_EQ(run.out.find(",base,"), std::string::npos) << root;
    EXPECT_NE(run.out.find(",node4,"), std::string::npos) << root;
  }
  run = posec({"convert", crane, "-o", "out.csv", "--root", "/nodes/9"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("no node named \"/nodes/9\" (nor a node index, node<i> or /nodes/<i> below 7)"), std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "out.csv"));
}

TEST_F(Cli, TheWrongKindOfInputIsNamed) {
  write_file(dir_ / "a.bvh", kClip);
  write_file(dir_ / "b.bvh", kClip);
  ASSERT_EQ(posec({"compile", "a.bvh", "-o", "out.csv"}).status, 0);
  Result run = posec({"convert", "out.csv", "-o", "x.glb"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("out.csv: this is a world CSV"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("posec diff"), std::string::npos) << run.err;
  // A BVH after a skeleton is a clip of its own, not a pose file: one output per clip where the
  // format holds one, …
  run = posec({"convert", "a.bvh", "b.bvh", "-o", "two.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("two.csv: csv holds one clip and 2 inputs were given: give --out-dir DIR"), std::string::npos)
      << run.err;
  // … and a pose file given as a skeleton input is named.
  run = posec({"compile", "a.bvh", "b.bvh", "-o", "two.glb"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("b.bvh: this is a BVH file; a pose file (JSON or CSV) was expected here"), std::string::npos)
      << run.err;
  run = posec({"info", sample("arm/wave.pose.json")});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("this is a posec pose file (JSON); a skeleton (posec JSON, BVH or glTF) comes first"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(run.err.find("unknown key"), std::string::npos) << run.err;
  run = posec({"compile", sample("arm/arm.skeleton.json"), sample("arm/arm.skeleton.json"), "-o", "x.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("this is a posec skeleton (JSON); a pose file (JSON or CSV) was expected here"),
            std::string::npos)
      << run.err;
}

TEST_F(Cli, ValidateReportsEveryErrorItCanRecoverFrom) {
  write_file(dir_ / "cells.pose.csv", "frame,elbow.angle\n0,1\n1,2\n2,x\n3,4\n4,y\n5,6\n6,z\n");
  Result run = posec({"validate", "cells.pose.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_EQ(run.err, "posec: error: cells.pose.csv:4:3: expected a number, got \"x\"\n"
                     "posec: error: cells.pose.csv:6:3: expected a number, got \"y\"\n"
                     "posec: error: cells.pose.csv:8:3: expected a number, got \"z\"\n"
                     "posec: 0 of 1 file valid\n");
  run = posec({"validate", "--skeleton", sample("arm/arm.skeleton.json"), "cells.pose.csv"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("cells.pose.csv:8:3"), std::string::npos) << run.err;
  // Unknown columns too, each one.
  write_file(dir_ / "names.pose.csv", "elbow.angel,wrist.rz,elbow.angle\n1,2,3\n");
  run = posec({"validate", "--skeleton", sample("arm/arm.skeleton.json"), "names.pose.csv"});
  EXPECT_NE(run.err.find("names.pose.csv:1:1: unknown DoF \"elbow.angel\""), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("names.pose.csv:1:13: unknown DoF \"wrist.rz\""), std::string::npos) << run.err;
  // BVH motion lines, and the frame count after them.
  std::string bvh = kClip;
  bvh.replace(bvh.find("1 91 2"), 6, "1 9x 2");
  bvh.replace(bvh.find("2 92 4"), 6, "2 92");
  bvh.replace(bvh.find("Frames: 3"), 9, "Frames: 4");
  write_file(dir_ / "motion.bvh", bvh);
  run = posec({"validate", "motion.bvh"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("motion.bvh:15:3: expected a number, got \"9x\""), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("motion.bvh:16:5: this motion line has 2 numbers"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("\"Frames: 4\" but the file has 3 motion lines (--trust-frame-data"), std::string::npos) << run.err;
  // The option the message suggests exists on validate.
  run = posec({"validate", "--trust-frame-data", "motion.bvh"});
  EXPECT_EQ(run.err.find("posec: error: motion.bvh:12:1"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("posec: warning: motion.bvh:12: \"Frames: 4\" but the file has 3 motion lines"), std::string::npos)
      << run.err;
  // A cap, and a count of the rest.
  std::string many = "frame,x\n";
  for (int i = 0; i < 80; ++i) many += std::to_string(i) + ",bad\n";
  write_file(dir_ / "many.csv", many);
  run = posec({"validate", "many.csv"});
  EXPECT_NE(run.err.find("many.csv:51:4"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find("many.csv:52:4"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("posec: error: many.csv: and 30 more errors (the first 50 are listed)"), std::string::npos)
      << run.err;
}

TEST_F(Cli, EverySuggestedOptionExistsWhereItIsSuggested) {
  std::string bvh = kClip;
  bvh.replace(bvh.find("Frames: 3"), 9, "Frames: 4");
  write_file(dir_ / "short.bvh", bvh);
  for (const std::vector<std::string>& command :
       {std::vector<std::string>{"compile", "short.bvh", "-o", "x.csv"}, {"convert", "short.bvh", "-o", "x.csv"},
        {"diff", "short.bvh", "short.bvh"}, {"validate", "short.bvh"}}) {
    SCOPED_TRACE(command[0]);
    Result run = posec(command);
    ASSERT_NE(run.err.find("--trust-frame-data"), std::string::npos) << run.err;
    std::vector<std::string> again = command;
    again.push_back("--trust-frame-data");
    run = posec(again);
    EXPECT_TRUE(run.status == 0 || run.status == 1) << run.err;
  }
  // info describes the skeleton whatever the motion says.
  EXPECT_EQ(posec({"info", "short.bvh"}).status, 0);
  EXPECT_EQ(posec({"info", "short.bvh", "--trust-frame-data"}).status, 0);
}

TEST_F(Cli, ByteOrderMarksAreAcceptedEverywhere) {
  const std::string bom = "\xEF\xBB\xBF";
  write_file(dir_ / "bom.pose.csv", bom + "frame,elbow.angle\n0,45\n");
  write_file(dir_ / "plain.pose.csv", "frame,elbow.angle\n0,45\n");
  write_file(dir_ / "bom.bvh", bom + kClip);
  write_file(dir_ / "bom.pose.json", bom + slurp(kSource / "samples/arm/wave.pose.json"));
  Result run = posec({"compile", sample("arm/arm.skeleton.json"), "bom.pose.csv", "-o", "bom.csv"});
  EXPECT_EQ(run.status, 0) << run.err;
  ASSERT_EQ(posec({"compile", sample("arm/arm.skeleton.json"), "plain.pose.csv", "-o", "plain.csv"}).status, 0);
  EXPECT_EQ(slurp(dir_ / "bom.csv"), slurp(dir_ / "plain.csv"));
  run = posec({"validate", "--skeleton", sample("arm/arm.skeleton.json"), "bom.pose.csv", "bom.pose.json", "bom.bvh"});
  EXPECT_EQ(run.status, 0) << run.err;
  run = posec({"compile", sample("arm/arm.skeleton.json"), "-", "-o", "stdin.csv"}, bom + "frame,elbow.angle\n0,45\n");
  EXPECT_EQ(run.status, 0) << run.err;
}

}  // namespace
