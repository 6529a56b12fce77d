// Clip editing on the way through: a frame range (--frames, --time), joint edits (--rename,
// --rename-map, --strip-prefix, --drop, --keep), several BVH clips into one glTF, and `info` on a
// clip. World matrices are compared with those of the unedited clip, written by the same command
// without the edit: an edit must leave every joint it keeps where it was.
#include <map>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// A small clip of 6 frames at 10 fps: a root that moves, a spine, a chest, two arms.
const char* kClip =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tJOINT Chest\n\t\t{\n\t\t\tOFFSET 0 12 1\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\t\tJOINT LeftArm\n\t\t\t{\n\t\t\t\tOFFSET 8 5 0\n\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\t\t\tEnd Site\n\t\t\t\t{\n\t\t\t\t\tOFFSET 20 0 0\n\t\t\t\t}\n\t\t\t}\n"
    "\t\t\tJOINT RightArm\n\t\t\t{\n\t\t\t\tOFFSET -8 5 0\n\t\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\t\t\tEnd Site\n\t\t\t\t{\n\t\t\t\t\tOFFSET -20 0 0\n\t\t\t\t}\n\t\t\t}\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 6\nFrame Time: 0.1\n"
    "0 90 0 0 0 0 5 0 0 10 0 0 20 0 0 -20 0 0\n"
    "1 90 0 5 0 0 6 1 0 11 2 0 25 3 0 -25 1 0\n"
    "2 91 0 10 2 0 7 2 0 12 4 0 30 6 0 -30 2 0\n"
    "3 91 1 15 4 1 8 3 1 13 6 1 35 9 1 -35 3 1\n"
    "4 92 1 20 6 1 9 4 1 14 8 1 40 12 1 -40 4 1\n"
    "5 92 2 25 8 2 10 5 2 15 10 2 45 15 2 -45 5 2\n";

// A world CSV's matrices by frame and joint name (the time column left out).
using Rows = std::map<std::pair<std::string, std::string>, std::vector<double>>;
Rows matrices(const std::string& text) {
  Rows rows;
  const auto csv = parse_csv(text);
  for (std::size_t r = 1; r < csv.size(); ++r) {
    std::vector<double> m;
    for (std::size_t c = 3; c < csv[r].size(); ++c) m.push_back(std::stod(csv[r][c]));
    rows[{csv[r][0], csv[r][2]}] = m;
  }
  return rows;
}

void expect_near(const std::vector<double>& a, const std::vector<double>& b, const std::string& where) {
  ASSERT_EQ(a.size(), b.size()) << where;
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], 1e-9) << where << " entry " << k;
}

class ClipEdit : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    write_file(dir_ / "clip.bvh", kClip);
    ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "all.csv"}).status, 0);
    all_ = matrices(slurp(dir_ / "all.csv"));
  }
  Rows all_;
};

TEST_F(ClipEdit, FramesKeepsARangeRenumberedFromZero) {
  Result run = posec({"convert", "clip.bvh", "-o", "part.csv", "--frames", "2:5"});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto csv = parse_csv(slurp(dir_ / "part.csv"));
  ASSERT_EQ(csv.size(), 1 + 3 * 7u);  // 3 frames of 7 joints (two End Sites)
  EXPECT_EQ(csv[1][0], "0");
  EXPECT_EQ(csv[1][1], "0");
  const Rows part = matrices(slurp(dir_ / "part.csv"));
  for (const auto& [key, m] : part) {
    expect_near(m, all_.at({std::to_string(std::stoi(key.first) + 2), key.second}), key.first + " " + key.second);
  }
  // Negative numbers count from the end; either side may be left out.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "last.csv", "--frames", "-2:"}).status, 0);
  const Rows last = matrices(slurp(dir_ / "last.csv"));
  EXPECT_EQ(last.size(), 2 * 7u);
  expect_near(last.at({"1", "LeftArm"}), all_.at({"5", "LeftArm"}), "last frame");
}

TEST_F(ClipEdit, TimeKeepsTheFramesInAnIntervalOfSeconds) {
  // Frames at 0, 0.1, …, 0.5 s: [0.2, 0.4) holds frames 2 and 3.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "t.csv", "--time", "0.2:0.4"}).status, 0);
  const Rows part = matrices(slurp(dir_ / "t.csv"));
  EXPECT_EQ(part.size(), 2 * 7u);
  expect_near(part.at({"0", "Chest"}), all_.at({"2", "Chest"}), "first");
  expect_near(part.at({"1", "Chest"}), all_.at({"3", "Chest"}), "second");
}

