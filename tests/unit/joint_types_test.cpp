// Every joint type's local matrix L = T(r)·C1·…·Cn against the closed forms of the joint model
// (issue 2, docs/formats.md), written out here entry by entry; never against the implementation's
// own output. Φ is in the skeleton's angle unit; make_skeleton's skeletons are in radians, so the
// angles given to local_matrix are the closed forms' own.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace {

constexpr double kTol = 1e-12;
constexpr double kPi = std::numbers::pi;

// A 3×4 matrix, row-major: e[r * 4 + c] (the layout of posec::Affine).
using Expected = std::array<double, 12>;
using Vec3 = std::array<double, 3>;
struct Mat3 {
  double m[3][3];
};

std::string format_rows(const double* m) {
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
                                      const posec::Affine& actual, const Expected& expected) {
  std::ostringstream out;
  out << std::setprecision(17);
  bool ok = true;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      const double a = actual(r, c);
      const double e = expected[static_cast<std::size_t>(r * 4 + c)];
      if (!(std::abs(a - e) <= kTol)) {
        ok = false;
        out << "\n  entry m" << r << c << " (row " << r << ", column " << c << "): actual " << a
            << ", expected " << e << ", difference " << (a - e);
      }
    }
  }
  if (ok) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << actual_expr << " differs from " << expected_expr << " (tolerance " << kTol << "):"
         << out.str() << "\n  actual:\n"
         << format_rows(actual.m) << "  expected:\n"
         << format_rows(expected.data());
}

#define EXPECT_MAT(actual, expected) EXPECT_PRED_FORMAT2(MatrixNear, actual, expected)

Expected as_expected(const posec::Affine& a) {
  Expected e{};
  for (std::size_t i = 0; i < 12; ++i) e[i] = a.m[i];
  return e;
}

Expected affine(const Mat3& rot, const Vec3& t) {
  return Expected{rot.m[0][0], rot.m[0][1], rot.m[0][2], t[0],
                  rot.m[1][0], rot.m[1][1], rot.m[1][2], t[1],
                  rot.m[2][0], rot.m[2][1], rot.m[2][2], t[2]};
}

// 3×4 affine product (fourth rows [0, 0, 0, 1]), written independently of posec's operator*.
Expected compose(const Expected& a, const Expected& b) {
  Expected out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      double sum = 0.0;
      for (int k = 0; k < 3; ++k) {
        sum += a[static_cast<std::size_t>(r * 4 + k)] * b[static_cast<std::size_t>(k * 4 + c)];
      }
      if (c == 3) sum += a[static_cast<std::size_t>(r * 4 + 3)];
      out[static_cast<std::size_t>(r * 4 + c)] = sum;
    }
  }
  return out;
}

Expected compose(std::initializer_list<Expected> factors) {
  Expected out{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  for (const Expected& f : factors) out = compose(out, f);
  return out;
}

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.m[r][c] = a.m[r][0] * b.m[0][c] + a.m[r][1] * b.m[1][c] + a.m[r][2] * b.m[2][c];
    }
  }
  return out;
}

const Mat3 kIdentity3{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};

Mat3 rot_x(double t) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return Mat3{{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
}
Mat3 rot_y(double t) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return Mat3{{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
}
Mat3 rot_z(double t) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return Mat3{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
}
Mat3 rot_axis_letter(char axis, double t) {
  switch (axis) {
    case 'x': return rot_x(t);
    case 'y': return rot_y(t);
    default: return rot_z(t);
  }
}

// Rodrigues about a unit axis: diagonal a_i² + c(1 − a_i²); off-diagonal a_i a_j (1 − c) ∓ a_k s
// with the upper signs above the diagonal.
Mat3 rodrigues(const Vec3& a, double t) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  const double x = a[0];
  const double y = a[1];
  const double z = a[2];
  return Mat3{{{x * x + c * (1 - x * x), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s},
               {x * y * (1 - c) + z * s, y * y + c * (1 - y * y), y * z * (1 - c) - x * s},
               {x * z * (1 - c) - y * s, y * z * (1 - c) + x * s, z * z + c * (1 - z * z)}}};
}

// The quaternion matrix of the issue, from a unit quaternion (qx, qy, qz, qw).
Mat3 quat_matrix(double qx, double qy, double qz, double qw) {
  return Mat3{{{1 - 2 * qy * qy - 2 * qz * qz, 2 * qx * qy - 2 * qw * qz, 2 * qx * qz + 2 * qw * qy},
               {2 * qx * qy + 2 * qw * qz, 1 - 2 * qx * qx - 2 * qz * qz, 2 * qy * qz - 2 * qw * qx},
               {2 * qx * qz - 2 * qw * qy, 2 * qy * qz + 2 * qw * qx, 1 - 2 * qx * qx - 2 * qy * qy}}};
}

Expected translate(const Vec3& t) { return affine(kIdentity3, t); }
Expected rotate(const Mat3& rot) { return affine(rot, Vec3{0, 0, 0}); }

Vec3 add(const Vec3& a, const Vec3& b) { return Vec3{a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 scaled(const Vec3& a, double k) { return Vec3{a[0] * k, a[1] * k, a[2] * k}; }
Vec3 unit(const Vec3& a) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  return Vec3{a[0] / n, a[1] / n, a[2] / n};
}

posec::Skeleton make_skeleton(const std::string& joints, const std::string& angle_unit = "rad") {
  const std::string text = R"({"format": "posec-skeleton", "version": 1, "name": "t", "units": {"angle": ")" +
                           angle_unit + R"("}, "joints": [)" + joints + "]}";
  return posec::read_skeleton_json(text, "test.skeleton.json");
}

// Φ at rest with the named entries ("<joint>.<dof>") replaced.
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

std::vector<std::string> dof_names(const posec::Skeleton& skeleton) {
  std::vector<std::string> names;
  for (const posec::Dof& dof : skeleton.dofs()) names.push_back(dof.full_name);
  return names;
}

std::string trace(const std::vector<double>& values) {
  std::ostringstream out;
  out << std::setprecision(17) << "DoF values:";
  for (double v : values) out << ' ' << v;
  return out.str();
}

// Angles for one-DoF tests, radians: negative, past 90°, past 180° and past a full turn.
const std::vector<double> kAngles{0.0, 0.35, -0.8, 1.95, -2.7, 3.6, -4.4, 7.1};

// Triples for three-DoF rotations, radians.
const std::vector<std::array<double, 3>> kTriples{
    {0.0, 0.0, 0.0},   {0.3, -0.5, 0.8},  {-1.2, 2.1, -2.7}, {2.5, 1.7, -0.4},
    {3.0, -1.8, 1.1},  {-0.6, 0.9, 2.95}, {1.6, -1.6, 1.6}};

const std::vector<std::string> kEulerOrders{"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"};

const Vec3 kOffset{0.25, -1.5, 0.75};

// ---------------------------------------------------------------------------------------------
// fixed

TEST(JointTypesFixed, LocalMatrixIsTranslationByOffset) {
  const auto skeleton =
      make_skeleton(R"({"name": "j", "type": "fixed", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_TRUE(skeleton.dofs().empty());
  const auto phi = skeleton.rest_pose();
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.25,
                                                              0, 1, 0, -1.5,
                                                              0, 0, 1, 0.75}));
}

