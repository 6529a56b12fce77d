// Kinematic quantities against motions whose answers are known in closed form: a hinge turning at
// a constant rate about any axis, a rotation accelerating uniformly, a prismatic joint at constant
// speed, a parabolic root translation (with unequal time steps too), a screw, and a quaternion slerp
// at a constant rate. Within 1e-9 where the difference formulas are exact (polynomials of degree
// ≤ 2, rotation vectors linear or quadratic in time), within their truncation error otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "posec/model/kinematics.hpp"

namespace posec {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 unit(Vec3 v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// The rotation by `angle` about unit axis u (Rodrigues), with translation t.
Affine rotation(const Vec3& u, double angle, const Vec3& t = {0, 0, 0}) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double k = 1 - c;
  Affine m;
  m(0, 0) = c + u[0] * u[0] * k;
  m(0, 1) = u[0] * u[1] * k - u[2] * s;
  m(0, 2) = u[0] * u[2] * k + u[1] * s;
  m(1, 0) = u[1] * u[0] * k + u[2] * s;
  m(1, 1) = c + u[1] * u[1] * k;
  m(1, 2) = u[1] * u[2] * k - u[0] * s;
  m(2, 0) = u[2] * u[0] * k - u[1] * s;
  m(2, 1) = u[2] * u[1] * k + u[0] * s;
  m(2, 2) = c + u[2] * u[2] * k;
  m(0, 3) = t[0];
  m(1, 3) = t[1];
  m(2, 3) = t[2];
  return m;
}

KinematicsOptions all_quantities(ReferenceFrame frame = ReferenceFrame::World) {
  KinematicsOptions options;
  options.quantities = parse_quantities("positions,quaternions,velocity,acceleration,angular-velocity,angular-acceleration");
  options.frame = frame;
  return options;
}

// One joint's matrices at the given times through the stream: every frame's quantities.
std::vector<JointKinematics> run(const std::vector<double>& times, const std::function<Affine(double)>& motion,
                                 const KinematicsOptions& options = all_quantities()) {
  KinematicsStream stream({"j"}, {-1}, options);
  std::vector<JointKinematics> out;
  std::vector<JointKinematics> joints;
  std::size_t frame = 0;
  double time = 0;
  for (const double t : times) {
    const Affine m = motion(t);
    stream.push(t, std::span<const Affine>(&m, 1));
    while (stream.pop(frame, time, joints)) out.push_back(joints[0]);
  }
  stream.finish();
  while (stream.pop(frame, time, joints)) out.push_back(joints[0]);
  return out;
}

std::vector<double> uniform_times(std::size_t n, double step) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * step;
  return t;
}

void expect_vec(const Vec3& got, const Vec3& want, double tolerance, const std::string& what) {
  for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << " [" << c << "]";
}

TEST(Kinematics, HingeAtConstantRateAboutAnyAxis) {
  const Vec3 u = unit({1, -2, 2});
  const double omega = 3.0;
  const Vec3 lever = {0.4, 0.1, -0.3};  // a point fixed in the turning frame
  const double h = 1.0 / 120;
  const auto times = uniform_times(40, h);
  // The point's frame: rotation about u, then the lever: its position turns about the axis.
  const auto motion = [&](double t) {
    Affine m = rotation(u, omega * t);
    const Affine r = m;
    for (int row = 0; row < 3; ++row) m(row, 3) = r(row, 0) * lever[0] + r(row, 1) * lever[1] + r(row, 2) * lever[2];
    return m;
  };
  const auto frames = run(times, motion);
  ASSERT_EQ(frames.size(), times.size());
  // The distance from the axis and the centripetal acceleration ω² r towards it.
  const double along = lever[0] * u[0] + lever[1] * u[1] + lever[2] * u[2];
  const Vec3 radial = {lever[0] - along * u[0], lever[1] - along * u[1], lever[2] - along * u[2]};
  const double r = std::sqrt(radial[0] * radial[0] + radial[1] * radial[1] + radial[2] * radial[2]);
  const double v_error = h * h * omega * omega * omega * r;  // one-sided: h²/3 |p'''|
  const double a_error = h * h * omega * omega * omega * omega * r;  // 4-point one-sided: 11/12 h² |p''''|
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const JointKinematics& k = frames[i];
    expect_vec(k.angular_velocity, {omega * u[0], omega * u[1], omega * u[2]}, 1e-9 * omega, "ω");
    expect_vec(k.angular_acceleration, {0, 0, 0}, 1e-9 * omega / h, "α");
    // v = ω × p, a = ω × (ω × p) = −ω² (the radial part of p).
    const Vec3& p = k.position;
    const Vec3 w = {omega * u[0], omega * u[1], omega * u[2]};
    const Vec3 v = {w[1] * p[2] - w[2] * p[1], w[2] * p[0] - w[0] * p[2], w[0] * p[1] - w[1] * p[0]};
    const double pa = p[0] * u[0] + p[1] * u[1] + p[2] * u[2];
    const Vec3 a = {-omega * omega * (p[0] - pa * u[0]), -omega * omega * (p[1] - pa * u[1]),
                    -omega * omega * (p[2] - pa * u[2])};
    expect_vec(k.velocity, v, v_error, "v frame " + std::to_string(i));
    expect_vec(k.acceleration, a, a_error, "a frame " + std::to_string(i));
  }
}