TEST_F(ClipEdit, ARangeThatHoldsNothingOrDoesNotParseIsAnError) {
  Result run = posec({"convert", "clip.bvh", "-o", "x.csv", "--frames", "4:2"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("the frame range 4:2 holds no frames (the clip has 6)"), std::string::npos) << run.err;
  run = posec({"convert", "clip.bvh", "-o", "x.csv", "--frames", "1.5:3"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--frames 1.5:3: expected A:B"), std::string::npos) << run.err;
  run = posec({"convert", "clip.bvh", "-o", "x.csv", "--time", "-1:2"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("--time -1:2: expected T0:T1"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
}

TEST_F(ClipEdit, RenameAndStripPrefixRenameJointsAndNothingElse) {
  write_file(dir_ / "map.csv", "old,new\nChest,chest\n# a comment\nLeftArm,arm_l\n");
  Result run = posec({"convert", "clip.bvh", "-o", "r.csv", "--rename", "Spine=spine", "--rename-map", "map.csv"});
  ASSERT_EQ(run.status, 0) << run.err;
  const Rows renamed = matrices(slurp(dir_ / "r.csv"));
  expect_near(renamed.at({"3", "spine"}), all_.at({"3", "Spine"}), "spine");
  expect_near(renamed.at({"3", "chest"}), all_.at({"3", "Chest"}), "chest");
  expect_near(renamed.at({"3", "arm_l"}), all_.at({"3", "LeftArm"}), "arm_l");
  EXPECT_EQ(renamed.count({"3", "Spine"}), 0u);
  // A prefix goes from every name that has it; the renames then see the names without it.
  std::string prefixed = kClip;
  for (const char* name : {"Hips", "Spine", "Chest", "LeftArm", "RightArm"}) {
    for (auto at = prefixed.find(std::string(" ") + name); at != std::string::npos;
         at = prefixed.find(std::string(" ") + name, at + 3)) {
      prefixed.insert(at + 1, "mixamorig:");
    }
  }
  write_file(dir_ / "mixamo.bvh", prefixed);
  run = posec({"convert", "mixamo.bvh", "-o", "m.csv", "--strip-prefix", "mixamorig:", "--rename", "Hips=pelvis"});
  ASSERT_EQ(run.status, 0) << run.err;
  const Rows stripped = matrices(slurp(dir_ / "m.csv"));
  expect_near(stripped.at({"4", "pelvis"}), all_.at({"4", "Hips"}), "pelvis");
  expect_near(stripped.at({"4", "RightArm"}), all_.at({"4", "RightArm"}), "RightArm");
}

TEST_F(ClipEdit, DropAndKeepLeaveEveryOtherJointWhereItWas) {
  Result run = posec({"convert", "clip.bvh", "-o", "d.csv", "--drop", "Spine"});
  ASSERT_EQ(run.status, 0) << run.err;
  const Rows dropped = matrices(slurp(dir_ / "d.csv"));
  EXPECT_EQ(dropped.size(), 6 * 6u);
  for (const auto& [key, m] : dropped) expect_near(m, all_.at(key), "drop: " + key.first + " " + key.second);
  run = posec({"convert", "clip.bvh", "-o", "k.csv", "--keep", "LeftArm"});
  ASSERT_EQ(run.status, 0) << run.err;
  const Rows kept = matrices(slurp(dir_ / "k.csv"));
  EXPECT_EQ(kept.size(), 6 * 2u);  // the arm and its End Site
  for (const auto& [key, m] : kept) expect_near(m, all_.at(key), "keep: " + key.first + " " + key.second);
  // The edited skeleton goes on to every format: a BVH of it reads back to the same matrices.
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "d.bvh", "--drop", "Spine"}).status, 0);
  ASSERT_EQ(posec({"convert", "d.bvh", "-o", "d2.csv"}).status, 0);
  for (const auto& [key, m] : matrices(slurp(dir_ / "d2.csv"))) expect_near(m, all_.at(key), "bvh: " + key.second);
  run = posec({"convert", "clip.bvh", "-o", "x.csv", "--drop", "Spin"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("\"Spin\""), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("\"Spine\""), std::string::npos) << run.err;
}

TEST_F(ClipEdit, SeveralBvhClipsMakeOneGltfWithAnAnimationEach) {
  std::string other = kClip;
  other.replace(other.find("Frames: 6"), 9, "Frames: 2");
  other.erase(other.find("2 91 0 10"));
  write_file(dir_ / "second.bvh", other);
  Result run = posec({"convert", "clip.bvh", "second.bvh", "-o", "both.glb"});
  ASSERT_EQ(run.status, 0) << run.err;
  run = posec({"info", "both.glb", "--json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto info = nlohmann::json::parse(run.out);
  ASSERT_EQ(info["gltf"]["animations"].size(), 2u);
  EXPECT_EQ(info["gltf"]["animations"][0]["name"], "clip");
  EXPECT_EQ(info["gltf"]["animations"][1]["name"], "second");
  EXPECT_NEAR(info["gltf"]["animations"][1]["duration"].get<double>(), 0.1, 1e-6);
  run = posec({"diff", "clip.bvh", "both.glb", "--animation", "0"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  run = posec({"diff", "second.bvh", "both.glb", "--animation", "second"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  // Skeletons that differ are refused, the first difference named.
  std::string moved = kClip;
  moved.replace(moved.find("OFFSET 0 12 1"), 13, "OFFSET 0 13 1");
  write_file(dir_ / "moved.bvh", moved);
  run = posec({"convert", "clip.bvh", "moved.bvh", "-o", "x.glb"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("moved.bvh: its skeleton differs from clip.bvh's: \"Chest\" has offset [0, 12, 1] in one "
                         "and [0, 13, 1] in the other"),
            std::string::npos)
      << run.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.glb"));
}

TEST_F(ClipEdit, InfoDescribesTheClip) {
  Result run = posec({"info", "clip.bvh"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("clip clip: 6 frames at 10 fps (0.1 s a frame), 0.5 s from the first frame to the last"),
            std::string::npos)
      << run.out;
  run = posec({"info", "clip.bvh", "--json", "--frames", "1:3", "--drop", "Spine"});
  ASSERT_EQ(run.status, 0) << run.err;
  const auto info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info["clip"]["frames"], 2);
  EXPECT_EQ(info["clip"]["fps"], 10.0);
  EXPECT_EQ(info["joint_count"], 6);
  // A skeleton alone has no clip of its own to describe.
  run = posec({"info", sample("arm/arm.skeleton.json"), "--json"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_FALSE(nlohmann::json::parse(run.out).contains("clip"));
}

}  // namespace
