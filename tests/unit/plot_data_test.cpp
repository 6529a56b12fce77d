// `posec plot`'s curves as the library gives them: DoF values as the pose file has them (clamped
// where they leave their limits), and joints' speeds and velocities against central differences of
// the world-matrix CSV's positions, worked out here.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "posec/pipeline/compile.hpp"
#include "posec/pipeline/plot.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

// frame → joint → (x, y, z) from a `--csv positions` file (frame, time, joint, x, y, z).
std::vector<std::map<std::string, std::array<double, 3>>> positions(const std::string& csv) {
  std::vector<std::map<std::string, std::array<double, 3>>> out;
  for (const std::vector<std::string>& cells : test::csv_rows(csv)) {
    const auto f = static_cast<std::size_t>(std::stoul(cells[0]));
    if (out.size() <= f) out.resize(f + 1);
    out[f][cells[2]] = {std::stod(cells[3]), std::stod(cells[4]), std::stod(cells[5])};
  }
  return out;
}

PlotRunOptions walk() {
  PlotRunOptions o;
  o.input.skeleton_path = (test::source_dir() / "samples/humanoid/humanoid.skeleton.json").string();
  o.input.pose_paths = {(test::source_dir() / "samples/humanoid/walk.pose.csv").string()};
  return o;
}

TEST(PlotData, SpeedAndVelocityAreTheCentralDifferencesOfThePositions) {
  const test::ScratchDir dir("posec_plot_data");
  CompileOptions compile_options = walk().input;
  compile_options.write.output_path = (dir.path() / "p.csv").string();
  compile_options.write.csv.layout = CsvLayout::Positions;
  compile(compile_options);
  const auto p = positions(test::read_text(dir.path() / "p.csv"));

  PlotRunOptions o = walk();
  o.quantity = Quantity::Speed;
  o.joints = {"foot_l", "hips"};
  const PlotData speed = plot_data(o);
  o.quantity = Quantity::Velocity;
  const PlotData velocity = plot_data(o);
  ASSERT_EQ(speed.series.size(), 2u);
  ASSERT_EQ(velocity.series.size(), 6u);
  EXPECT_EQ(speed.series[0].name, "foot_l speed");
  EXPECT_EQ(speed.series[0].unit, "m/s");
  EXPECT_EQ(velocity.series[4].name, "hips.vy");
  const double dt = speed.seconds_per_frame;
  ASSERT_GT(p.size(), 3u);
  for (std::size_t j = 0; j < 2; ++j) {
    const std::string joint = o.joints[j];
    ASSERT_EQ(speed.series[j].values.size(), p.size());
    for (std::size_t f = 1; f + 1 < p.size(); ++f) {
      double v[3];
      for (int c = 0; c < 3; ++c) v[c] = (p[f + 1].at(joint)[c] - p[f - 1].at(joint)[c]) / (2 * dt);
      EXPECT_NEAR(speed.series[j].values[f], std::hypot(v[0], v[1], v[2]), 1e-9) << joint << " frame " << f;
      for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(velocity.series[3 * j + c].values[f], v[c], 1e-9);
    }
  }
}

TEST(PlotData, DofValuesOutsideTheirLimitsAreClampedAndMarked) {
  const test::ScratchDir dir("posec_plot_limits");
  PlotRunOptions o;
  o.input.skeleton_path = (test::source_dir() / "samples/arm/arm.skeleton.json").string();
  o.input.pose_paths = {dir.write("out.pose.csv", "elbow.angle\n10\n170\n-20\n")};
  o.dofs = {"elbow.angle"};
  const PlotData data = plot_data(o);
  ASSERT_EQ(data.series.size(), 1u);
  const PlotSeries& s = data.series[0];
  EXPECT_EQ(s.unit, "deg");
  ASSERT_TRUE(s.limits.has_value());
  EXPECT_EQ(s.limits->min, 0.0);  // the elbow: 0° to 150° (samples/arm)
  EXPECT_EQ(s.limits->max, 150.0);
  EXPECT_EQ(s.values, (std::vector<double>{10, 150, 0}));
  EXPECT_EQ(s.clamped, (std::vector<std::uint8_t>{0, 1, 1}));
}

TEST(PlotData, RefusesWhatItCannotPlot) {
  PlotRunOptions o = walk();
  EXPECT_THROW((void)plot_data(o), InputError);  // neither DoFs nor a quantity
  o.dofs = {"hips.tx"};
  o.quantity = Quantity::Speed;
  o.joints = {"hips"};
  EXPECT_THROW((void)plot_data(o), InputError);  // both
  o.dofs.clear();
  o.quantity = Quantity::Euler;
  EXPECT_THROW((void)plot_data(o), InputError);
  o.quantity = Quantity::Speed;
  o.joints = {"hip"};
  try {
    (void)plot_data(o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean \"hips\"?"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace posec