TEST(JointTypesFixed, DefaultOffsetIsZero) {
  const auto skeleton = make_skeleton(R"({"name": "j", "type": "fixed"})");
  const auto phi = skeleton.rest_pose();
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0,
                                                              0, 1, 0, 0,
                                                              0, 0, 1, 0}));
}

// ---------------------------------------------------------------------------------------------
// hinge

TEST(JointTypesHinge, AboutX) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "hinge", "axis": "x", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.angle"}));
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const auto phi = pose(skeleton, {{"j.angle", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.25,
                                                                0, c, -s, -1.5,
                                                                0, s, c, 0.75}));
  }
}

TEST(JointTypesHinge, AboutY) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "hinge", "axis": "y", "offset": [0.25, -1.5, 0.75]})");
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const auto phi = pose(skeleton, {{"j.angle", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{c, 0, s, 0.25,
                                                                0, 1, 0, -1.5,
                                                                -s, 0, c, 0.75}));
  }
}

TEST(JointTypesHinge, AboutZ) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "hinge", "axis": "z", "offset": [0.25, -1.5, 0.75]})");
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const auto phi = pose(skeleton, {{"j.angle", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{c, -s, 0, 0.25,
                                                                s, c, 0, -1.5,
                                                                0, 0, 1, 0.75}));
  }
}

TEST(JointTypesHinge, AboutArbitraryAxisIsNormalisedRodrigues) {
  // [1, 2, 2] has length 3: a = (1/3, 2/3, 2/3).
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "hinge", "axis": [1, 2, 2], "offset": [0.25, -1.5, 0.75]})");
  const double ax = 1.0 / 3.0;
  const double ay = 2.0 / 3.0;
  const double az = 2.0 / 3.0;
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const auto phi = pose(skeleton, {{"j.angle", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               (Expected{ax * ax + c * (1 - ax * ax), ax * ay * (1 - c) - az * s,
                         ax * az * (1 - c) + ay * s, 0.25,
                         ax * ay * (1 - c) + az * s, ay * ay + c * (1 - ay * ay),
                         ay * az * (1 - c) - ax * s, -1.5,
                         ax * az * (1 - c) - ay * s, ay * az * (1 - c) + ax * s,
                         az * az + c * (1 - az * az), 0.75}));
  }
}

TEST(JointTypesHinge, NegativeCoordinateVectorAxisReversesRotation) {
  // [0, 0, -2] normalises to -z: R_{-z}(t) = Rz(-t).
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "hinge", "axis": [0, 0, -2], "offset": [0.25, -1.5, 0.75]})");
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const auto phi = pose(skeleton, {{"j.angle", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{c, s, 0, 0.25,
                                                                -s, c, 0, -1.5,
                                                                0, 0, 1, 0.75}));
  }
}

// Φ is in the file's angle unit: the same matrix from θ in radians and from θ·180/π in degrees.
TEST(JointTypesHinge, AngleUnitOfFileIsTheUnitOfPhi) {
  const std::string joint =
      R"({"name": "j", "type": "hinge", "axis": "x", "offset": [0.25, -1.5, 0.75]})";
  const auto deg = make_skeleton(joint, "deg");
  const auto rad = make_skeleton(joint, "rad");
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const Expected expected{1, 0, 0, 0.25, 0, c, -s, -1.5, 0, s, c, 0.75};
    EXPECT_MAT(posec::local_matrix(deg, 0, pose(deg, {{"j.angle", t * 180.0 / kPi}})), expected);
    EXPECT_MAT(posec::local_matrix(rad, 0, pose(rad, {{"j.angle", t}})), expected);
  }
}

// ---------------------------------------------------------------------------------------------
// universal

TEST(JointTypesUniversal, XyIsRyTimesRx) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "universal", "axes": "xy", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.rx", "j.ry"}));
  for (const auto& v : kTriples) {
    const double x = v[0];
    const double y = v[1];
    SCOPED_TRACE(trace({x, y}));
    const double cx = std::cos(x);
    const double sx = std::sin(x);
    const double cy = std::cos(y);
    const double sy = std::sin(y);
    const auto phi = pose(skeleton, {{"j.rx", x}, {"j.ry", y}});
    // L = T(r)·Ry(θy)·Rx(θx), the issue's closed form.
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{cy, sx * sy, cx * sy, 0.25,
                                                                0, cx, -sx, -1.5,
                                                                -sy, sx * cy, cx * cy, 0.75}));
  }
}

TEST(JointTypesUniversal, ZxIsRxTimesRz) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "universal", "axes": "zx", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.rz", "j.rx"}));
  for (const auto& v : kTriples) {
    const double z = v[0];
    const double x = v[2];
    SCOPED_TRACE(trace({z, x}));
    const double cx = std::cos(x);
    const double sx = std::sin(x);
    const double cz = std::cos(z);
    const double sz = std::sin(z);
    const auto phi = pose(skeleton, {{"j.rz", z}, {"j.rx", x}});
    // Rz applied first, then Rx in the parent's frame: L = T(r)·Rx(θx)·Rz(θz)
    //   = [[1,0,0],[0,cx,−sx],[0,sx,cx]] · [[cz,−sz,0],[sz,cz,0],[0,0,1]].
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{cz, -sz, 0, 0.25,
                                                                cx * sz, cx * cz, -sx, -1.5,
                                                                sx * sz, sx * cz, cx, 0.75}));
  }
}

TEST(JointTypesUniversal, EveryAxisPairIsSecondTimesFirst) {
  const std::vector<std::string> pairs{"xy", "yx", "xz", "zx", "yz", "zy"};
  for (const std::string& axes : pairs) {
    SCOPED_TRACE("axes " + axes);
    const auto skeleton = make_skeleton(R"({"name": "j", "type": "universal", "axes": ")" + axes +
                                        R"(", "offset": [0.25, -1.5, 0.75]})");
    const std::string first = std::string("j.r") + axes[0];
    const std::string second = std::string("j.r") + axes[1];
    EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{first, second}));
    for (const auto& v : kTriples) {
      SCOPED_TRACE(trace({v[0], v[1]}));
      const auto phi = pose(skeleton, {{first, v[0]}, {second, v[1]}});
      const Mat3 rot = mul(rot_axis_letter(axes[1], v[1]), rot_axis_letter(axes[0], v[0]));
      EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), affine(rot, kOffset));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// ball

TEST(JointTypesBall, XyzClosedForm) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "ball", "rotation": "xyz", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.rx", "j.ry", "j.rz"}));
  for (const auto& v : kTriples) {
    const double x = v[0];
    const double y = v[1];
    const double z = v[2];
    SCOPED_TRACE(trace({x, y, z}));
    const double cx = std::cos(x);
    const double sx = std::sin(x);
    const double cy = std::cos(y);
    const double sy = std::sin(y);
    const double cz = std::cos(z);
    const double sz = std::sin(z);
    const auto phi = pose(skeleton, {{"j.rx", x}, {"j.ry", y}, {"j.rz", z}});
    // L = T(r)·Rz·Ry·Rx.
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               (Expected{cy * cz, sx * sy * cz - cx * sz, cx * sy * cz + sx * sz, 0.25,
                         cy * sz, sx * sy * sz + cx * cz, cx * sy * sz - sx * cz, -1.5,
                         -sy, sx * cy, cx * cy, 0.75}));
  }
}

