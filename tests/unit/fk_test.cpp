// Forward kinematics: W_joint = W_parent · L_joint over chains and trees, whole clips whatever the
// thread count, and the rest pose. Expected values come from closed-form local matrices and a 4×4
// product written here, not from posec's own operator*.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace {

constexpr double kTol = 1e-12;
constexpr double kPi = std::numbers::pi;

using Mat4 = std::array<std::array<double, 4>, 4>;

Mat4 identity4() {
  Mat4 m{};
  for (std::size_t i = 0; i < 4; ++i) m[i][i] = 1.0;
  return m;
}

// The full 4×4 product, independent of posec::operator*.
Mat4 mul4(const Mat4& a, const Mat4& b) {
  Mat4 out{};
  for (std::size_t r = 0; r < 4; ++r) {
    for (std::size_t c = 0; c < 4; ++c) {
      double sum = 0.0;
      for (std::size_t k = 0; k < 4; ++k) sum += a[r][k] * b[k][c];
      out[r][c] = sum;
    }
  }
  return out;
}

Mat4 from_rows(double m00, double m01, double m02, double m03, double m10, double m11, double m12,
               double m13, double m20, double m21, double m22, double m23) {
  Mat4 m{};
  m[0] = {m00, m01, m02, m03};
  m[1] = {m10, m11, m12, m13};
  m[2] = {m20, m21, m22, m23};
  m[3] = {0, 0, 0, 1};
  return m;
}

Mat4 translation(double x, double y, double z) { return from_rows(1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z); }
Mat4 rot_x(double t, double x, double y, double z) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return from_rows(1, 0, 0, x, 0, c, -s, y, 0, s, c, z);
}
Mat4 rot_y(double t, double x, double y, double z) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return from_rows(c, 0, s, x, 0, 1, 0, y, -s, 0, c, z);
}
Mat4 rot_z(double t, double x, double y, double z) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return from_rows(c, -s, 0, x, s, c, 0, y, 0, 0, 1, z);
}

std::string format(const double* m) {
  std::ostringstream out;
  out << std::setprecision(17);
  for (int r = 0; r < 3; ++r) {
    out << "    [";
    for (int c = 0; c < 4; ++c) out << (c == 0 ? "" : ", ") << m[r * 4 + c];
    out << "]\n";
  }
  return out.str();
}

::testing::AssertionResult MatrixNear(const char* actual_expr, const char* expected_expr,
                                      const posec::Affine& actual, const Mat4& expected) {
  std::ostringstream out;
  out << std::setprecision(17);
  bool ok = true;
  double flat[12];
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double a = actual(r, c);
      const double e = expected[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
      flat[r * 4 + c] = e;
      if (!(std::abs(a - e) <= kTol)) {
        ok = false;
        out << "\n  entry m" << r << c << ": actual " << a << ", expected " << e << ", difference "
            << (a - e);
      }
    }
  }
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << actual_expr << " differs from " << expected_expr << ":"
                                       << out.str() << "\n  actual:\n"
                                       << format(actual.m) << "  expected:\n"
                                       << format(flat);
}

#define EXPECT_MAT(actual, expected) EXPECT_PRED_FORMAT2(MatrixNear, actual, expected)

posec::Skeleton make_skeleton(const std::string& joints, const std::string& angle_unit = "rad") {
  const std::string text = R"({"format": "posec-skeleton", "version": 1, "units": {"angle": ")" +
                           angle_unit + R"("}, "joints": [)" + joints + "]}";
  return posec::read_skeleton_json(text, "fk_test.skeleton.json");
}

std::vector<double> pose(const posec::Skeleton& skeleton,
                         const std::vector<std::pair<std::string, double>>& values) {
  std::vector<double> phi = skeleton.rest_pose();
  for (const auto& [name, value] : values) {
    const auto index = skeleton.find_dof(name);
    if (!index) {
      ADD_FAILURE() << "no DoF named " << name;
      continue;
    }
    phi.at(*index) = value;
  }
  return phi;
}

