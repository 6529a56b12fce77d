// TRS decomposition, the SVD of 3×3 matrices (Eigen's), the continuity rules that keep animated
// decompositions smooth, and local_trs, the scalar TRS of a joint (channel_ops-inl.h's TRS ops on
// plain doubles).
#include "model/trs.hpp"

#include "model/affine_product.hpp"

#include "hwy/highway.h"
#include "model/channel_ops-inl.h"
#include "model/frame_phi.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace posec {

namespace ops = HWY_NAMESPACE::channel_ops;
using Scalar = ops::ScalarNumber;

namespace {

void linear_part(const Affine& m, double out[9]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[r * 3 + c] = m(r, c);
  }
}

double det3(const double a[9]) {
  return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
         a[2] * (a[3] * a[7] - a[4] * a[6]);
}

// Column k of a row-major 3×3.
Vec3 column(const double a[9], int k) { return {a[k], a[3 + k], a[6 + k]}; }
void set_column(double a[9], int k, const Vec3& c) {
  a[k] = c[0];
  a[3 + k] = c[1];
  a[6 + k] = c[2];
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 scaled(const Vec3& a, double k) { return {a[0] * k, a[1] * k, a[2] * k}; }

void transpose(const double a[9], double out[9]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out[c * 3 + r] = a[r * 3 + c];
  }
}

}  // namespace

Quat quaternion_from_rotation(const double r[9]) {
  const double trace = r[0] + r[4] + r[8];
  Quat q;
  if (trace > 0.0) {
    const double s = 0.5 / std::sqrt(trace + 1.0);
    q = {(r[7] - r[5]) * s, (r[2] - r[6]) * s, (r[3] - r[1]) * s, 0.25 / s};
  } else if (r[0] > r[4] && r[0] > r[8]) {
    const double s = 2.0 * std::sqrt(1.0 + r[0] - r[4] - r[8]);
    q = {0.25 * s, (r[1] + r[3]) / s, (r[2] + r[6]) / s, (r[7] - r[5]) / s};
  } else if (r[4] > r[8]) {
    const double s = 2.0 * std::sqrt(1.0 + r[4] - r[0] - r[8]);
    q = {(r[1] + r[3]) / s, 0.25 * s, (r[5] + r[7]) / s, (r[2] - r[6]) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r[8] - r[0] - r[4]);
    q = {(r[2] + r[6]) / s, (r[5] + r[7]) / s, 0.25 * s, (r[3] - r[1]) / s};
  }
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= n;
  return q;
}

double trs_residual(const Affine& m) {
  double a[9];
  linear_part(m, a);
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const Vec3 ci = column(a, i);
      const Vec3 cj = column(a, j);
      const double ni = norm(ci);
      const double nj = norm(cj);
      if (ni == 0.0 || nj == 0.0) continue;
      worst = std::max(worst, std::abs(dot(ci, cj)) / (ni * nj));
    }
  }
  return worst;
}

std::optional<Trs> decompose_trs(const Affine& m, double tolerance) {
  if (trs_residual(m) > tolerance) return std::nullopt;
  double a[9];
  linear_part(m, a);
  Trs trs;
  trs.translation = {m(0, 3), m(1, 3), m(2, 3)};
  double r[9];
  for (int k = 0; k < 3; ++k) {
    const Vec3 c = column(a, k);
    const double n = norm(c);
    if (n == 0.0) return std::nullopt;  // a zero scale has no rotation to speak of
    // A rotation's columns have length 1 up to rounding: say 1, so that rest scales read as none.
    trs.scale[k] = std::abs(n - 1.0) <= 4e-16 * 4 ? 1.0 : n;
    set_column(r, k, scaled(c, 1.0 / n));
  }
  if (det3(r) < 0.0) {
    trs.scale[0] = -trs.scale[0];
    set_column(r, 0, scaled(column(r, 0), -1.0));
  }
  trs.rotation = quaternion_from_rotation(r);
  return trs;
}

// GCC 12 reports JacobiSVD's singular values as maybe uninitialised, which they are not (every one is
// written before it is read).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
Svd3 svd3(const double a[9]) {
  // Eigen's two-sided Jacobi SVD: a = u · diag(σ) · vᵀ, σ descending and ≥ 0, u completed to an
  // orthonormal basis where singular values vanish. Then both made rotations: a reflection in v
  // goes into u's last column with it, one left in u into the sign of the last singular value.
  Eigen::Matrix3d m;
  m << a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8];
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  Eigen::Matrix3d v = svd.matrixV();
  Eigen::Vector3d sigma = svd.singularValues();
  if (v.determinant() < 0.0) {
    v.col(2) = -v.col(2);
    u.col(2) = -u.col(2);
  }
  if (u.determinant() < 0.0) {
    u.col(2) = -u.col(2);
    sigma(2) = -sigma(2);
  }
  Svd3 out{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      out.u[r * 3 + c] = u(r, c);
      out.v[r * 3 + c] = v(r, c);
    }
  }
  out.sigma = {sigma(0), sigma(1), sigma(2)};
  return out;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

