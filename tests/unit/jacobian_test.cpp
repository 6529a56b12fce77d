// Analytic Jacobians against closed forms (a hinge about any axis: u × (x − o) and u; a prismatic
// joint: its axis) and against central finite differences of posec's scalar FK, the consistency
// check, on every joint type of the showcase skeleton at random poses, with quaternion components
// and with rotation increments, and on the first frames of every real BVH file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "posec/formats/bvh.hpp"
#include "posec/formats/skeleton_json.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/jacobian.hpp"
#include "unit/test_support.hpp"

namespace posec {
namespace {

Skeleton from_json(const std::string& text) { return read_skeleton_json(text, "test.skeleton.json"); }

Skeleton showcase() {
  const auto path = test::source_dir() / "samples/showcase/showcase.skeleton.json";
  return read_skeleton_json(test::read_text(path), "showcase.skeleton.json");
}

std::vector<double> jacobian(const Skeleton& skeleton, std::span<const double> phi, std::size_t joint,
                             const glm::dvec3& point, const JacobianOptions& options = {}) {
  JacobianWorkspace workspace;
  workspace.compute(skeleton, phi, options);
  std::vector<double> out(6 * workspace.column_count());
  workspace.joint_jacobian(joint, point, out);
  return out;
}

// World position of `point` in `joint`'s frame and the 3×3 matrix, for finite differences.
struct Pose {
  double x[3];
  double m[9];
};
Pose pose_of(const Skeleton& skeleton, std::span<const double> phi, std::size_t joint, const glm::dvec3& point) {
  std::vector<Affine> world(skeleton.joint_count());
  evaluate_pose(skeleton, phi, world);
  const Affine& w = world[joint];
  Pose p{};
  for (int r = 0; r < 3; ++r) {
    p.x[r] = w(r, 0) * point.x + w(r, 1) * point.y + w(r, 2) * point.z + w(r, 3);
    for (int c = 0; c < 3; ++c) p.m[r * 3 + c] = w(r, c);
  }
  return p;
}

// 3×3 inverse by cofactors (a test's own, independent of the Eigen inside the library).
void inverse3(const double* m, double* out) {
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  out[0] = (m[4] * m[8] - m[5] * m[7]) / det;
  out[1] = (m[2] * m[7] - m[1] * m[8]) / det;
  out[2] = (m[1] * m[5] - m[2] * m[4]) / det;
  out[3] = (m[5] * m[6] - m[3] * m[8]) / det;
  out[4] = (m[0] * m[8] - m[2] * m[6]) / det;
  out[5] = (m[2] * m[3] - m[0] * m[5]) / det;
  out[6] = (m[3] * m[7] - m[4] * m[6]) / det;
  out[7] = (m[1] * m[6] - m[0] * m[7]) / det;
  out[8] = (m[0] * m[4] - m[1] * m[3]) / det;
}

// The angular rows from a change of a 3×3 matrix: the axial vector of the skew part of dM·M⁻¹.
std::array<double, 3> angular_rows(const double dm[9], const double m[9]) {
  double inverse[9];
  inverse3(m, inverse);
  double g[9] = {};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      for (int k = 0; k < 3; ++k) g[r * 3 + c] += dm[r * 3 + k] * inverse[k * 3 + c];
    }
  }
  return {0.5 * (g[7] - g[5]), 0.5 * (g[2] - g[6]), 0.5 * (g[3] - g[1])};
}

// One column by central differences: `perturb(phi, h)` moves Φ by h along the column.
template <class Perturb>
std::array<double, 6> difference_column(const Skeleton& skeleton, std::vector<double> phi, std::size_t joint,
                                        const glm::dvec3& point, double h, Perturb perturb) {
  std::vector<double> plus = phi;
  std::vector<double> minus = phi;
  perturb(plus, h);
  perturb(minus, -h);
  const Pose p = pose_of(skeleton, plus, joint, point);
  const Pose m = pose_of(skeleton, minus, joint, point);
  const Pose at = pose_of(skeleton, phi, joint, point);
  std::array<double, 6> column{};
  for (int r = 0; r < 3; ++r) column[static_cast<std::size_t>(r)] = (p.x[r] - m.x[r]) / (2 * h);
  double dm[9];
  for (int i = 0; i < 9; ++i) dm[i] = (p.m[i] - m.m[i]) / (2 * h);
  const std::array<double, 3> angular = angular_rows(dm, at.m);
  std::copy(angular.begin(), angular.end(), column.begin() + 3);
  return column;
}

// The world position of `point` and the 3×3 matrix of every joint.
std::vector<Pose> poses_of(const Skeleton& skeleton, std::span<const double> phi, const glm::dvec3& point) {
  std::vector<Affine> world(skeleton.joint_count());
  evaluate_pose(skeleton, phi, world);
  std::vector<Pose> poses(world.size());
  for (std::size_t j = 0; j < world.size(); ++j) {
    for (int r = 0; r < 3; ++r) {
      poses[j].x[r] = world[j](r, 0) * point.x + world[j](r, 1) * point.y + world[j](r, 2) * point.z + world[j](r, 3);
      for (int c = 0; c < 3; ++c) poses[j].m[r * 3 + c] = world[j](r, c);
    }
  }
  return poses;
}