std::vector<posec::Affine> world_of(const posec::Skeleton& skeleton, const std::vector<double>& phi) {
  std::vector<posec::Affine> world(skeleton.joint_count());
  posec::evaluate_pose(skeleton, phi, world);
  return world;
}

// ---------------------------------------------------------------------------------------------

TEST(FkAffine, ProductMatchesFullMatrixProduct) {
  posec::Affine a;
  posec::Affine b;
  Mat4 ma = identity4();
  Mat4 mb = identity4();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double va = 0.1 * (r * 4 + c) - 0.45 + 0.01 * r * c;
      const double vb = std::sin(1.0 + r * 4 + c);
      a(r, c) = va;
      b(r, c) = vb;
      ma[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = va;
      mb[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = vb;
    }
  }
  EXPECT_MAT(a * b, mul4(ma, mb));
  EXPECT_MAT(b * a, mul4(mb, ma));
}

TEST(FkAffine, DefaultIsIdentity) {
  const posec::Affine a;
  EXPECT_MAT(a, identity4());
}

// A chain: translation root → hinge z → hinge x → prismatic y.
constexpr const char* kChain = R"(
  {"name": "base", "type": "translation", "offset": [0.5, 0, -0.25]},
  {"name": "shoulder", "parent": "base", "type": "hinge", "axis": "z", "offset": [0, 1, 0]},
  {"name": "elbow", "parent": "shoulder", "type": "hinge", "axis": "x", "offset": [0, 0.8, 0.1]},
  {"name": "hand", "parent": "elbow", "type": "prismatic", "axis": "y", "offset": [0.05, 0.3, 0]})";

TEST(FkChain, WorldIsParentWorldTimesLocal) {
  const auto skeleton = make_skeleton(kChain);
  ASSERT_EQ(skeleton.joint_count(), 4U);
  ASSERT_EQ(skeleton.dof_count(), 6U);
  const std::vector<std::array<double, 6>> poses{
      {0, 0, 0, 0, 0, 0},
      {0.3, -1.2, 2.0, 0.7, -0.4, 0.25},
      {-2.0, 0.5, 0.125, -2.6, 1.9, -1.5},
      {1.0, 1.0, 1.0, 3.5, -3.3, 4.0}};
  for (const auto& p : poses) {
    const double tx = p[0];
    const double ty = p[1];
    const double tz = p[2];
    const double a1 = p[3];
    const double a2 = p[4];
    const double t3 = p[5];
    SCOPED_TRACE(::testing::Message() << "pose " << tx << ' ' << ty << ' ' << tz << ' ' << a1
                                      << ' ' << a2 << ' ' << t3);
    const auto phi = pose(skeleton, {{"base.tx", tx}, {"base.ty", ty}, {"base.tz", tz},
                                     {"shoulder.angle", a1}, {"elbow.angle", a2}, {"hand.t", t3}});
    const Mat4 l0 = translation(0.5 + tx, 0 + ty, -0.25 + tz);
    const Mat4 l1 = rot_z(a1, 0, 1, 0);
    const Mat4 l2 = rot_x(a2, 0, 0.8, 0.1);
    const Mat4 l3 = translation(0.05, 0.3 + t3, 0);
    const Mat4 w0 = l0;
    const Mat4 w1 = mul4(w0, l1);
    const Mat4 w2 = mul4(w1, l2);
    const Mat4 w3 = mul4(w2, l3);

    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), l0);
    EXPECT_MAT(posec::local_matrix(skeleton, 1, phi), l1);
    EXPECT_MAT(posec::local_matrix(skeleton, 2, phi), l2);
    EXPECT_MAT(posec::local_matrix(skeleton, 3, phi), l3);

    const auto world = world_of(skeleton, phi);
    EXPECT_MAT(world[0], w0);
    EXPECT_MAT(world[1], w1);
    EXPECT_MAT(world[2], w2);
    EXPECT_MAT(world[3], w3);
  }
}