TEST(JointTypesBall, EveryEulerOrderAppliesLettersInOrder) {
  for (const std::string& order : kEulerOrders) {
    SCOPED_TRACE("rotation " + order);
    const auto skeleton = make_skeleton(R"({"name": "j", "type": "ball", "rotation": ")" + order +
                                        R"(", "offset": [0.25, -1.5, 0.75]})");
    const std::string n0 = std::string("j.r") + order[0];
    const std::string n1 = std::string("j.r") + order[1];
    const std::string n2 = std::string("j.r") + order[2];
    EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{n0, n1, n2}));
    for (const auto& v : kTriples) {
      SCOPED_TRACE(trace({v[0], v[1], v[2]}));
      const auto phi = pose(skeleton, {{n0, v[0]}, {n1, v[1]}, {n2, v[2]}});
      // First letter applied first: R = R_third · R_second · R_first.
      const Mat3 rot = mul(rot_axis_letter(order[2], v[2]),
                           mul(rot_axis_letter(order[1], v[1]), rot_axis_letter(order[0], v[0])));
      EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), affine(rot, kOffset));
    }
  }
}

TEST(JointTypesBall, ZyxClosedForm) {
  // "zyx": Rz first, then Ry, then Rx: R = Rx·Ry·Rz, written out.
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "ball", "rotation": "zyx", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.rz", "j.ry", "j.rx"}));
  for (const auto& v : kTriples) {
    const double z = v[0];
    const double y = v[1];
    const double x = v[2];
    SCOPED_TRACE(trace({z, y, x}));
    const double cx = std::cos(x);
    const double sx = std::sin(x);
    const double cy = std::cos(y);
    const double sy = std::sin(y);
    const double cz = std::cos(z);
    const double sz = std::sin(z);
    const auto phi = pose(skeleton, {{"j.rz", z}, {"j.ry", y}, {"j.rx", x}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               (Expected{cy * cz, -cy * sz, sy, 0.25,
                         sx * sy * cz + cx * sz, -sx * sy * sz + cx * cz, -sx * cy, -1.5,
                         -cx * sy * cz + sx * sz, cx * sy * sz + sx * cz, cx * cy, 0.75}));
  }
}

TEST(JointTypesBall, QuaternionUnit) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "ball", "rotation": "quaternion", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.qx", "j.qy", "j.qz", "j.qw"}));
  const Vec3 a = unit(Vec3{1, 2, 2});
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    // q = [a sin(θ/2), cos(θ/2)].
    const double qx = a[0] * std::sin(t / 2);
    const double qy = a[1] * std::sin(t / 2);
    const double qz = a[2] * std::sin(t / 2);
    const double qw = std::cos(t / 2);
    const auto phi = pose(skeleton, {{"j.qx", qx}, {"j.qy", qy}, {"j.qz", qz}, {"j.qw", qw}});
    const auto actual = posec::local_matrix(skeleton, 0, phi);
    EXPECT_MAT(actual,
               (Expected{1 - 2 * qy * qy - 2 * qz * qz, 2 * qx * qy - 2 * qw * qz,
                         2 * qx * qz + 2 * qw * qy, 0.25,
                         2 * qx * qy + 2 * qw * qz, 1 - 2 * qx * qx - 2 * qz * qz,
                         2 * qy * qz - 2 * qw * qx, -1.5,
                         2 * qx * qz - 2 * qw * qy, 2 * qy * qz + 2 * qw * qx,
                         1 - 2 * qx * qx - 2 * qy * qy, 0.75}));
    // The same rotation as the hinge about a by θ.
    EXPECT_MAT(actual, affine(rodrigues(a, t), kOffset));
  }
}

TEST(JointTypesBall, QuaternionNonUnitIsNormalised) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "ball", "rotation": "quaternion", "offset": [0.25, -1.5, 0.75]})");
  const std::vector<std::array<double, 4>> raw{
      {0.3, -0.5, 0.4, 0.6}, {0.6, -1.0, 0.8, 1.2}, {-0.05, 0.02, 0.1, -0.07},
      {0.0, 0.0, 0.0, 3.0}, {2.0, 1.0, -2.0, 0.5}};
  for (const auto& q : raw) {
    SCOPED_TRACE(trace({q[0], q[1], q[2], q[3]}));
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const double qx = q[0] / n;
    const double qy = q[1] / n;
    const double qz = q[2] / n;
    const double qw = q[3] / n;
    const auto phi = pose(skeleton, {{"j.qx", q[0]}, {"j.qy", q[1]}, {"j.qz", q[2]}, {"j.qw", q[3]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               (Expected{1 - 2 * qy * qy - 2 * qz * qz, 2 * qx * qy - 2 * qw * qz,
                         2 * qx * qz + 2 * qw * qy, 0.25,
                         2 * qx * qy + 2 * qw * qz, 1 - 2 * qx * qx - 2 * qz * qz,
                         2 * qy * qz - 2 * qw * qx, -1.5,
                         2 * qx * qz - 2 * qw * qy, 2 * qy * qz + 2 * qw * qx,
                         1 - 2 * qx * qx - 2 * qy * qy, 0.75}));
  }
}

TEST(JointTypesBall, QuaternionRestIsIdentity) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "ball", "rotation": "quaternion", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_MAT(posec::local_matrix(skeleton, 0, skeleton.rest_pose()), affine(kIdentity3, kOffset));
}

// ---------------------------------------------------------------------------------------------
// prismatic, translation

TEST(JointTypesPrismatic, AlongX) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "prismatic", "axis": "x", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.t"}));
  for (double t : {0.0, 0.4, -1.3, 2.75, -7.5}) {
    SCOPED_TRACE(trace({t}));
    const auto phi = pose(skeleton, {{"j.t", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.25 + t,
                                                                0, 1, 0, -1.5,
                                                                0, 0, 1, 0.75}));
  }
}

TEST(JointTypesPrismatic, AlongArbitraryAxisIsNormalised) {
  // [3, 0, -4] has length 5: a = (0.6, 0, -0.8).
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "prismatic", "axis": [3, 0, -4], "offset": [0.25, -1.5, 0.75]})");
  for (double t : {0.0, 0.4, -1.3, 2.75, -7.5}) {
    SCOPED_TRACE(trace({t}));
    const auto phi = pose(skeleton, {{"j.t", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.25 + 0.6 * t,
                                                                0, 1, 0, -1.5,
                                                                0, 0, 1, 0.75 - 0.8 * t}));
  }
}

TEST(JointTypesTranslation, AddsToOffset) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "translation", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.tx", "j.ty", "j.tz"}));
  for (const auto& v : kTriples) {
    SCOPED_TRACE(trace({v[0], v[1], v[2]}));
    const auto phi = pose(skeleton, {{"j.tx", v[0]}, {"j.ty", v[1]}, {"j.tz", v[2]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.25 + v[0],
                                                                0, 1, 0, -1.5 + v[1],
                                                                0, 0, 1, 0.75 + v[2]}));
  }
}

// ---------------------------------------------------------------------------------------------
// free