// Every column of every joint's Jacobian at `point` against central differences (a step of 1e-6 in
// Φ's units, 1e-6 rad for angles), within 1e-6 of the column's scale.
void expect_matches_differences(const Skeleton& skeleton, const std::vector<double>& phi, const glm::dvec3& point,
                                const std::string& what) {
  const std::size_t n = jacobian_columns(skeleton).names.size();
  ASSERT_EQ(n, skeleton.dof_count());
  JacobianWorkspace workspace;
  workspace.compute(skeleton, phi);
  std::vector<std::vector<double>> analytic(skeleton.joint_count(), std::vector<double>(6 * n));
  for (std::size_t joint = 0; joint < skeleton.joint_count(); ++joint) workspace.joint_jacobian(joint, point, analytic[joint]);
  const std::vector<Pose> at = poses_of(skeleton, phi, point);
  for (std::size_t d = 0; d < n; ++d) {
    const bool angle = skeleton.dofs()[d].kind == DofKind::Angle;
    const double per = angle ? 1.0 / radians_per(skeleton.angle_unit()) : 1.0;  // Φ units per radian
    const double h = 1e-6 * per;
    std::vector<double> plus = phi;
    std::vector<double> minus = phi;
    plus[d] += h;
    minus[d] -= h;
    const std::vector<Pose> p = poses_of(skeleton, plus, point);
    const std::vector<Pose> m = poses_of(skeleton, minus, point);
    for (std::size_t joint = 0; joint < skeleton.joint_count(); ++joint) {
      std::array<double, 6> fd{};
      for (int r = 0; r < 3; ++r) fd[static_cast<std::size_t>(r)] = (p[joint].x[r] - m[joint].x[r]) / (2 * h) * per;
      double dm[9];
      for (int i = 0; i < 9; ++i) dm[i] = (p[joint].m[i] - m[joint].m[i]) / (2 * h) * per;
      const std::array<double, 3> angular = angular_rows(dm, at[joint].m);
      std::copy(angular.begin(), angular.end(), fd.begin() + 3);
      double scale = 1.0;
      for (const double v : fd) scale = std::max(scale, std::abs(v));
      for (std::size_t r = 0; r < 6; ++r) {
        ASSERT_NEAR(analytic[joint][r * n + d], fd[r], 1e-6 * scale)
            << what << ": joint " << skeleton.joints()[joint].name << ", column " << skeleton.dofs()[d].full_name
            << ", row " << r;
      }
    }
  }
}

TEST(Jacobian, HingeAboutAnyAxisIsUCrossTheLever) {
  const Skeleton skeleton = from_json(R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"},
    "joints": [{"name": "base", "type": "hinge", "axis": [1, 2, 2], "offset": [0.5, -1, 2]},
               {"name": "tip", "parent": "base", "type": "fixed", "offset": [0.3, 0.4, 0.1]}]})");
  const std::vector<double> phi = {0.7};
  const std::vector<double> j = jacobian(skeleton, phi, 1, {0.0, 0.0, 0.25});
  const Pose tip = pose_of(skeleton, phi, 1, {0.0, 0.0, 0.25});
  const double u[3] = {1.0 / 3, 2.0 / 3, 2.0 / 3};
  const double lever[3] = {tip.x[0] - 0.5, tip.x[1] + 1.0, tip.x[2] - 2.0};
  const double cross[3] = {u[1] * lever[2] - u[2] * lever[1], u[2] * lever[0] - u[0] * lever[2],
                           u[0] * lever[1] - u[1] * lever[0]};
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(j[static_cast<std::size_t>(r)], cross[r], 1e-15);
    EXPECT_NEAR(j[static_cast<std::size_t>(3 + r)], u[r], 1e-15);
  }
}

TEST(Jacobian, AnglesArePerRadianWhateverTheFileUnit) {
  const Skeleton skeleton = from_json(R"({"format": "posec-skeleton", "version": 1,
    "joints": [{"name": "elbow", "type": "hinge", "axis": "z"},
               {"name": "hand", "parent": "elbow", "type": "fixed", "offset": [2, 0, 0]}]})");
  const std::vector<double> phi = {90.0};  // degrees: the hand is at (0, 2, 0)
  const std::vector<double> j = jacobian(skeleton, phi, 1, {0, 0, 0});
  EXPECT_NEAR(j[0], -2.0, 1e-15);  // z × (0, 2, 0) = (−2, 0, 0) per radian
  EXPECT_NEAR(j[1], 0.0, 1e-15);
  EXPECT_NEAR(j[5], 1.0, 1e-15);
}