TEST(FkChain, HandPositionWrittenOut) {
  // shoulder at 90° about z, elbow at 90° about x, hand slid by 0.2:
  // W_shoulder = T(0.5, 1, −0.25)·Rz(90°); the elbow is at shoulder + Rz(90°)·(0, 0.8, 0.1)
  // = (0.5 − 0.8, 1, −0.25 + 0.1); the hand at elbow + Rz(90°)·Rx(90°)·(0.05, 0.5, 0)
  // where Rx(90°)·(0.05, 0.5, 0) = (0.05, 0, 0.5) and Rz(90°)·(0.05, 0, 0.5) = (0, 0.05, 0.5).
  const auto skeleton = make_skeleton(kChain);
  const auto phi = pose(skeleton, {{"shoulder.angle", kPi / 2}, {"elbow.angle", kPi / 2},
                                   {"hand.t", 0.2}});
  const auto world = world_of(skeleton, phi);
  EXPECT_NEAR(world[2](0, 3), -0.3, kTol);
  EXPECT_NEAR(world[2](1, 3), 1.0, kTol);
  EXPECT_NEAR(world[2](2, 3), -0.15, kTol);
  EXPECT_NEAR(world[3](0, 3), -0.3, kTol);
  EXPECT_NEAR(world[3](1, 3), 1.05, kTol);
  EXPECT_NEAR(world[3](2, 3), 0.35, kTol);
}

// Two roots, children declared interleaved; a scaling joint above a hinge.
constexpr const char* kTree = R"(
  {"name": "a", "type": "hinge", "axis": "y", "offset": [1, 0, 0]},
  {"name": "b", "type": "hinge", "axis": "z", "offset": [0, 2, 0]},
  {"name": "c", "parent": "a", "type": "prismatic", "axis": "x", "offset": [0, 0.5, 0]},
  {"name": "d", "parent": "b", "type": "scale3", "offset": [0.1, 0.2, 0.3]},
  {"name": "e", "parent": "d", "type": "hinge", "axis": "x", "offset": [0, 1, 0]},
  {"name": "f", "parent": "a", "type": "fixed", "offset": [0, 0, 1]},
  {"name": "g", "parent": "c", "type": "hinge", "axis": "z", "offset": [0.3, 0, -0.2]})";

TEST(FkTree, TwoRootsWorldIsParentWorldTimesLocal) {
  const auto skeleton = make_skeleton(kTree);
  ASSERT_EQ(skeleton.joint_count(), 7U);
  const std::vector<std::array<double, 8>> poses{
      {0, 0, 0, 1, 1, 1, 0, 0},
      {0.6, -1.1, 0.4, 2.0, 0.5, 1.5, 2.2, -0.3},
      {-2.9, 3.1, -1.25, 0.25, 3.0, -1.0, -1.7, 1.8}};
  for (const auto& p : poses) {
    SCOPED_TRACE(::testing::Message() << "pose " << p[0] << ' ' << p[1] << ' ' << p[2] << ' '
                                      << p[3] << ' ' << p[4] << ' ' << p[5] << ' ' << p[6] << ' '
                                      << p[7]);
    const auto phi = pose(skeleton, {{"a.angle", p[0]}, {"b.angle", p[1]}, {"c.t", p[2]},
                                     {"d.sx", p[3]}, {"d.sy", p[4]}, {"d.sz", p[5]},
                                     {"e.angle", p[6]}, {"g.angle", p[7]}});
    const Mat4 la = rot_y(p[0], 1, 0, 0);
    const Mat4 lb = rot_z(p[1], 0, 2, 0);
    const Mat4 lc = translation(p[2], 0.5, 0);
    const Mat4 ld = from_rows(p[3], 0, 0, 0.1, 0, p[4], 0, 0.2, 0, 0, p[5], 0.3);
    const Mat4 le = rot_x(p[6], 0, 1, 0);
    const Mat4 lf = translation(0, 0, 1);
    const Mat4 lg = rot_z(p[7], 0.3, 0, -0.2);
    const Mat4 wa = la;
    const Mat4 wb = lb;
    const Mat4 wc = mul4(wa, lc);
    const Mat4 wd = mul4(wb, ld);
    const Mat4 we = mul4(wd, le);
    const Mat4 wf = mul4(wa, lf);
    const Mat4 wg = mul4(wc, lg);

    const auto world = world_of(skeleton, phi);
    EXPECT_MAT(world[0], wa);
    EXPECT_MAT(world[1], wb);
    EXPECT_MAT(world[2], wc);
    EXPECT_MAT(world[3], wd);
    EXPECT_MAT(world[4], we);
    EXPECT_MAT(world[5], wf);
    EXPECT_MAT(world[6], wg);
  }
}