TEST(JointTypesFree, EulerOrder) {
  for (const std::string& order : kEulerOrders) {
    SCOPED_TRACE("rotation " + order);
    const auto skeleton = make_skeleton(R"({"name": "j", "type": "free", "rotation": ")" + order +
                                        R"(", "offset": [0.25, -1.5, 0.75]})");
    const std::string n0 = std::string("j.r") + order[0];
    const std::string n1 = std::string("j.r") + order[1];
    const std::string n2 = std::string("j.r") + order[2];
    EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.tx", "j.ty", "j.tz", n0, n1, n2}));
    for (std::size_t i = 0; i < kTriples.size(); ++i) {
      const auto& v = kTriples[i];
      const auto& t = kTriples[(i + 3) % kTriples.size()];
      SCOPED_TRACE(trace({t[0], t[1], t[2], v[0], v[1], v[2]}));
      const auto phi = pose(skeleton, {{"j.tx", t[0]}, {"j.ty", t[1]}, {"j.tz", t[2]},
                                       {n0, v[0]}, {n1, v[1]}, {n2, v[2]}});
      const Mat3 rot = mul(rot_axis_letter(order[2], v[2]),
                           mul(rot_axis_letter(order[1], v[1]), rot_axis_letter(order[0], v[0])));
      // L = T(r + t)·R.
      EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
                 affine(rot, Vec3{0.25 + t[0], -1.5 + t[1], 0.75 + t[2]}));
    }
  }
}

TEST(JointTypesFree, XyzClosedForm) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "free", "rotation": "xyz", "offset": [0.25, -1.5, 0.75]})");
  const double x = -1.2;
  const double y = 2.1;
  const double z = 2.7;
  const double cx = std::cos(x);
  const double sx = std::sin(x);
  const double cy = std::cos(y);
  const double sy = std::sin(y);
  const double cz = std::cos(z);
  const double sz = std::sin(z);
  const auto phi = pose(skeleton, {{"j.tx", 1.5}, {"j.ty", -0.5}, {"j.tz", 2.0},
                                   {"j.rx", x}, {"j.ry", y}, {"j.rz", z}});
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
             (Expected{cy * cz, sx * sy * cz - cx * sz, cx * sy * cz + sx * sz, 1.75,
                       cy * sz, sx * sy * sz + cx * cz, cx * sy * sz - sx * cz, -2.0,
                       -sy, sx * cy, cx * cy, 2.75}));
}

TEST(JointTypesFree, Quaternion) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "free", "rotation": "quaternion", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton),
            (std::vector<std::string>{"j.tx", "j.ty", "j.tz", "j.qx", "j.qy", "j.qz", "j.qw"}));
  const std::vector<std::array<double, 4>> raw{
      {0.0, 0.0, 0.0, 1.0}, {0.3, -0.5, 0.4, 0.6}, {-1.0, 2.0, 0.5, -0.25}};
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const auto& q = raw[i];
    const auto& t = kTriples[i + 1];
    SCOPED_TRACE(trace({t[0], t[1], t[2], q[0], q[1], q[2], q[3]}));
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const auto phi = pose(skeleton, {{"j.tx", t[0]}, {"j.ty", t[1]}, {"j.tz", t[2]},
                                     {"j.qx", q[0]}, {"j.qy", q[1]}, {"j.qz", q[2]}, {"j.qw", q[3]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               affine(quat_matrix(q[0] / n, q[1] / n, q[2] / n, q[3] / n),
                      Vec3{0.25 + t[0], -1.5 + t[1], 0.75 + t[2]}));
  }
}

// ---------------------------------------------------------------------------------------------
// screw

TEST(JointTypesScrew, AboutZ) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "screw", "axis": "z", "pitch": 0.5, "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.angle"}));
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const double advance = 0.5 * t / (2 * kPi);  // pitch · angle / 360°, angle in radians
    const auto phi = pose(skeleton, {{"j.angle", t}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{c, -s, 0, 0.25,
                                                                s, c, 0, -1.5,
                                                                0, 0, 1, 0.75 + advance}));
  }
}

TEST(JointTypesScrew, FullTurnAdvancesOnePitch) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "screw", "axis": "x", "pitch": 0.3, "offset": [0.25, -1.5, 0.75]})");
  const auto phi = pose(skeleton, {{"j.angle", 2 * kPi}});
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.55,
                                                              0, 1, 0, -1.5,
                                                              0, 0, 1, 0.75}));
}

TEST(JointTypesScrew, AboutArbitraryAxis) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "screw", "axis": [1, 2, 2], "pitch": -0.8, "offset": [0.25, -1.5, 0.75]})");
  const Vec3 a{1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const auto phi = pose(skeleton, {{"j.angle", t}});
    const Vec3 position = add(kOffset, scaled(a, -0.8 * t / (2 * kPi)));
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), affine(rodrigues(a, t), position));
  }
}

// ---------------------------------------------------------------------------------------------
// planar

TEST(JointTypesPlanar, Xy) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "planar", "plane": "xy", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.tx", "j.ty", "j.rz"}));
  for (const auto& v : kTriples) {
    SCOPED_TRACE(trace({v[0], v[1], v[2]}));
    const double c = std::cos(v[2]);
    const double s = std::sin(v[2]);
    const auto phi = pose(skeleton, {{"j.tx", v[0]}, {"j.ty", v[1]}, {"j.rz", v[2]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{c, -s, 0, 0.25 + v[0],
                                                                s, c, 0, -1.5 + v[1],
                                                                0, 0, 1, 0.75}));
  }
}

TEST(JointTypesPlanar, Yz) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "planar", "plane": "yz", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.ty", "j.tz", "j.rx"}));
  for (const auto& v : kTriples) {
    SCOPED_TRACE(trace({v[0], v[1], v[2]}));
    const double c = std::cos(v[2]);
    const double s = std::sin(v[2]);
    const auto phi = pose(skeleton, {{"j.ty", v[0]}, {"j.tz", v[1]}, {"j.rx", v[2]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.25,
                                                                0, c, -s, -1.5 + v[0],
                                                                0, s, c, 0.75 + v[1]}));
  }
}

TEST(JointTypesPlanar, Zx) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "planar", "plane": "zx", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.tz", "j.tx", "j.ry"}));
  for (const auto& v : kTriples) {
    SCOPED_TRACE(trace({v[0], v[1], v[2]}));
    const double c = std::cos(v[2]);
    const double s = std::sin(v[2]);
    const auto phi = pose(skeleton, {{"j.tz", v[0]}, {"j.tx", v[1]}, {"j.ry", v[2]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{c, 0, s, 0.25 + v[1],
                                                                0, 1, 0, -1.5,
                                                                -s, 0, c, 0.75 + v[0]}));
  }
}

// ---------------------------------------------------------------------------------------------
// scale, scale3, volume

const std::vector<double> kScales{1.0, 2.5, 0.4, 0.05, 7.0};

TEST(JointTypesScale, AlongX) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "scale", "axis": "x", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.s"}));
  for (double s : kScales) {
    SCOPED_TRACE(trace({s}));
    const auto phi = pose(skeleton, {{"j.s", s}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{s, 0, 0, 0.25,
                                                                0, 1, 0, -1.5,
                                                                0, 0, 1, 0.75}));
  }
}

TEST(JointTypesScale, NegativeScaleMirrors) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "scale", "axis": "y", "offset": [0.25, -1.5, 0.75]})");
  const auto phi = pose(skeleton, {{"j.s", -2.0}});
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0, 0, 0.25,
                                                              0, -2, 0, -1.5,
                                                              0, 0, 1, 0.75}));
}