TEST(Jacobian, PrismaticMovesAlongItsWorldAxis) {
  const Skeleton skeleton = from_json(R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"},
    "joints": [{"name": "turn", "type": "hinge", "axis": "z", "rest": {"angle": 0.5}},
               {"name": "slide", "parent": "turn", "type": "prismatic", "axis": "x", "offset": [0, 1, 0]}]})");
  const std::vector<double> j = jacobian(skeleton, skeleton.rest_pose(), 1, {0, 0, 0});
  EXPECT_NEAR(j[0 * 2 + 1], std::cos(0.5), 1e-15);
  EXPECT_NEAR(j[1 * 2 + 1], std::sin(0.5), 1e-15);
  EXPECT_NEAR(j[2 * 2 + 1], 0.0, 1e-15);
  for (int r = 3; r < 6; ++r) EXPECT_EQ(j[static_cast<std::size_t>(r) * 2 + 1], 0.0);
}

TEST(Jacobian, EveryJointTypeMatchesFiniteDifferences) {
  const Skeleton skeleton = showcase();
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const std::vector<double> phi = test::random_pose(skeleton, rng);
    expect_matches_differences(skeleton, phi, {0.05, -0.1, 0.2}, "showcase pose " + std::to_string(trial));
  }
}

TEST(Jacobian, QuaternionIncrementsRotateAboutTheFramesAxes) {
  const Skeleton skeleton = from_json(R"({"format": "posec-skeleton", "version": 1, "units": {"angle": "rad"},
    "joints": [{"name": "base", "type": "hinge", "axis": "y", "rest": {"angle": 0.4}},
               {"name": "ball", "parent": "base", "type": "ball", "rotation": "quaternion", "offset": [0, 1, 0],
                "rest": {"qx": 0.2, "qy": -0.3, "qz": 0.1, "qw": 0.9}},
               {"name": "tip", "parent": "ball", "type": "fixed", "offset": [0.5, 0.2, -0.1]}]})");
  JacobianOptions options;
  options.quaternion_increments = true;
  const JacobianColumns columns = jacobian_columns(skeleton, options);
  ASSERT_EQ(columns.names, (std::vector<std::string>{"base.angle", "ball.q.rx", "ball.q.ry", "ball.q.rz"}));
  const std::vector<double> phi = skeleton.rest_pose();
  const std::vector<double> j = jacobian(skeleton, phi, 2, {0, 0, 0}, options);
  for (int axis = 0; axis < 3; ++axis) {
    // q ← exp(h/2 · e_axis) ⊗ q, the rotation turned by h about the frame's own axis.
    const auto perturb = [axis](std::vector<double>& p, double h) {
      const double s = std::sin(h / 2);
      const double e[3] = {axis == 0 ? s : 0.0, axis == 1 ? s : 0.0, axis == 2 ? s : 0.0};
      const double ew = std::cos(h / 2);
      const double qx = p[1], qy = p[2], qz = p[3], qw = p[4];
      p[1] = ew * qx + e[0] * qw + e[1] * qz - e[2] * qy;
      p[2] = ew * qy - e[0] * qz + e[1] * qw + e[2] * qx;
      p[3] = ew * qz + e[0] * qy - e[1] * qx + e[2] * qw;
      p[4] = ew * qw - e[0] * qx - e[1] * qy - e[2] * qz;
    };
    const std::array<double, 6> fd = difference_column(skeleton, phi, 2, {0, 0, 0}, 1e-6, perturb);
    for (int r = 0; r < 6; ++r) {
      EXPECT_NEAR(j[static_cast<std::size_t>(r) * 4 + 1 + static_cast<std::size_t>(axis)], fd[static_cast<std::size_t>(r)],
                  1e-8)
          << "axis " << axis << ", row " << r;
    }
  }
}

TEST(Jacobian, DegenerateFramesAreRefusedByName) {
  const Skeleton skeleton = from_json(R"({"format": "posec-skeleton", "version": 1,
    "joints": [{"name": "squash", "type": "scale", "axis": "x"},
               {"name": "arm", "parent": "squash", "type": "hinge", "axis": "z"}]})");
  JacobianWorkspace workspace;
  try {
    workspace.compute(skeleton, std::vector<double>{0.0, 10.0});
    FAIL() << "a zero scale was differentiated";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("joint \"squash\""), std::string::npos) << e.what();
  }
}

TEST(Jacobian, RealBvhFirstFramesMatchFiniteDifferences) {
  const auto files = test::bvh_data_files();
  if (files.empty()) GTEST_SKIP() << "no real BVH folder (set POSEC_TEST_DATA)";
  std::size_t checked = 0;
  for (const auto& path : files) {
    BvhDocument document;
    try {
      document = read_bvh(test::read_text(path), path.filename().string(), {}, {});
    } catch (const std::exception&) {
      continue;  // the files posec refuses are the reader tests' business
    }
    const std::size_t frames = std::min<std::size_t>(2, document.clip.frame_count());
    for (std::size_t f = 0; f < frames; ++f) {
      const std::span<const double> phi = document.clip.frame(f);
      expect_matches_differences(document.skeleton, {phi.begin(), phi.end()}, {1.0, 2.0, 3.0},
                                 path.filename().string() + " frame " + std::to_string(f));
    }
    ++checked;
  }
  EXPECT_GE(checked, files.size() / 2) << "most real files should read";
  RecordProperty("files_checked", static_cast<int>(checked));
}

}  // namespace
}  // namespace posec