TEST(FkTree, RootWorldEqualsLocal) {
  const auto skeleton = make_skeleton(kTree);
  const auto phi = pose(skeleton, {{"a.angle", 0.9}, {"b.angle", -2.2}});
  const auto world = world_of(skeleton, phi);
  EXPECT_MAT(world[0], rot_y(0.9, 1, 0, 0));
  EXPECT_MAT(world[1], rot_z(-2.2, 0, 2, 0));
}

// ---------------------------------------------------------------------------------------------
// evaluate_clip

// A skeleton with a mix of joint types, including quaternions (which FK normalises).
constexpr const char* kMixed = R"(
  {"name": "root", "type": "free", "rotation": "quaternion", "offset": [0, 1, 0]},
  {"name": "spine", "parent": "root", "type": "ball", "rotation": "zxy", "offset": [0, 0.3, 0]},
  {"name": "neck", "parent": "spine", "type": "universal", "axes": "xz", "offset": [0, 0.4, 0]},
  {"name": "head", "parent": "neck", "type": "scale3", "offset": [0, 0.1, 0]},
  {"name": "arm", "parent": "spine", "type": "hinge", "axis": [1, 2, 2], "offset": [0.2, 0.3, 0]},
  {"name": "fore", "parent": "arm", "type": "screw", "axis": "x", "pitch": 0.1, "offset": [0.3, 0, 0]},
  {"name": "hand", "parent": "fore", "type": "custom", "offset": [0.25, 0, 0],
   "channels": ["ty", {"op": "quaternion", "name": "q"}, "rz", {"op": "shear", "axis": "xy", "name": "k"}]},
  {"name": "prop", "type": "planar", "plane": "zx", "offset": [2, 0, 0]},
  {"name": "leaf", "parent": "prop", "type": "volume", "axis": "y", "offset": [0, 0.5, 0]})";

// A deterministic pseudo-random sequence (64-bit LCG), so the clip is the same on every platform.
class Lcg {
 public:
  double next(double lo, double hi) {
    state_ = state_ * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = static_cast<double>(state_ >> 11) / 9007199254740992.0;  // [0, 1)
    return lo + (hi - lo) * u;
  }

 private:
  std::uint64_t state_ = 0x9E3779B97F4A7C15ULL;
};

posec::Clip random_clip(const posec::Skeleton& skeleton, std::size_t frames) {
  posec::Clip clip;
  clip.rate = posec::FrameRate::per_second(30.0);
  clip.dof_count = skeleton.dof_count();
  Lcg random;
  const std::vector<double> rest = skeleton.rest_pose();
  for (std::size_t f = 0; f < frames; ++f) {
    auto row = clip.append_frame(rest);
    for (std::size_t d = 0; d < row.size(); ++d) {
      switch (skeleton.dofs()[d].kind) {
        case posec::DofKind::Angle: row[d] = random.next(-2 * kPi, 2 * kPi); break;
        case posec::DofKind::Length: row[d] = random.next(-2.0, 2.0); break;
        case posec::DofKind::Scale: row[d] = random.next(0.2, 3.0); break;
        case posec::DofKind::Shear: row[d] = random.next(-1.0, 1.0); break;
        case posec::DofKind::QuaternionComponent: row[d] = random.next(-1.5, 1.5); break;
      }
    }
  }
  return clip;
}