TEST(JointTypesScale, AlongArbitraryAxis) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "scale", "axis": [1, 2, 2], "offset": [0.25, -1.5, 0.75]})");
  const double x = 1.0 / 3.0;
  const double y = 2.0 / 3.0;
  const double z = 2.0 / 3.0;
  for (double s : kScales) {
    SCOPED_TRACE(trace({s}));
    const double k = s - 1;  // I + (s − 1)·a·aᵀ
    const auto phi = pose(skeleton, {{"j.s", s}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               (Expected{1 + k * x * x, k * x * y, k * x * z, 0.25,
                         k * y * x, 1 + k * y * y, k * y * z, -1.5,
                         k * z * x, k * z * y, 1 + k * z * z, 0.75}));
  }
}

TEST(JointTypesScale, RestIsOne) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "scale", "axis": [1, 2, 2], "offset": [0.25, -1.5, 0.75]})");
  ASSERT_EQ(skeleton.rest_pose().size(), 1U);
  EXPECT_EQ(skeleton.rest_pose()[0], 1.0);
  EXPECT_MAT(posec::local_matrix(skeleton, 0, skeleton.rest_pose()), affine(kIdentity3, kOffset));
}

TEST(JointTypesScale3, Diagonal) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "scale3", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.sx", "j.sy", "j.sz"}));
  const std::vector<std::array<double, 3>> values{
      {1, 1, 1}, {2, 0.5, 3}, {0.1, 4, -1}, {1.5, 1.5, 1.5}};
  for (const auto& v : values) {
    SCOPED_TRACE(trace({v[0], v[1], v[2]}));
    const auto phi = pose(skeleton, {{"j.sx", v[0]}, {"j.sy", v[1]}, {"j.sz", v[2]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{v[0], 0, 0, 0.25,
                                                                0, v[1], 0, -1.5,
                                                                0, 0, v[2], 0.75}));
  }
}

double det3(const posec::Affine& a) {
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

TEST(JointTypesVolume, AlongY) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "volume", "axis": "y", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.s"}));
  for (double s : kScales) {
    SCOPED_TRACE(trace({s}));
    const double across = 1.0 / std::sqrt(s);
    const auto phi = pose(skeleton, {{"j.s", s}});
    const auto actual = posec::local_matrix(skeleton, 0, phi);
    EXPECT_MAT(actual, (Expected{across, 0, 0, 0.25,
                                 0, s, 0, -1.5,
                                 0, 0, across, 0.75}));
    EXPECT_NEAR(det3(actual), 1.0, kTol);
  }
}

TEST(JointTypesVolume, AlongArbitraryAxis) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "volume", "axis": [1, 2, 2], "offset": [0.25, -1.5, 0.75]})");
  const double x = 1.0 / 3.0;
  const double y = 2.0 / 3.0;
  const double z = 2.0 / 3.0;
  for (double s : kScales) {
    SCOPED_TRACE(trace({s}));
    // s^(−1/2)·I + (s − s^(−1/2))·a·aᵀ.
    const double d = 1.0 / std::sqrt(s);
    const double k = s - d;
    const auto phi = pose(skeleton, {{"j.s", s}});
    const auto actual = posec::local_matrix(skeleton, 0, phi);
    EXPECT_MAT(actual, (Expected{d + k * x * x, k * x * y, k * x * z, 0.25,
                                 k * y * x, d + k * y * y, k * y * z, -1.5,
                                 k * z * x, k * z * y, d + k * z * z, 0.75}));
    EXPECT_NEAR(det3(actual), 1.0, 1e-12);
  }
}

TEST(JointTypesVolume, RestIsOneAndIdentity) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "volume", "axis": "z", "offset": [0.25, -1.5, 0.75]})");
  ASSERT_EQ(skeleton.rest_pose().size(), 1U);
  EXPECT_EQ(skeleton.rest_pose()[0], 1.0);
  EXPECT_MAT(posec::local_matrix(skeleton, 0, skeleton.rest_pose()), affine(kIdentity3, kOffset));
}

// ---------------------------------------------------------------------------------------------
// shear

TEST(JointTypesShear, XyAndZx) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "shear", "terms": ["xy", "zx"], "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.xy", "j.zx"}));
  const std::vector<std::array<double, 2>> values{{0, 0}, {0.5, -0.25}, {-1.5, 2.0}, {3, 0.7}};
  for (const auto& v : values) {
    SCOPED_TRACE(trace({v[0], v[1]}));
    const auto phi = pose(skeleton, {{"j.xy", v[0]}, {"j.zx", v[1]}});
    // Entry (row x, column y) = k_xy; entry (row z, column x) = k_zx.
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, v[0], 0, 0.25,
                                                                0, 1, 0, -1.5,
                                                                v[1], 0, 1, 0.75}));
  }
}

TEST(JointTypesShear, XyAndYxGoIntoOneMatrix) {
  // Multiplied one by one the result would have 1 + k_xy·k_yx on a diagonal; all terms go into one
  // matrix instead.
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "shear", "terms": ["xy", "yx"], "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.xy", "j.yx"}));
  const std::vector<std::array<double, 2>> values{{0.5, -0.25}, {-1.5, 2.0}, {3, 0.7}};
  for (const auto& v : values) {
    SCOPED_TRACE(trace({v[0], v[1]}));
    const auto phi = pose(skeleton, {{"j.xy", v[0]}, {"j.yx", v[1]}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, v[0], 0, 0.25,
                                                                v[1], 1, 0, -1.5,
                                                                0, 0, 1, 0.75}));
  }
}

TEST(JointTypesShear, AllSixTerms) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "shear", "terms": ["zy", "yz", "xz", "zx", "yx", "xy"]})");
  EXPECT_EQ(dof_names(skeleton),
            (std::vector<std::string>{"j.zy", "j.yz", "j.xz", "j.zx", "j.yx", "j.xy"}));
  const auto phi = pose(skeleton, {{"j.zy", 0.1}, {"j.yz", 0.2}, {"j.xz", 0.3},
                                   {"j.zx", 0.4}, {"j.yx", 0.5}, {"j.xy", 0.6}});
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), (Expected{1, 0.6, 0.3, 0,
                                                              0.5, 1, 0.2, 0,
                                                              0.4, 0.1, 1, 0}));
}

// ---------------------------------------------------------------------------------------------
// custom