TEST(Kinematics, UniformlyAcceleratedRotationIsExact) {
  const Vec3 u = unit({0.3, 0.9, -0.2});
  const double alpha = 2.5;
  const auto frames = run(uniform_times(12, 0.05), [&](double t) { return rotation(u, 0.5 * alpha * t * t); });
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t = static_cast<double>(i) * 0.05;
    expect_vec(frames[i].angular_velocity, {alpha * t * u[0], alpha * t * u[1], alpha * t * u[2]}, 1e-9, "ω");
    expect_vec(frames[i].angular_acceleration, {alpha * u[0], alpha * u[1], alpha * u[2]}, 1e-9, "α");
  }
}

TEST(Kinematics, ParabolicTranslationIsExactWithUnequalSteps) {
  const Vec3 p0 = {1, -2, 0.5};
  const Vec3 v0 = {0.3, 4, -1};
  const Vec3 g = {0, -9.81, 0.2};
  const std::vector<double> times = {0, 0.01, 0.035, 0.04, 0.1, 0.13, 0.2, 0.201, 0.25};
  const auto frames = run(times, [&](double t) {
    return rotation({1, 0, 0}, 0, {p0[0] + v0[0] * t + 0.5 * g[0] * t * t, p0[1] + v0[1] * t + 0.5 * g[1] * t * t,
                                   p0[2] + v0[2] * t + 0.5 * g[2] * t * t});
  });
  ASSERT_EQ(frames.size(), times.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t = times[i];
    expect_vec(frames[i].velocity, {v0[0] + g[0] * t, v0[1] + g[1] * t, v0[2] + g[2] * t}, 1e-9 * 10, "v");
    expect_vec(frames[i].acceleration, g, 1e-9 * 10, "a");
    expect_vec(frames[i].angular_velocity, {0, 0, 0}, 0.0, "ω");
  }
}

TEST(Kinematics, PrismaticAndScrewAtConstantSpeed) {
  const Vec3 u = unit({2, 1, 2});
  const double speed = 0.7;
  const double omega = 1.3;
  const double pitch = 0.25;  // advance per turn
  const auto prismatic = run(uniform_times(10, 1.0 / 30), [&](double t) {
    return rotation(u, 0, {u[0] * speed * t, u[1] * speed * t, u[2] * speed * t});
  });
  for (const JointKinematics& k : prismatic) {
    expect_vec(k.velocity, {u[0] * speed, u[1] * speed, u[2] * speed}, 1e-9, "v");
    expect_vec(k.acceleration, {0, 0, 0}, 1e-9, "a");
  }
  const double advance = pitch * omega / (2 * std::numbers::pi);
  const auto screw = run(uniform_times(10, 1.0 / 30), [&](double t) {
    return rotation(u, omega * t, {u[0] * advance * t, u[1] * advance * t, u[2] * advance * t});
  });
  for (const JointKinematics& k : screw) {
    expect_vec(k.angular_velocity, {omega * u[0], omega * u[1], omega * u[2]}, 1e-9, "ω");
    expect_vec(k.velocity, {u[0] * advance, u[1] * advance, u[2] * advance}, 1e-9, "v on the axis");
  }
}

