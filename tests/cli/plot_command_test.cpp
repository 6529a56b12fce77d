// `posec plot`: each picture format, the same bytes twice, values outside their limits taken, and
// its errors.
#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

TEST_F(Cli, PlotWritesEveryPictureFormatTheSameTwice) {
  const std::string skeleton = sample("arm/arm.skeleton.json");
  const std::string wave = sample("arm/wave.pose.csv");
  for (const std::string ext : {"svg", "png", "pdf"}) {
    Result r = posec({"plot", skeleton, wave, "--dofs", "shoulder.rz,elbow.angle", "-o", "a." + ext, "--title", "wave"});
    ASSERT_EQ(r.status, 0) << r.err;
    r = posec({"plot", skeleton, wave, "--dofs", "shoulder.rz,elbow.angle", "-o", "b." + ext, "--title", "wave"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(slurp(dir_ / ("a." + ext)), slurp(dir_ / ("b." + ext))) << ext;
  }
  EXPECT_EQ(slurp(dir_ / "a.png").substr(1, 3), "PNG");
  EXPECT_EQ(slurp(dir_ / "a.pdf").substr(0, 4), "%PDF");
}

TEST_F(Cli, PlotTakesValuesOutsideTheirLimits) {
  // Whatever --limits says elsewhere, the plot reads the values as given and marks the clamped.
  write_file(dir_ / "out.pose.csv", "elbow.angle\n10\n170\n-20\n");
  const Result r = posec({"plot", sample("arm/arm.skeleton.json"), "out.pose.csv", "--dofs", "elbow.angle", "-o", "p.svg"});
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST_F(Cli, PlotDrawsJointsQuantities) {
  const std::string skeleton = sample("humanoid/humanoid.skeleton.json");
  const std::string walk = sample("humanoid/walk.pose.csv");
  for (const char* quantity : {"speed", "velocity", "acceleration", "angular-velocity", "angular-acceleration"}) {
    const Result r = posec({"plot", skeleton, walk, "--quantity", quantity, "--joints", "foot_l,foot_r", "-o", "q.svg"});
    EXPECT_EQ(r.status, 0) << quantity << ": " << r.err;
  }
  Result r = posec({"plot", skeleton, walk, "--quantity", "speed", "-o", "q.png"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--joints: name at least one joint to plot"), std::string::npos) << r.err;
  r = posec({"plot", skeleton, walk, "--quantity", "speed", "--joints", "foot_x", "-o", "q.png"});
  EXPECT_NE(r.err.find("--joints \"foot_x\": no such joint in the skeleton (did you mean \"foot_l\"?)"), std::string::npos) << r.err;
  r = posec({"plot", skeleton, walk, "--quantity", "speed", "--joints", "foot_l", "--dofs", "hips.tx", "-o", "q.png"});
  EXPECT_NE(r.err.find("--dofs and --quantity: plot one or the other"), std::string::npos) << r.err;
  r = posec({"plot", skeleton, walk, "-o", "q.png"});
  EXPECT_NE(r.err.find("--dofs or --quantity: name what to plot"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "q.png"));
}

TEST_F(Cli, PlotErrors) {
  const std::string skeleton = sample("arm/arm.skeleton.json");
  Result r = posec({"plot", skeleton, "--dofs", "elbow.angel", "-o", "p.svg"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--dofs \"elbow.angel\": no such DoF in the skeleton (did you mean \"elbow.angle\"?)"), std::string::npos) << r.err;
  r = posec({"plot", skeleton, "--dofs", "elbow.angle", "-o", "p.csv"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a plot is a picture: name the file .png, .svg or .pdf"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "p.svg"));
  EXPECT_FALSE(fs::exists(dir_ / "p.csv"));
}

}  // namespace