TEST(JointTypesCustom, StringChannelsMultiplyInListOrder) {
  // L = T(r)·Rz(rz)·T(tx·x)·Ry(ry)·Sx(sx)·Ty(ty).
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "channels": ["rz", "tx", "ry", "sx", "ty"],
          "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton),
            (std::vector<std::string>{"j.rz", "j.tx", "j.ry", "j.sx", "j.ty"}));
  const std::vector<std::array<double, 5>> values{
      {0, 0, 0, 1, 0}, {0.7, 1.5, -0.4, 2.0, 0.5}, {-2.2, -0.3, 1.9, 0.5, -1.25},
      {3.3, 2.0, -2.8, -1.5, 0.75}};
  for (const auto& v : values) {
    SCOPED_TRACE(trace({v[0], v[1], v[2], v[3], v[4]}));
    const double z = v[0];
    const double tx = v[1];
    const double y = v[2];
    const double sx = v[3];
    const double ty = v[4];
    const double cz = std::cos(z);
    const double sz = std::sin(z);
    const double cy = std::cos(y);
    const double sy = std::sin(y);
    const auto phi = pose(skeleton, {{"j.rz", z}, {"j.tx", tx}, {"j.ry", y}, {"j.sx", sx},
                                     {"j.ty", ty}});
    // Written out: Rz·Ry = [[cz cy, −sz, cz sy], [sz cy, cz, sz sy], [−sy, 0, cy]]; the scale
    // multiplies the first column by sx; the position is r + Rz·(tx, 0, 0) + Rz·Ry·Sx·(0, ty, 0).
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               (Expected{cz * cy * sx, -sz, cz * sy, 0.25 + cz * tx - sz * ty,
                         sz * cy * sx, cz, sz * sy, -1.5 + sz * tx + cz * ty,
                         -sy * sx, 0, cy, 0.75}));
    // And as the product of the elementary matrices.
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               compose({translate(kOffset), rotate(rot_z(z)), translate(Vec3{tx, 0, 0}),
                        rotate(rot_y(y)), rotate(Mat3{{{sx, 0, 0}, {0, 1, 0}, {0, 0, 1}}}),
                        translate(Vec3{0, ty, 0})}));
  }
}

TEST(JointTypesCustom, AllStringChannels) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom",
          "channels": ["sz", "rx", "tz", "sy", "ry", "ty", "sx", "rz", "tx"],
          "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.sz", "j.rx", "j.tz", "j.sy", "j.ry",
                                                           "j.ty", "j.sx", "j.rz", "j.tx"}));
  const double sz = 1.5;
  const double rx = -2.1;
  const double tz = 0.3;
  const double sy = 0.5;
  const double ry = 1.8;
  const double ty = -0.7;
  const double sx = 2.5;
  const double rz = -0.9;
  const double tx = 1.1;
  const auto phi = pose(skeleton, {{"j.sz", sz}, {"j.rx", rx}, {"j.tz", tz}, {"j.sy", sy},
                                   {"j.ry", ry}, {"j.ty", ty}, {"j.sx", sx}, {"j.rz", rz},
                                   {"j.tx", tx}});
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
             compose({translate(kOffset), rotate(Mat3{{{1, 0, 0}, {0, 1, 0}, {0, 0, sz}}}),
                      rotate(rot_x(rx)), translate(Vec3{0, 0, tz}),
                      rotate(Mat3{{{1, 0, 0}, {0, sy, 0}, {0, 0, 1}}}), rotate(rot_y(ry)),
                      translate(Vec3{0, ty, 0}), rotate(Mat3{{{sx, 0, 0}, {0, 1, 0}, {0, 0, 1}}}),
                      rotate(rot_z(rz)), translate(Vec3{tx, 0, 0})}));
}

TEST(JointTypesCustom, ObjectChannelsWithNames) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [
           {"op": "rotate", "axis": [1, 2, 2], "name": "bend"},
           {"op": "translate", "axis": [0, 3, 4], "name": "slide"},
           {"op": "scale", "axis": "y", "name": "grow"},
           {"op": "rotate", "axis": "x", "name": "twist"},
           {"op": "scale", "axis": [2, 0, 0], "name": "stretch"}]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.bend", "j.slide", "j.grow",
                                                           "j.twist", "j.stretch"}));
  const Vec3 a{1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
  const std::vector<std::array<double, 5>> values{
      {0, 0, 1, 0, 1}, {0.6, 1.5, 2.0, -1.7, 0.5}, {-2.4, -0.75, 0.25, 3.1, 3.0}};
  for (const auto& v : values) {
    SCOPED_TRACE(trace({v[0], v[1], v[2], v[3], v[4]}));
    const double bend = v[0];
    const double slide = v[1];
    const double grow = v[2];
    const double twist = v[3];
    const double stretch = v[4];
    const auto phi = pose(skeleton, {{"j.bend", bend}, {"j.slide", slide}, {"j.grow", grow},
                                     {"j.twist", twist}, {"j.stretch", stretch}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               compose({translate(kOffset), rotate(rodrigues(a, bend)),
                        translate(Vec3{0, 0.6 * slide, 0.8 * slide}),
                        rotate(Mat3{{{1, 0, 0}, {0, grow, 0}, {0, 0, 1}}}), rotate(rot_x(twist)),
                        rotate(Mat3{{{stretch, 0, 0}, {0, 1, 0}, {0, 0, 1}}})}));
  }
}

TEST(JointTypesCustom, ScaleChannelAlongArbitraryAxis) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [
           {"op": "scale", "axis": [1, 2, 2], "name": "s"}]})");
  const double x = 1.0 / 3.0;
  const double y = 2.0 / 3.0;
  const double z = 2.0 / 3.0;
  for (double s : kScales) {
    SCOPED_TRACE(trace({s}));
    const double k = s - 1;
    EXPECT_MAT(posec::local_matrix(skeleton, 0, pose(skeleton, {{"j.s", s}})),
               (Expected{1 + k * x * x, k * x * y, k * x * z, 0.25,
                         k * y * x, 1 + k * y * y, k * y * z, -1.5,
                         k * z * x, k * z * y, 1 + k * z * z, 0.75}));
  }
}

TEST(JointTypesCustom, ConstantsInDegrees) {
  // Constants: a rotation of 30° about z, a translation of 0.4 along y, a scale of 2 along x,
  // around one DoF. Constant angles are in the file's angle unit (deg here).
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [
           {"op": "rotate", "axis": "z", "value": 30},
           {"op": "translate", "axis": "y", "value": 0.4},
           "rx",
           {"op": "scale", "axis": "x", "value": 2}]})",
      "deg");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.rx"}));
  const double c30 = std::sqrt(3.0) / 2.0;
  const double s30 = 0.5;
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double c = std::cos(t);
    const double s = std::sin(t);
    const auto phi = pose(skeleton, {{"j.rx", t * 180.0 / kPi}});  // Φ in the file's degrees
    // T(r)·Rz(30°)·T(0, 0.4, 0)·Rx(t)·diag(2, 1, 1):
    // Rz(30°)·Rx(t) = [[c30, −s30 c, s30 s], [s30, c30 c, −c30 s], [0, s, c]].
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               (Expected{2 * c30, -s30 * c, s30 * s, 0.25 - s30 * 0.4,
                         2 * s30, c30 * c, -c30 * s, -1.5 + c30 * 0.4,
                         0, s, c, 0.75}));
  }
}

TEST(JointTypesCustom, ConstantsInRadians) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [
           {"op": "rotate", "axis": [1, 2, 2], "value": 2.2},
           {"op": "translate", "axis": [3, 0, -4], "value": 1.5},
           {"op": "shear", "axis": "yz", "value": 0.5},
           {"op": "rotate", "axis": "y", "name": "a"}]})",
      "rad");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.a"}));
  const Vec3 axis{1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0};
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    EXPECT_MAT(posec::local_matrix(skeleton, 0, pose(skeleton, {{"j.a", t}})),
               compose({translate(kOffset), rotate(rodrigues(axis, 2.2)),
                        translate(Vec3{0.9, 0, -1.2}),
                        rotate(Mat3{{{1, 0, 0}, {0, 1, 0.5}, {0, 0, 1}}}), rotate(rot_y(t))}));
  }
}