TEST(Kinematics, SlerpAtConstantRateInTheWorldAndTheJointsAxes) {
  // q(t) = exp(t·ω_body)·… : R(t) = R0 · rotation(n, θ t), whose body angular velocity is θ n and
  // world angular velocity R0 θ n (constant in both, since R(t) commutes with rotation about n).
  const Vec3 n = unit({0.2, -0.5, 0.8});
  const double theta = 2.0;
  const Affine r0 = rotation(unit({1, 1, 0}), 0.9);
  const auto motion = [&](double t) { return r0 * rotation(n, theta * t); };
  const auto times = uniform_times(9, 1.0 / 60);
  const auto world = run(times, motion);
  const Vec3 w = {theta * (r0(0, 0) * n[0] + r0(0, 1) * n[1] + r0(0, 2) * n[2]),
                  theta * (r0(1, 0) * n[0] + r0(1, 1) * n[1] + r0(1, 2) * n[2]),
                  theta * (r0(2, 0) * n[0] + r0(2, 1) * n[1] + r0(2, 2) * n[2])};
  for (const JointKinematics& k : world) expect_vec(k.angular_velocity, w, 1e-9, "world ω");
  const auto local = run(times, motion, all_quantities(ReferenceFrame::Local));
  for (const JointKinematics& k : local) expect_vec(k.angular_velocity, {theta * n[0], theta * n[1], theta * n[2]}, 1e-9, "body ω");
}

TEST(Kinematics, QuaternionsFollowThePreviousFramesSign) {
  // More than a full turn: q would change hemisphere at half a turn without the continuity rule.
  const Vec3 u = unit({0, 0, 1});
  const auto frames = run(uniform_times(50, 0.1), [&](double t) { return rotation(u, 1.5 * t); });
  EXPECT_GE(frames.front().quaternion[3], 0.0);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const auto& a = frames[i - 1].quaternion;
    const auto& b = frames[i].quaternion;
    EXPECT_GT(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], 0.0) << "frame " << i;
  }
}

TEST(Kinematics, OneAndTwoFrames) {
  const auto one = run({0.0}, [](double) { return rotation({1, 0, 0}, 0.3, {1, 2, 3}); });
  ASSERT_EQ(one.size(), 1u);
  expect_vec(one[0].velocity, {0, 0, 0}, 0.0, "v");
  const auto two = run({0.0, 0.5}, [](double t) { return rotation({1, 0, 0}, t, {t, 0, 0}); });
  ASSERT_EQ(two.size(), 2u);
  for (const auto& k : two) {
    expect_vec(k.velocity, {1, 0, 0}, 1e-12, "v");
    expect_vec(k.angular_velocity, {1, 0, 0}, 1e-12, "ω");
    expect_vec(k.acceleration, {0, 0, 0}, 0.0, "a");
  }
}

TEST(Kinematics, SmoothingKeepsPolynomialsOfItsOrder) {
  KinematicsOptions options = all_quantities();
  options.smooth = SavitzkyGolay{7, 2};
  const auto frames = run(uniform_times(20, 0.1), [](double t) { return rotation({1, 0, 0}, 0, {t * t, 2 * t, 0}); },
                          options);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const double t = static_cast<double>(i) * 0.1;
    expect_vec(frames[i].velocity, {2 * t, 2, 0}, 1e-9, "v");
    expect_vec(frames[i].acceleration, {2, 0, 0}, 1e-9, "a");
  }
}

TEST(Kinematics, BadInputIsRefused) {
  EXPECT_THROW((void)parse_quantities("positions,speeed"), std::invalid_argument);
  EXPECT_THROW((void)parse_quantities("velocity,velocity"), std::invalid_argument);
  EXPECT_THROW((void)parse_quantities("euler:xxy"), std::invalid_argument);
  KinematicsStream stream({"j"}, {-1}, all_quantities());
  const Affine m;
  stream.push(0.0, std::span<const Affine>(&m, 1));
  try {
    stream.push(0.0, std::span<const Affine>(&m, 1));
    FAIL() << "a repeated time was taken";
  } catch (const KinematicsError& e) {
    EXPECT_EQ(e.frame, 1u);
  }
  Affine nan;
  nan(1, 3) = std::nan("");
  KinematicsStream other({"hips"}, {-1}, all_quantities());
  try {
    other.push(0.0, std::span<const Affine>(&nan, 1));
    FAIL() << "a NaN was taken";
  } catch (const KinematicsError& e) {
    EXPECT_NE(std::string(e.what()).find("joint \"hips\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace posec