// A clip evaluation against evaluate_pose frame by frame. evaluate_clip takes the batched SIMD path
// (vector sines and cosines, the product associated differently), so entries agree within a few
// ulps of the matrix's scale per level of the chain, not bit for bit; fk_batch_test.cpp tests that
// path in depth.
void expect_clip_matches_poses(const posec::Skeleton& skeleton, const posec::Clip& clip,
                               std::size_t first_frame, std::size_t frame_count,
                               const std::vector<posec::Affine>& world) {
  const std::size_t joints = skeleton.joint_count();
  ASSERT_EQ(world.size(), frame_count * joints);
  std::vector<int> depth(joints, 1);
  for (std::size_t j = 0; j < joints; ++j) {
    const auto parent = skeleton.joints()[j].parent;
    if (parent >= 0) depth[j] = depth[static_cast<std::size_t>(parent)] + 1;
  }
  std::size_t mismatches = 0;
  std::vector<posec::Affine> expected(joints);
  for (std::size_t f = 0; f < frame_count; ++f) {
    posec::evaluate_pose(skeleton, clip.frame(first_frame + f), expected);
    for (std::size_t j = 0; j < joints; ++j) {
      const posec::Affine& got = world[f * joints + j];
      double scale = 1.0;
      for (double v : expected[j].m) scale = std::max(scale, std::fabs(v));
      const double tolerance = 8.0 * depth[j] * 2.220446049250313e-16 * scale;
      for (std::size_t i = 0; i < 12; ++i) {
        const bool same = std::fabs(got.m[i] - expected[j].m[i]) <= tolerance;
        if (!same && ++mismatches <= 10) {
          ADD_FAILURE() << std::setprecision(17) << "frame " << first_frame + f << ", joint "
                        << skeleton.joints()[j].name << ", entry " << i << ": evaluate_clip "
                        << got.m[i] << ", evaluate_pose " << expected[j].m[i];
        }
      }
    }
  }
  EXPECT_EQ(mismatches, 0U);
}

TEST(FkClip, MatchesEvaluatePoseForAnyThreadCount) {
  const auto skeleton = make_skeleton(kMixed);
  const std::size_t frames = 200;
  const auto clip = random_clip(skeleton, frames);
  ASSERT_EQ(clip.frame_count(), frames);
  for (unsigned threads : {1U, 2U, 7U, 0U}) {
    SCOPED_TRACE(::testing::Message() << "threads " << threads);
    std::vector<posec::Affine> world(frames * skeleton.joint_count());
    posec::evaluate_clip(skeleton, clip, 0, frames, world, threads);
    expect_clip_matches_poses(skeleton, clip, 0, frames, world);
  }
}

TEST(FkClip, ThreadCountsGiveIdenticalResults) {
  const auto skeleton = make_skeleton(kMixed);
  const std::size_t frames = 203;
  const auto clip = random_clip(skeleton, frames);
  std::vector<posec::Affine> one(frames * skeleton.joint_count());
  posec::evaluate_clip(skeleton, clip, 0, frames, one, 1);
  for (unsigned threads : {2U, 3U, 7U, 16U}) {
    SCOPED_TRACE(::testing::Message() << "threads " << threads);
    std::vector<posec::Affine> many(frames * skeleton.joint_count());
    posec::evaluate_clip(skeleton, clip, 0, frames, many, threads);
    ASSERT_EQ(many.size(), one.size());
    EXPECT_EQ(std::memcmp(many.data(), one.data(), one.size() * sizeof(posec::Affine)), 0);
  }
}

TEST(FkClip, SubRangeOfFrames) {
  const auto skeleton = make_skeleton(kMixed);
  const std::size_t frames = 200;
  const auto clip = random_clip(skeleton, frames);
  for (unsigned threads : {1U, 2U, 7U}) {
    SCOPED_TRACE(::testing::Message() << "threads " << threads);
    std::vector<posec::Affine> world(101 * skeleton.joint_count());
    posec::evaluate_clip(skeleton, clip, 37, 101, world, threads);
    expect_clip_matches_poses(skeleton, clip, 37, 101, world);
  }
}

