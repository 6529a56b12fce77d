// `posec jacobian`: its CSV against closed forms (a hinge arm in degrees, where every column is
// per radian), the frame range, and its errors.
#include <cmath>
#include <numbers>

#include "cli/cli_support.hpp"

namespace {

using namespace posec_test;

// Two hinges about z, 1 and 0.5 long, the angles in degrees; the hand at the end.
const char* kArm = R"({"format": "posec-skeleton", "version": 1,
  "joints": [{"name": "shoulder", "type": "hinge", "axis": "z"},
             {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "z", "offset": [1, 0, 0]},
             {"name": "hand", "parent": "elbow", "type": "fixed", "offset": [0.5, 0, 0]}]})";
const char* kPoses = "shoulder.angle,elbow.angle\n0,90\n30,60\n90,0\n";

class Jacobian : public Cli {
 protected:
  void SetUp() override {
    Cli::SetUp();
    write_file(dir_ / "arm.json", kArm);
    write_file(dir_ / "poses.csv", kPoses);
  }
};

TEST_F(Jacobian, ColumnsAreZCrossTheLeverPerRadian) {
  const Result r = posec({"jacobian", "arm.json", "poses.csv", "--joint", "hand", "--point", "0,0,0"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto csv = parse_csv(r.out);
  ASSERT_EQ(csv.size(), 1u + 3 * 6);
  EXPECT_EQ(csv[0], (std::vector<std::string>{"frame", "time", "row", "shoulder.angle", "elbow.angle"}));
  const double deg = std::numbers::pi / 180;
  const double poses[3][2] = {{0, 90}, {30, 60}, {90, 0}};
  for (std::size_t f = 0; f < 3; ++f) {
    const double a = poses[f][0] * deg;
    const double b = poses[f][1] * deg;
    const double elbow[2] = {std::cos(a), std::sin(a)};
    const double hand[2] = {elbow[0] + 0.5 * std::cos(a + b), elbow[1] + 0.5 * std::sin(a + b)};
    // z × (p − o): (−(p − o)y, (p − o)x, 0); the angular rows are z.
    const double expected[6][2] = {{-hand[1], -(hand[1] - elbow[1])}, {hand[0], hand[0] - elbow[0]}, {0, 0},
                                   {0, 0},      {0, 0},                   {1, 1}};
    const char* rows[6] = {"x", "y", "z", "wx", "wy", "wz"};
    for (std::size_t r6 = 0; r6 < 6; ++r6) {
      const auto& row = csv[1 + f * 6 + r6];
      EXPECT_EQ(row[0], std::to_string(f));
      EXPECT_EQ(row[2], rows[r6]);
      for (std::size_t c = 0; c < 2; ++c) {
        EXPECT_NEAR(std::stod(row[3 + c]), expected[r6][c], 1e-12) << "frame " << f << " row " << rows[r6];
      }
    }
  }
}

TEST_F(Jacobian, FramesAndRestPose) {
  const Result range = posec({"jacobian", "arm.json", "poses.csv", "--joint", "elbow", "--frames", "1:2", "-o", "j.csv"});
  ASSERT_EQ(range.status, 0) << range.err;
  const auto csv = parse_csv(slurp(dir_ / "j.csv"));
  ASSERT_EQ(csv.size(), 7u);
  EXPECT_EQ(csv[1][0], "0");  // the range's frames count from 0
  EXPECT_NEAR(std::stod(csv[1][3]), -std::sin(30 * std::numbers::pi / 180), 1e-12);
  const Result rest = posec({"jacobian", "arm.json", "--joint", "hand"});
  ASSERT_EQ(rest.status, 0) << rest.err;
  EXPECT_EQ(parse_csv(rest.out).size(), 7u);  // one frame: the rest pose
}

TEST_F(Jacobian, ErrorsNameTheOptionAndWriteNothing) {
  const Result joint = posec({"jacobian", "arm.json", "--joint", "hnd", "-o", "j.csv"});
  EXPECT_EQ(joint.status, 2);
  EXPECT_NE(joint.err.find("posec: error: --joint \"hnd\": no such joint in the skeleton (did you mean \"hand\"?)"),
            std::string::npos)
      << joint.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "j.csv"));
  const Result point = posec({"jacobian", "arm.json", "--joint", "hand", "--point", "1,x,2"});
  EXPECT_EQ(point.status, 2);
  EXPECT_NE(point.err.find("--point \"1,x,2\": expected three numbers x,y,z"), std::string::npos) << point.err;
  const Result two = posec({"jacobian", "arm.json", "poses.csv", "poses.csv", "--joint", "hand"});
  EXPECT_EQ(two.status, 2);
}

}  // namespace