TEST(JointTypesCustom, QuaternionPrefix) {
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [
           "tx", {"op": "quaternion", "name": "q"}, "ty"]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.tx", "j.qx", "j.qy", "j.qz", "j.qw",
                                                           "j.ty"}));
  // Rest: identity quaternion.
  EXPECT_MAT(posec::local_matrix(skeleton, 0, skeleton.rest_pose()), affine(kIdentity3, kOffset));
  const std::vector<std::array<double, 4>> raw{
      {0.3, -0.5, 0.4, 0.6}, {0.0, 0.0, 2.0, 0.0}, {-1.0, 2.0, 0.5, -0.25}};
  for (const auto& q : raw) {
    SCOPED_TRACE(trace({q[0], q[1], q[2], q[3]}));
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    const auto phi = pose(skeleton, {{"j.tx", 0.8}, {"j.qx", q[0]}, {"j.qy", q[1]},
                                     {"j.qz", q[2]}, {"j.qw", q[3]}, {"j.ty", -0.6}});
    EXPECT_MAT(posec::local_matrix(skeleton, 0, phi),
               compose({translate(kOffset), translate(Vec3{0.8, 0, 0}),
                        rotate(quat_matrix(q[0] / n, q[1] / n, q[2] / n, q[3] / n)),
                        translate(Vec3{0, -0.6, 0})}));
  }
}

TEST(JointTypesCustom, ConstantQuaternionIsNormalised) {
  // [0, 0, 1, 1] normalises to a 90° rotation about z.
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [
           {"op": "quaternion", "value": [0, 0, 1, 1]}, "tx"]})");
  for (double t : {0.0, 1.5, -2.0}) {
    SCOPED_TRACE(trace({t}));
    EXPECT_MAT(posec::local_matrix(skeleton, 0, pose(skeleton, {{"j.tx", t}})),
               (Expected{0, -1, 0, 0.25,
                         1, 0, 0, -1.5 + t,
                         0, 0, 1, 0.75}));
  }
}

TEST(JointTypesCustom, ShearChannels) {
  // Shear channels multiply one by one, like every other channel: H_xy(a)·H_yx(b).
  const auto skeleton = make_skeleton(
      R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [
           {"op": "shear", "axis": "xy", "name": "a"},
           {"op": "shear", "axis": "yx", "name": "b"},
           {"op": "shear", "axis": "zx", "value": 0.25}]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"j.a", "j.b"}));
  const std::vector<std::array<double, 2>> values{{0, 0}, {0.5, -0.4}, {-1.5, 2.0}};
  for (const auto& v : values) {
    SCOPED_TRACE(trace({v[0], v[1]}));
    const double a = v[0];
    const double b = v[1];
    // [[1,a,0],[0,1,0],[0,0,1]]·[[1,0,0],[b,1,0],[0,0,1]]·[[1,0,0],[0,1,0],[0.25,0,1]].
    EXPECT_MAT(posec::local_matrix(skeleton, 0, pose(skeleton, {{"j.a", a}, {"j.b", b}})),
               (Expected{1 + a * b, a, 0, 0.25,
                         b, 1, 0, -1.5,
                         0.25, 0, 1, 0.75}));
  }
}

// ---------------------------------------------------------------------------------------------
// A child's local matrix is its own: the parent's DoFs do not enter it.

TEST(JointTypesTwoJoints, LocalMatrixOfChildUsesOwnDofsOnly) {
  const auto skeleton = make_skeleton(
      R"({"name": "a", "type": "hinge", "axis": "z", "offset": [1, 2, 3]},
         {"name": "b", "parent": "a", "type": "hinge", "axis": "x", "offset": [0.25, -1.5, 0.75]})");
  EXPECT_EQ(dof_names(skeleton), (std::vector<std::string>{"a.angle", "b.angle"}));
  const auto phi = pose(skeleton, {{"a.angle", 1.1}, {"b.angle", -2.3}});
  const double c = std::cos(-2.3);
  const double s = std::sin(-2.3);
  EXPECT_MAT(posec::local_matrix(skeleton, 1, phi), (Expected{1, 0, 0, 0.25,
                                                              0, c, -s, -1.5,
                                                              0, s, c, 0.75}));
  EXPECT_MAT(posec::local_matrix(skeleton, 0, phi), affine(rot_z(1.1), Vec3{1, 2, 3}));
}

// ---------------------------------------------------------------------------------------------
// Compound joints equal the composition of primitive joints (the idea of Pinocchio's
// unittest/joint-universal.cpp).

TEST(JointTypesComposition, UniversalXyEqualsCustomRyRx) {
  const auto universal = make_skeleton(
      R"({"name": "j", "type": "universal", "axes": "xy", "offset": [0.25, -1.5, 0.75]})");
  const auto custom = make_skeleton(
      R"({"name": "j", "type": "custom", "channels": ["ry", "rx"], "offset": [0.25, -1.5, 0.75]})");
  for (const auto& v : kTriples) {
    SCOPED_TRACE(trace({v[0], v[1]}));
    const std::vector<std::pair<std::string, double>> values{{"j.rx", v[0]}, {"j.ry", v[1]}};
    EXPECT_MAT(posec::local_matrix(universal, 0, pose(universal, values)),
               as_expected(posec::local_matrix(custom, 0, pose(custom, values))));
  }
}

TEST(JointTypesComposition, BallEulerOrderEqualsReversedCustomChannels) {
  // "abc" applies a first: L = T(r)·Rc·Rb·Ra = custom ["rc", "rb", "ra"], DoFs mapped by name.
  for (const std::string& order : kEulerOrders) {
    SCOPED_TRACE("rotation " + order);
    const std::string reversed{order[2], order[1], order[0]};
    const auto ball = make_skeleton(R"({"name": "j", "type": "ball", "rotation": ")" + order +
                                    R"(", "offset": [0.25, -1.5, 0.75]})");
    const auto custom = make_skeleton(
        std::string(R"({"name": "j", "type": "custom", "offset": [0.25, -1.5, 0.75], "channels": [)") +
        "\"r" + reversed[0] + "\", \"r" + reversed[1] + "\", \"r" + reversed[2] + "\"]}");
    for (const auto& v : kTriples) {
      SCOPED_TRACE(trace({v[0], v[1], v[2]}));
      const std::vector<std::pair<std::string, double>> values{
          {std::string("j.r") + order[0], v[0]},
          {std::string("j.r") + order[1], v[1]},
          {std::string("j.r") + order[2], v[2]}};
      EXPECT_MAT(posec::local_matrix(ball, 0, pose(ball, values)),
                 as_expected(posec::local_matrix(custom, 0, pose(custom, values))));
    }
  }
}

TEST(JointTypesComposition, BallZyxEqualsCustomRxRyRz) {
  const auto ball = make_skeleton(
      R"({"name": "j", "type": "ball", "rotation": "zyx", "offset": [0.25, -1.5, 0.75]})");
  const auto custom = make_skeleton(
      R"({"name": "j", "type": "custom", "channels": ["rx", "ry", "rz"], "offset": [0.25, -1.5, 0.75]})");
  for (const auto& v : kTriples) {
    SCOPED_TRACE(trace({v[0], v[1], v[2]}));
    const std::vector<std::pair<std::string, double>> values{
        {"j.rz", v[0]}, {"j.ry", v[1]}, {"j.rx", v[2]}};
    EXPECT_MAT(posec::local_matrix(ball, 0, pose(ball, values)),
               as_expected(posec::local_matrix(custom, 0, pose(custom, values))));
  }
}

