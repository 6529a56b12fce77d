// --csv with kinematic quantities end to end: a hinge turning at a constant rate in a pose CSV, its
// columns and units, --frame parent, and the errors.
#include <cmath>
#include <numbers>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// A hinge about z turning 30° per frame at 10 fps (π·5/3 rad/s), a child 2 along x.
const char* kArm = R"({"format": "posec-skeleton", "version": 1,
  "joints": [{"name": "turn", "type": "hinge", "axis": "z"},
             {"name": "tip", "parent": "turn", "type": "fixed", "offset": [2, 0, 0]}]})";

class Quantities : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    write_file(dir_ / "arm.json", kArm);
    std::string poses = "{\"format\": \"posec-pose\", \"version\": 1, \"fps\": 10, \"frames\": [";
    for (int f = 0; f < 8; ++f) poses += std::string(f ? ", " : "") + "{\"turn.angle\": " + std::to_string(30 * f) + "}";
    write_file(dir_ / "turn.pose.json", poses + "]}");
  }
};

TEST_F(Quantities, ConstantRateHinge) {
  const Result r = posec({"compile", "arm.json", "turn.pose.json", "-o", "-", "--to", "csv", "--csv",
                          "angular-velocity,speed,quaternions"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto csv = parse_csv(r.out);
  EXPECT_EQ(csv[0], (std::vector<std::string>{"frame", "time", "joint", "wx", "wy", "wz", "speed", "qx", "qy", "qz", "qw"}));
  ASSERT_EQ(csv.size(), 1u + 8 * 2);
  const double omega = std::numbers::pi / 6 * 10;
  for (std::size_t row = 1; row < csv.size(); ++row) {
    EXPECT_NEAR(std::stod(csv[row][5]), omega, 1e-9) << "row " << row;
    if (csv[row][2] == "tip" && row > 2 && row + 2 < csv.size()) {
      // |v| = ω r, within the central difference's error h²/6 ω³ r.
      EXPECT_NEAR(std::stod(csv[row][6]), omega * 2, 0.01 * omega * omega * omega * 2 / 6 + 1e-9) << "row " << row;
    }
  }
  const Result deg = posec({"compile", "arm.json", "turn.pose.json", "-o", "-", "--to", "csv", "--csv",
                            "angular-velocity", "--angle-unit", "deg"});
  ASSERT_EQ(deg.status, 0) << deg.err;
  EXPECT_NEAR(std::stod(parse_csv(deg.out)[1][5]), 300.0, 1e-9);
}

TEST_F(Quantities, ParentFrameIsTheLocalMatrix) {
  const Result r = posec({"compile", "arm.json", "turn.pose.json", "-o", "-", "--to", "csv", "--csv", "positions,angular-velocity",
                          "--frame", "parent"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto csv = parse_csv(r.out);
  // The tip relative to its parent: always at (2, 0, 0), never turning.
  for (std::size_t row = 1; row < csv.size(); ++row) {
    if (csv[row][2] != "tip") continue;
    EXPECT_NEAR(std::stod(csv[row][3]), 2.0, 1e-12);
    EXPECT_NEAR(std::stod(csv[row][8]), 0.0, 1e-12);
  }
}

TEST_F(Quantities, ErrorsNameTheOption) {
  const Result unknown = posec({"compile", "arm.json", "turn.pose.json", "-o", "q.csv", "--csv", "positions,velocty"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("posec: error: --csv: unknown quantity \"velocty\" (did you mean \"velocity\"?)"),
            std::string::npos)
      << unknown.err;
  const Result twice = posec({"compile", "arm.json", "turn.pose.json", "-o", "q.csv", "--csv", "speed,speed"});
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("listed twice"), std::string::npos) << twice.err;
  const Result even = posec({"compile", "arm.json", "turn.pose.json", "-o", "q.csv", "--csv", "velocity", "--smooth", "savgol:4:2"});
  EXPECT_EQ(even.status, 2);
  const Result longer = posec({"compile", "arm.json", "turn.pose.json", "-o", "q.csv", "--csv", "velocity", "--smooth", "savgol:9:2"});
  EXPECT_EQ(longer.status, 2);
  EXPECT_NE(longer.err.find("--smooth: the Savitzky-Golay window (9 frames) is longer than the clip (8 frames)"),
            std::string::npos)
      << longer.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "q.csv"));
  const Result one = posec({"compile", "arm.json", "-o", "-", "--to", "csv", "--csv", "velocity"});
  EXPECT_EQ(one.status, 0);
  EXPECT_NE(one.err.find("one frame"), std::string::npos) << one.err;
}

}  // namespace
