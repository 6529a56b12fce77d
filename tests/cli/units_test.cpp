// One unit convention: a BVH posec writes is in the unit posec reads BVH in (--bvh-units, default
// cm), whatever the source's unit, so that what it writes reads back as it was meant; diff gives
// each side its own unit.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

const char* kClip =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 90 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 3\nFrame Time: 0.04\n"
    "0 90 0 0 0 0 0 0 0\n1 91 2 10 20 30 90 0 0\n2 92 4 -10 0 45 0 -30 170\n";

// The OFFSET of a BVH's first joint, as written.
std::string first_offset(const std::string& bvh) {
  const auto at = bvh.find("OFFSET ");
  return bvh.substr(at + 7, bvh.find('\n', at) - at - 7);
}

TEST_F(Cli, BvhThroughGlbComesBackInCentimetres) {
  write_file(dir_ / "clip.bvh", kClip);
  ASSERT_EQ(posec({"convert", "clip.bvh", "-o", "clip.glb"}).status, 0);
  const Result back = posec({"convert", "clip.glb", "-o", "back.bvh"});
  ASSERT_EQ(back.status, 0) << back.err;
  EXPECT_EQ(first_offset(slurp(dir_ / "back.bvh")), "0 90 0");
  const Result diff = posec({"diff", "clip.bvh", "back.bvh"});
  EXPECT_EQ(diff.status, 0) << diff.out << diff.err;
}

TEST_F(Cli, MetreSkeletonToBvhIsWrittenInCentimetres) {
  const Result run = posec({"convert", sample("arm/arm.skeleton.json"), sample("arm/wave.pose.csv"), "-o", "arm.bvh"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(first_offset(slurp(dir_ / "arm.bvh")), "0 140 0");  // the shoulder, 1.4 m up
  const Result diff = posec({"diff", sample("arm/arm.skeleton.json"), "arm.bvh", "--pose-a", sample("arm/wave.pose.csv")});
  EXPECT_EQ(diff.status, 0) << diff.out << diff.err;
  // --bvh-units m writes (and reads) metres; --length-unit says the unit outright.
  ASSERT_EQ(posec({"convert", sample("arm/arm.skeleton.json"), "-o", "m.bvh", "--bvh-units", "m"}).status, 0);
  EXPECT_EQ(first_offset(slurp(dir_ / "m.bvh")), "0 1.4 0");
  ASSERT_EQ(posec({"convert", sample("arm/arm.skeleton.json"), "-o", "mm.bvh", "--length-unit", "mm"}).status, 0);
  EXPECT_EQ(first_offset(slurp(dir_ / "mm.bvh")), "0 1400 0");
}

TEST_F(Cli, DiffGivesEachSideItsUnit) {
  write_file(dir_ / "cm.bvh", kClip);
  ASSERT_EQ(posec({"convert", "cm.bvh", "-o", "m.bvh", "--length-unit", "m"}).status, 0);
  EXPECT_EQ(first_offset(slurp(dir_ / "m.bvh")), "0 0.9 0");
  EXPECT_EQ(posec({"diff", "cm.bvh", "m.bvh"}).status, 1);  // both read as cm
  Result run = posec({"diff", "cm.bvh", "m.bvh", "--units-b", "m"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  run = posec({"diff", "m.bvh", "cm.bvh", "--units-a", "m", "--units-b", "cm"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  // A world CSV carries no unit: --units labels it.
  ASSERT_EQ(posec({"compile", "cm.bvh", "-o", "m.csv", "--length-unit", "m"}).status, 0);
  EXPECT_EQ(posec({"diff", "cm.bvh", "m.csv"}).status, 1);
  run = posec({"diff", "cm.bvh", "m.csv", "--units-b", "m"});
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  // A format that says its unit keeps it.
  run = posec({"diff", sample("arm/arm.skeleton.json"), sample("arm/arm.skeleton.json"), "--units-b", "cm"});
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find("its lengths are in m, as the file says"), std::string::npos) << run.err;
}

}  // namespace