Split split_matrix(const Affine& m, const Split* previous) {
  double a[9];
  linear_part(m, a);
  Svd3 svd = svd3(a);
  if (previous != nullptr) {
    // Follow the previous frame: the permutation of singular vectors that best matches its v, then
    // signs that keep each pair of columns pointing the same way (flipping a column of u and of v
    // together leaves the product unchanged).
    std::array<int, 3> best{0, 1, 2};
    double best_score = -1.0;
    std::array<int, 3> perm{0, 1, 2};
    do {
      double score = 0.0;
      for (int k = 0; k < 3; ++k) score += std::abs(dot(column(svd.v, perm[k]), column(previous->svd.v, k)));
      if (score > best_score + 1e-12) {
        best_score = score;
        best = perm;
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    Svd3 ordered = svd;
    for (int k = 0; k < 3; ++k) {
      set_column(ordered.u, k, column(svd.u, best[k]));
      set_column(ordered.v, k, column(svd.v, best[k]));
      ordered.sigma[k] = svd.sigma[best[k]];
    }
    for (int k = 0; k < 3; ++k) {
      if (dot(column(ordered.v, k), column(previous->svd.v, k)) < 0.0) {
        set_column(ordered.u, k, scaled(column(ordered.u, k), -1.0));
        set_column(ordered.v, k, scaled(column(ordered.v, k), -1.0));
      }
    }
    // Reordering and flips may have made u or v a reflection; fold it into a singular value's sign.
    if (det3(ordered.v) < 0.0) {
      const int k = 2;
      set_column(ordered.v, k, scaled(column(ordered.v, k), -1.0));
      ordered.sigma[k] = -ordered.sigma[k];
    }
    if (det3(ordered.u) < 0.0) {
      const int k = 2;
      set_column(ordered.u, k, scaled(column(ordered.u, k), -1.0));
      ordered.sigma[k] = -ordered.sigma[k];
    }
    svd = ordered;
  }
  Split split;
  split.svd = svd;
  split.outer.translation = {m(0, 3), m(1, 3), m(2, 3)};
  split.outer.rotation = quaternion_from_rotation(svd.u);
  split.outer.scale = svd.sigma;
  double vt[9];
  transpose(svd.v, vt);
  split.inner = quaternion_from_rotation(vt);
  if (previous != nullptr) {
    split.outer.rotation = continuous(split.outer.rotation, previous->outer.rotation);
    split.inner = continuous(split.inner, previous->inner);
  }
  return split;
}

bool trs_by_construction(const Skeleton& skeleton, const Joint& joint) {
  int stage = 0;  // 0 translations, 1 rotations, 2 axis scales
  for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
    const Channel& ch = skeleton.channels()[joint.first_channel + c];
    int needed = 0;
    switch (ch.op) {
      case ChannelOp::Translate: needed = 0; break;
      case ChannelOp::Rotate:
      case ChannelOp::Quaternion: needed = 1; break;
      case ChannelOp::Scale:
      case ChannelOp::Volume:
        if (ch.axis.index < 0) return false;
        needed = 2;
        break;
      case ChannelOp::Shear: return false;
    }
    if (needed < stage) return false;
    stage = needed;
  }
  return true;
}

Quat multiply(const Quat& a, const Quat& b) {
  const auto q = ops::quaternion_product<Scalar, double>({a[0], a[1], a[2], a[3]}, {b[0], b[1], b[2], b[3]});
  return {q.x, q.y, q.z, q.w};
}

Quat slerp(const Quat& a, const Quat& b, double s) {
  double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  const double sign = d < 0 ? -1.0 : 1.0;
  d = std::abs(d);
  double wa = 1.0 - s;
  double wb = s;
  // Close quaternions interpolate linearly (then normalised), where sin θ would lose precision.
  if (d < 0.9995) {
    const double theta = std::acos(std::min(d, 1.0));
    wa = std::sin((1.0 - s) * theta) / std::sin(theta);
    wb = std::sin(s * theta) / std::sin(theta);
  }
  Quat out;
  for (int i = 0; i < 4; ++i) out[i] = wa * a[i] + sign * wb * b[i];
  const double n = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
  if (n > 0) {
    for (double& x : out) x /= n;
  }
  return out;
}

Trs local_trs(const Skeleton& skeleton, std::size_t joint_index, std::span<const double> phi) {
  const Joint& joint = skeleton.joints()[joint_index];
  ops::TrsAccumulator<Scalar> acc(joint.offset);
  const FramePhi frame{phi};
  for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
    ops::accumulate_trs<Scalar>(acc, skeleton.channels()[joint.first_channel + c], frame);
  }
  // Normalised by dividing each component (the batched path multiplies by one reciprocal).
  const double norm = std::sqrt(acc.q.x * acc.q.x + acc.q.y * acc.q.y + acc.q.z * acc.q.z + acc.q.w * acc.q.w);
  Trs trs;
  trs.translation = {acc.t[0], acc.t[1], acc.t[2]};
  trs.rotation = {acc.q.x / norm, acc.q.y / norm, acc.q.z / norm, acc.q.w / norm};
  trs.scale = {acc.s[0], acc.s[1], acc.s[2]};
  return trs;
}

namespace {

// trs_matrix's entries into m, inline for compose_trs.
inline void put_trs_matrix(const Trs& trs, Affine& m) {
  const auto& [x, y, z, w] = trs.rotation;
  const double r[9] = {1 - 2 * y * y - 2 * z * z, 2 * x * y - 2 * w * z, 2 * x * z + 2 * w * y,
                       2 * x * y + 2 * w * z, 1 - 2 * x * x - 2 * z * z, 2 * y * z - 2 * w * x,
                       2 * x * z - 2 * w * y, 2 * y * z + 2 * w * x, 1 - 2 * x * x - 2 * y * y};
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) m(row, c) = r[row * 3 + c] * trs.scale[c];
    m(row, 3) = trs.translation[row];
  }
}

}  // namespace

Affine trs_matrix(const Trs& trs) {
  Affine m;
  put_trs_matrix(trs, m);
  return m;
}

void compose_trs(const Affine* parent, const Trs& trs, Affine& out) {
  if (parent == nullptr) {
    put_trs_matrix(trs, out);
    return;
  }
  // The same operations as *parent * trs_matrix(trs), in one function: the same bits.
  Affine local;
  put_trs_matrix(trs, local);
  Affine product;
  multiply_affine(*parent, local, product);
  out = product;
}

}  // namespace posec