TEST(FkClip, FewerFramesThanThreads) {
  const auto skeleton = make_skeleton(kMixed);
  const auto clip = random_clip(skeleton, 5);
  for (std::size_t count : {std::size_t{1}, std::size_t{3}}) {
    SCOPED_TRACE(::testing::Message() << "frames " << count);
    std::vector<posec::Affine> world(count * skeleton.joint_count());
    posec::evaluate_clip(skeleton, clip, 1, count, world, 7);
    expect_clip_matches_poses(skeleton, clip, 1, count, world);
  }
}

TEST(FkClip, MatchesClosedFormChain) {
  const auto skeleton = make_skeleton(kChain);
  posec::Clip clip;
  clip.dof_count = skeleton.dof_count();
  const std::size_t frames = 200;
  for (std::size_t f = 0; f < frames; ++f) {
    auto row = clip.append_frame(skeleton.rest_pose());
    const double t = static_cast<double>(f) / 30.0;
    row[0] = 0.1 * t;
    row[1] = -0.05 * t;
    row[2] = 0.02 * t;
    row[3] = 2.0 * std::sin(t);
    row[4] = -3.0 * std::cos(1.3 * t);
    row[5] = 0.5 * t - 1.0;
  }
  std::vector<posec::Affine> world(frames * skeleton.joint_count());
  posec::evaluate_clip(skeleton, clip, 0, frames, world, 2);
  for (std::size_t f = 0; f < frames; f += 17) {
    SCOPED_TRACE(::testing::Message() << "frame " << f);
    const auto row = clip.frame(f);
    const Mat4 w0 = translation(0.5 + row[0], row[1], -0.25 + row[2]);
    const Mat4 w1 = mul4(w0, rot_z(row[3], 0, 1, 0));
    const Mat4 w2 = mul4(w1, rot_x(row[4], 0, 0.8, 0.1));
    const Mat4 w3 = mul4(w2, translation(0.05, 0.3 + row[5], 0));
    EXPECT_MAT(world[f * 4 + 0], w0);
    EXPECT_MAT(world[f * 4 + 1], w1);
    EXPECT_MAT(world[f * 4 + 2], w2);
    EXPECT_MAT(world[f * 4 + 3], w3);
  }
}

// ---------------------------------------------------------------------------------------------
// rest_pose