TEST(JointTypesComposition, PlanarEqualsCustomTranslationsThenRotation) {
  const auto planar = make_skeleton(
      R"({"name": "j", "type": "planar", "plane": "zx", "offset": [0.25, -1.5, 0.75]})");
  const auto custom = make_skeleton(
      R"({"name": "j", "type": "custom", "channels": ["tz", "tx", "ry"], "offset": [0.25, -1.5, 0.75]})");
  for (const auto& v : kTriples) {
    SCOPED_TRACE(trace({v[0], v[1], v[2]}));
    const std::vector<std::pair<std::string, double>> values{
        {"j.tz", v[0]}, {"j.tx", v[1]}, {"j.ry", v[2]}};
    EXPECT_MAT(posec::local_matrix(planar, 0, pose(planar, values)),
               as_expected(posec::local_matrix(custom, 0, pose(custom, values))));
  }
}

TEST(JointTypesComposition, Scale3EqualsCustomScales) {
  const auto scale3 = make_skeleton(
      R"({"name": "j", "type": "scale3", "offset": [0.25, -1.5, 0.75]})");
  const auto custom = make_skeleton(
      R"({"name": "j", "type": "custom", "channels": ["sx", "sy", "sz"], "offset": [0.25, -1.5, 0.75]})");
  const std::vector<std::pair<std::string, double>> values{
      {"j.sx", 2.0}, {"j.sy", -0.5}, {"j.sz", 3.25}};
  EXPECT_MAT(posec::local_matrix(scale3, 0, pose(scale3, values)),
             as_expected(posec::local_matrix(custom, 0, pose(custom, values))));
}

// World matrices of joint `joint` for pose phi.
posec::Affine world_of(const posec::Skeleton& skeleton, const std::vector<double>& phi,
                       std::size_t joint) {
  std::vector<posec::Affine> world(skeleton.joint_count());
  posec::evaluate_pose(skeleton, phi, world);
  return world.at(joint);
}

TEST(JointTypesComposition, FreeEqualsTranslationThenBallChild) {
  for (const std::string& rotation : {std::string("xyz"), std::string("yzx"), std::string("zyx")}) {
    SCOPED_TRACE("rotation " + rotation);
    const auto free = make_skeleton(R"({"name": "f", "type": "free", "rotation": ")" + rotation +
                                    R"(", "offset": [0.25, -1.5, 0.75]})");
    const auto split = make_skeleton(
        R"({"name": "t", "type": "translation", "offset": [0.25, -1.5, 0.75]},
           {"name": "b", "parent": "t", "type": "ball", "rotation": ")" +
        rotation + R"("})");
    for (std::size_t i = 0; i < kTriples.size(); ++i) {
      const auto& t = kTriples[(i + 2) % kTriples.size()];
      const auto& v = kTriples[i];
      SCOPED_TRACE(trace({t[0], t[1], t[2], v[0], v[1], v[2]}));
      std::vector<std::pair<std::string, double>> free_values{
          {"f.tx", t[0]}, {"f.ty", t[1]}, {"f.tz", t[2]}};
      std::vector<std::pair<std::string, double>> split_values{
          {"t.tx", t[0]}, {"t.ty", t[1]}, {"t.tz", t[2]}};
      for (std::size_t k = 0; k < 3; ++k) {
        free_values.emplace_back(std::string("f.r") + rotation[k], v[k]);
        split_values.emplace_back(std::string("b.r") + rotation[k], v[k]);
      }
      EXPECT_MAT(world_of(free, pose(free, free_values), 0),
                 as_expected(world_of(split, pose(split, split_values), 1)));
    }
  }
}

TEST(JointTypesComposition, FreeQuaternionEqualsTranslationThenBallChild) {
  const auto free = make_skeleton(
      R"({"name": "f", "type": "free", "rotation": "quaternion", "offset": [0.25, -1.5, 0.75]})");
  const auto split = make_skeleton(
      R"({"name": "t", "type": "translation", "offset": [0.25, -1.5, 0.75]},
         {"name": "b", "parent": "t", "type": "ball", "rotation": "quaternion"})");
  const std::vector<std::array<double, 4>> raw{
      {0.3, -0.5, 0.4, 0.6}, {-1.0, 2.0, 0.5, -0.25}, {0, 0, 0, 1}};
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const auto& q = raw[i];
    const auto& t = kTriples[i + 1];
    SCOPED_TRACE(trace({t[0], t[1], t[2], q[0], q[1], q[2], q[3]}));
    const auto free_phi = pose(free, {{"f.tx", t[0]}, {"f.ty", t[1]}, {"f.tz", t[2]},
                                      {"f.qx", q[0]}, {"f.qy", q[1]}, {"f.qz", q[2]}, {"f.qw", q[3]}});
    const auto split_phi = pose(split, {{"t.tx", t[0]}, {"t.ty", t[1]}, {"t.tz", t[2]},
                                        {"b.qx", q[0]}, {"b.qy", q[1]}, {"b.qz", q[2]}, {"b.qw", q[3]}});
    EXPECT_MAT(world_of(free, free_phi, 0), as_expected(world_of(split, split_phi, 1)));
  }
}

TEST(JointTypesComposition, ScrewEqualsPrismaticThenHingeChild) {
  const auto screw = make_skeleton(
      R"({"name": "s", "type": "screw", "axis": [1, 2, 2], "pitch": 0.75, "offset": [0.25, -1.5, 0.75]})");
  const auto split = make_skeleton(
      R"({"name": "p", "type": "prismatic", "axis": [1, 2, 2], "offset": [0.25, -1.5, 0.75]},
         {"name": "h", "parent": "p", "type": "hinge", "axis": [1, 2, 2]})");
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const auto screw_phi = pose(screw, {{"s.angle", t}});
    const auto split_phi = pose(split, {{"p.t", 0.75 * t / (2 * kPi)}, {"h.angle", t}});
    EXPECT_MAT(world_of(screw, screw_phi, 0), as_expected(world_of(split, split_phi, 1)));
  }
}

TEST(JointTypesComposition, QuaternionBallEqualsHingeAboutItsAxis) {
  const auto ball = make_skeleton(
      R"({"name": "j", "type": "ball", "rotation": "quaternion", "offset": [0.25, -1.5, 0.75]})");
  const auto hinge = make_skeleton(
      R"({"name": "j", "type": "hinge", "axis": [3, 0, -4], "offset": [0.25, -1.5, 0.75]})");
  for (double t : kAngles) {
    SCOPED_TRACE(trace({t}));
    const double s = std::sin(t / 2);
    const auto ball_phi = pose(ball, {{"j.qx", 0.6 * s}, {"j.qy", 0.0}, {"j.qz", -0.8 * s},
                                      {"j.qw", std::cos(t / 2)}});
    EXPECT_MAT(posec::local_matrix(ball, 0, ball_phi),
               as_expected(posec::local_matrix(hinge, 0, pose(hinge, {{"j.angle", t}}))));
  }
}

}  // namespace