TEST(FkRestPose, Defaults) {
  const auto skeleton = make_skeleton(R"(
    {"name": "h", "type": "hinge", "axis": "x"},
    {"name": "b", "parent": "h", "type": "ball", "rotation": "quaternion"},
    {"name": "s", "parent": "b", "type": "scale", "axis": "y"},
    {"name": "s3", "parent": "s", "type": "scale3"},
    {"name": "v", "parent": "s3", "type": "volume", "axis": [1, 1, 0]},
    {"name": "t", "parent": "v", "type": "translation"},
    {"name": "sh", "parent": "t", "type": "shear", "terms": ["xy"]},
    {"name": "c", "parent": "sh", "type": "custom",
     "channels": ["sx", "tx", {"op": "scale", "axis": "z", "name": "k"}, {"op": "quaternion", "name": "q"}, "rz"]})");
  const std::vector<std::pair<std::string, double>> expected{
      {"h.angle", 0.0}, {"b.qx", 0.0}, {"b.qy", 0.0}, {"b.qz", 0.0}, {"b.qw", 1.0},
      {"s.s", 1.0}, {"s3.sx", 1.0}, {"s3.sy", 1.0}, {"s3.sz", 1.0}, {"v.s", 1.0},
      {"t.tx", 0.0}, {"t.ty", 0.0}, {"t.tz", 0.0}, {"sh.xy", 0.0},
      {"c.sx", 1.0}, {"c.tx", 0.0}, {"c.k", 1.0}, {"c.qx", 0.0}, {"c.qy", 0.0}, {"c.qz", 0.0},
      {"c.qw", 1.0}, {"c.rz", 0.0}};
  const auto rest = skeleton.rest_pose();
  ASSERT_EQ(rest.size(), expected.size());
  ASSERT_EQ(skeleton.dof_count(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(skeleton.dofs()[i].full_name, expected[i].first) << "DoF " << i;
    EXPECT_EQ(rest[i], expected[i].second) << expected[i].first;
    EXPECT_EQ(skeleton.dofs()[i].rest, expected[i].second) << expected[i].first;
  }
  // The rest pose of this skeleton is the identity everywhere.
  const auto world = world_of(skeleton, rest);
  for (std::size_t j = 0; j < world.size(); ++j) {
    SCOPED_TRACE(skeleton.joints()[j].name);
    EXPECT_MAT(world[j], identity4());
  }
}

// Rest values stay as the file gives them (degrees here): the channels convert where FK needs it.
TEST(FkRestPose, ExplicitRestIsInTheFilesUnits) {
  const auto skeleton = make_skeleton(R"(
    {"name": "elbow", "type": "hinge", "axis": "x", "rest": {"angle": 10}},
    {"name": "ball", "parent": "elbow", "type": "ball", "rotation": "zyx", "rest": {"rz": -45, "rx": 120}},
    {"name": "slide", "parent": "ball", "type": "prismatic", "axis": "y", "rest": {"t": 0.5}},
    {"name": "screw", "parent": "slide", "type": "screw", "axis": "z", "pitch": 1, "rest": {"angle": 180}},
    {"name": "grow", "parent": "screw", "type": "scale", "axis": "x", "rest": {"s": 2.5}},
    {"name": "bend", "parent": "grow", "type": "shear", "terms": ["yz"], "rest": {"yz": 0.3}})",
                                      "deg");
  const auto rest = skeleton.rest_pose();
  auto at = [&](const char* name) {
    const auto index = skeleton.find_dof(name);
    EXPECT_TRUE(index.has_value()) << name;
    return index ? rest.at(*index) : 0.0;
  };
  EXPECT_EQ(at("elbow.angle"), 10.0);
  EXPECT_EQ(at("ball.rz"), -45.0);
  EXPECT_EQ(at("ball.ry"), 0.0);
  EXPECT_EQ(at("ball.rx"), 120.0);
  EXPECT_EQ(at("slide.t"), 0.5);
  EXPECT_EQ(at("screw.angle"), 180.0);
  EXPECT_EQ(at("grow.s"), 2.5);
  EXPECT_EQ(at("bend.yz"), 0.3);

  // And the rest pose drives the local matrix: the elbow at 10°.
  const double c = std::cos(10.0 * kPi / 180.0);
  const double s = std::sin(10.0 * kPi / 180.0);
  EXPECT_MAT(posec::local_matrix(skeleton, 0, rest), from_rows(1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0));
  // The screw at its rest half turn advances half a pitch.
  EXPECT_MAT(posec::local_matrix(skeleton, 3, rest), from_rows(-1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1, 0.5));
}

TEST(FkRestPose, ExplicitRestInRadiansIsKept) {
  const auto skeleton = make_skeleton(
      R"({"name": "elbow", "type": "hinge", "axis": "x", "rest": {"angle": 0.75}})", "rad");
  ASSERT_EQ(skeleton.rest_pose().size(), 1U);
  EXPECT_EQ(skeleton.rest_pose()[0], 0.75);
}

TEST(FkRestPose, ExplicitQuaternionRest) {
  const auto skeleton = make_skeleton(
      R"({"name": "b", "type": "ball", "rotation": "quaternion", "rest": {"qz": 0.6, "qw": 0.8}})");
  const auto rest = skeleton.rest_pose();
  ASSERT_EQ(rest.size(), 4U);
  EXPECT_EQ(rest[0], 0.0);
  EXPECT_EQ(rest[1], 0.0);
  EXPECT_DOUBLE_EQ(rest[2], 0.6);
  EXPECT_DOUBLE_EQ(rest[3], 0.8);
  // 2·qw·qz = 0.96, 1 − 2·qz² = 0.28.
  EXPECT_MAT(posec::local_matrix(skeleton, 0, rest),
             from_rows(0.28, -0.96, 0, 0, 0.96, 0.28, 0, 0, 0, 0, 1, 0));
}

}  // namespace
