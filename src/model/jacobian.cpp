// Analytic Jacobians: each channel that reads a DoF gives, in its own frame F (the joint's matrix
// before the channel applies), the velocity D = dC·C⁻¹ that a unit change of the DoF makes of the
// points after it; F·D·F⁻¹ carries it to the world. See jacobian.hpp for what the columns mean.
#include "posec/model/jacobian.hpp"

#include "hwy/highway.h"
#include "model/channel_ops-inl.h"
#include "model/frame_phi.hpp"

#include <Eigen/Dense>

#include "model/sin_cos_array.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace posec {

namespace ops = HWY_NAMESPACE::channel_ops;
using Scalar = ops::ScalarNumber;

namespace {

// A velocity in a channel's frame: dx = lin·x + t for a point x after the channel.
struct LocalVelocity {
  Eigen::Matrix3d lin = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& u) {
  Eigen::Matrix3d m;
  m << 0.0, -u.z(), u.y(), u.z(), 0.0, -u.x(), -u.y(), u.x(), 0.0;
  return m;
}

Eigen::Vector3d vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

bool drives_quaternion_increments(const Channel& ch, const JacobianOptions& options) {
  return options.quaternion_increments && ch.op == ChannelOp::Quaternion && ch.dof >= 0;
}

// Where each DoF's column is: its own, or for a quaternion with increments three columns from the
// first of its four DoFs (the other three have none, -1). first_column: per joint, and one past the
// last joint's.
struct ColumnLayout {
  std::vector<std::int32_t> column;
  std::vector<bool> increment_head;
  std::vector<std::uint32_t> first_column;
};

ColumnLayout column_layout(const Skeleton& skeleton, const JacobianOptions& options) {
  ColumnLayout layout;
  layout.column.assign(skeleton.dof_count(), -1);
  layout.increment_head.assign(skeleton.dof_count(), false);
  std::vector<bool> tail(skeleton.dof_count(), false);
  for (const Channel& ch : skeleton.channels()) {
    if (!drives_quaternion_increments(ch, options)) continue;
    layout.increment_head[static_cast<std::size_t>(ch.dof)] = true;
    for (int k = 1; k < 4; ++k) tail[static_cast<std::size_t>(ch.dof + k)] = true;
  }
  layout.first_column.assign(skeleton.joint_count() + 1, 0);
  std::int32_t next = 0;
  for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
    layout.first_column[j] = static_cast<std::uint32_t>(next);
    const Joint& joint = skeleton.joints()[j];
    for (std::uint32_t d = joint.first_dof; d < joint.first_dof + joint.dof_count; ++d) {
      if (tail[d]) continue;
      layout.column[d] = next;
      next += layout.increment_head[d] ? 3 : 1;
    }
  }
  layout.first_column.back() = static_cast<std::uint32_t>(next);
  return layout;
}

[[noreturn]] void singular(const Skeleton& skeleton, const Channel& ch, const std::string& why) {
  const std::size_t joint = skeleton.dofs()[static_cast<std::size_t>(ch.dof)].joint;
  throw std::domain_error("joint \"" + skeleton.joints()[joint].name + "\": " + why +
                          ", so its Jacobian is not defined at this pose");
}

// The velocities of one channel, per unit of each DoF it reads (in Φ's units), in its frame.
// Calls `add(dof_or_column_offset, velocity)`.
template <class Add>
void channel_velocities(const Skeleton& skeleton, const Channel& ch, const FramePhi& phi,
                        const JacobianOptions& options, Add add) {
  const Eigen::Vector3d u = vec(ch.axis.direction);
  LocalVelocity v;
  switch (ch.op) {
    case ChannelOp::Translate:
      v.t = u * ch.coefficient;
      add(0, v);
      return;
    case ChannelOp::Rotate:
      v.lin = cross_matrix(u) * ch.coefficient;
      add(0, v);
      return;
    case ChannelOp::Scale: {
      const double s = ch.coefficient * phi.dof(ch.dof);
      if (s == 0.0) singular(skeleton, ch, "its scale is 0");
      v.lin = u * u.transpose() * (ch.coefficient / s);
      add(0, v);
      return;
    }
    case ChannelOp::Volume: {
      const double s = ch.coefficient * phi.dof(ch.dof);
      if (!(s > 0.0)) singular(skeleton, ch, "its volume-preserving scale is not > 0");
      const Eigen::Matrix3d along = u * u.transpose();
      v.lin = (along - 0.5 * (Eigen::Matrix3d::Identity() - along)) * (ch.coefficient / s);
      add(0, v);
      return;
    }
    case ChannelOp::Shear: {
      Eigen::Matrix3d h = Eigen::Matrix3d::Identity();
      for (int t = 0; t < ch.shear_term_count; ++t) {
        h(ch.shear_terms[static_cast<std::size_t>(t)] / 3, ch.shear_terms[static_cast<std::size_t>(t)] % 3) +=
            phi.dof(ch.dof + t);
      }
      Eigen::Matrix3d inverse;
      bool invertible = false;
      h.computeInverseWithCheck(inverse, invertible, 0.0);
      if (!invertible) singular(skeleton, ch, "its shear is singular");
      for (int t = 0; t < ch.shear_term_count; ++t) {
        Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
        e(ch.shear_terms[static_cast<std::size_t>(t)] / 3, ch.shear_terms[static_cast<std::size_t>(t)] % 3) = 1.0;
        v.lin = e * inverse;
        add(t, v);
      }
      return;
    }
    case ChannelOp::Quaternion: {
      if (drives_quaternion_increments(ch, options)) {
        for (int i = 0; i < 3; ++i) {
          v.lin = cross_matrix(Eigen::Vector3d::Unit(i));
          add(i, v);
        }
        return;
      }
      const Eigen::Vector4d q(phi.dof(ch.dof), phi.dof(ch.dof + 1), phi.dof(ch.dof + 2), phi.dof(ch.dof + 3));
      const double norm = q.norm();
      if (!(norm > 0.0)) singular(skeleton, ch, "its quaternion is zero");
      const Eigen::Vector4d unit = q / norm;
      for (int i = 0; i < 4; ++i) {
        // d(q/|q|)/dq_i, then ω = 2·vec(q̇ ⊗ q*), the rotation's velocity in the channel's frame.
        const Eigen::Vector4d dq = (Eigen::Vector4d::Unit(i) - unit * unit(i)) / norm;
        const Eigen::Vector3d a(dq(0), dq(1), dq(2));
        const Eigen::Vector3d b(unit(0), unit(1), unit(2));
        const Eigen::Vector3d omega = 2.0 * (unit(3) * a - dq(3) * b - a.cross(b));
        v.lin = cross_matrix(omega);
        add(i, v);
      }
      return;
    }
  }
}

// A rotation about u in the rigid frame f, k per unit: A = [ω]×, b = −ω × o, with ω = k·F·u and o
// F's origin.
template <class Field>
[[gnu::always_inline]] inline void add_rotation_field(Field& field, const Affine& f, const double u[3], double k) {
  double w[3];
  for (int r = 0; r < 3; ++r) w[r] = k * (f.m[r * 4] * u[0] + f.m[r * 4 + 1] * u[1] + f.m[r * 4 + 2] * u[2]);
  const double o[3] = {f.m[3], f.m[7], f.m[11]};
  field.a[1] -= w[2];
  field.a[2] += w[1];
  field.a[3] += w[2];
  field.a[5] -= w[0];
  field.a[6] -= w[1];
  field.a[7] += w[0];
  field.b[0] -= w[1] * o[2] - w[2] * o[1];
  field.b[1] -= w[2] * o[0] - w[0] * o[2];
  field.b[2] -= w[0] * o[1] - w[1] * o[0];
}

}  // namespace

JacobianColumns jacobian_columns(const Skeleton& skeleton, const JacobianOptions& options) {
  const ColumnLayout layout = column_layout(skeleton, options);
  JacobianColumns columns;
  columns.names.resize(layout.first_column.back());
  columns.joint.resize(layout.first_column.back());
  columns.dof.resize(layout.first_column.back());
  columns.increment_axis.assign(layout.first_column.back(), -1);
  for (std::size_t d = 0; d < skeleton.dof_count(); ++d) {
    if (layout.column[d] < 0) continue;
    const Dof& dof = skeleton.dofs()[d];
    const auto c = static_cast<std::size_t>(layout.column[d]);
    if (layout.increment_head[d]) {
      const std::string prefix = dof.full_name.substr(0, dof.full_name.size() - 1);  // "hips.qx" → "hips.q"
      for (std::size_t i = 0; i < 3; ++i) {
        columns.names[c + i] = prefix + ".r" + static_cast<char>('x' + i);
        columns.joint[c + i] = dof.joint;
        columns.dof[c + i] = static_cast<std::uint32_t>(d);
        columns.increment_axis[c + i] = static_cast<std::int8_t>(i);
      }
    } else {
      columns.names[c] = dof.full_name;
      columns.joint[c] = dof.joint;
      columns.dof[c] = static_cast<std::uint32_t>(d);
    }
  }
  return columns;
}

void JacobianWorkspace::compute(const Skeleton& skeleton, std::span<const double> phi,
                                const JacobianOptions& options) {
  if (!laid_out_ || &skeleton_.joints() != &skeleton.joints() || increments_ != options.quaternion_increments) {
    ColumnLayout layout = column_layout(skeleton, options);
    skeleton_ = skeleton;
    column_of_ = std::move(layout.column);
    first_column_ = std::move(layout.first_column);
    increments_ = options.quaternion_increments;
    angle_dof_.resize(skeleton.dof_count());
    for (std::size_t d = 0; d < skeleton.dof_count(); ++d) angle_dof_[d] = skeleton.dofs()[d].kind == DofKind::Angle ? 1 : 0;
    rotations_.clear();
    for (std::size_t c = 0; c < skeleton.channels().size(); ++c) {
      const Channel& ch = skeleton.channels()[c];
      if (ch.op == ChannelOp::Rotate && ch.dof >= 0) rotations_.push_back(static_cast<std::uint32_t>(c));
    }
    laid_out_ = true;
  }
  const std::vector<std::int32_t>& column_of = column_of_;
  columns_.assign(first_column_.back(), Field{});
  world_.resize(skeleton.joint_count());
  rigid_.resize(skeleton.joint_count());
  const FramePhi frame{phi};
  const double per_radian = 1.0 / radians_per(skeleton.angle_unit());
  // Every DoF-driven rotation's sine and cosine in one SIMD pass: most of a pose's cost otherwise.
  angles_.resize(rotations_.size());
  sines_.resize(rotations_.size());
  cosines_.resize(rotations_.size());
  for (std::size_t k = 0; k < rotations_.size(); ++k) {
    const Channel& ch = skeleton.channels()[rotations_[k]];
    angles_[k] = ch.coefficient * phi[static_cast<std::size_t>(ch.dof)];
  }
  sin_cos_array(angles_.data(), angles_.size(), sines_.data(), cosines_.data());
  std::size_t rotation = 0;
  for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
    const Joint& joint = skeleton.joints()[j];
    Affine f;
    f.m[3] = joint.offset.x;
    f.m[7] = joint.offset.y;
    f.m[11] = joint.offset.z;
    // Whether f is a rotation and a translation: then F⁻¹ is its transpose, and a rotation's field
    // is ω = F·u with its pivot at F's origin, with no inverse to take.
    bool rigid = true;
    if (joint.parent >= 0) {
      // W_parent · T(offset): the parent's linear part, its origin moved by the offset.
      const Affine& p = world_[static_cast<std::size_t>(joint.parent)];
      f = p;
      for (int r = 0; r < 3; ++r) {
        f.m[r * 4 + 3] += p.m[r * 4] * joint.offset.x + p.m[r * 4 + 1] * joint.offset.y + p.m[r * 4 + 2] * joint.offset.z;
      }
      rigid = rigid_[static_cast<std::size_t>(joint.parent)] != 0;
    }
    const Channel* channels = skeleton.channels().data() + joint.first_channel;
    for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
      const Channel& ch = channels[c];
      if (ch.dof >= 0 && ch.op == ChannelOp::Rotate && rigid) {
        // The common case, inline: A = [ω]×, b = −ω × o, with ω = F·u per radian and o = F's origin.
        const auto d = static_cast<std::size_t>(ch.dof);
        const double u[3] = {ch.axis.direction.x, ch.axis.direction.y, ch.axis.direction.z};
        add_rotation_field(columns_[static_cast<std::size_t>(column_of[d])], f, u,
                           ch.coefficient * (angle_dof_[d] != 0 ? per_radian : 1.0));
      } else if (ch.dof >= 0) {
        add_channel_fields(skeleton, ch, phi, options, f, rigid, per_radian, column_of);
      }
      if (ch.op == ChannelOp::Rotate && ch.dof >= 0) {
        const double sine = sines_[rotation];
        const double cosine = cosines_[rotation++];
        if (ch.axis.index >= 0) {
          ops::rotate_coordinate<Scalar>(f.m, ch.axis.index, cosine, sine);
        } else {
          ops::rotate_axis<Scalar>(f.m, ch.axis.direction, cosine, sine);
        }
      } else {
        ops::apply_channel<Scalar>(f.m, ch, frame);
      }
      rigid = rigid && (ch.op == ChannelOp::Translate || ch.op == ChannelOp::Rotate || ch.op == ChannelOp::Quaternion);
    }
    world_[j] = f;
    rigid_[j] = rigid ? 1 : 0;
  }
}

void JacobianWorkspace::add_channel_fields(const Skeleton& skeleton, const Channel& ch, std::span<const double> phi,
                                           const JacobianOptions& options, const Affine& f, bool rigid,
                                           double per_radian, const std::vector<std::int32_t>& column_of) {
  const FramePhi frame{phi};
  const bool increments = drives_quaternion_increments(ch, options);
  auto field_of = [&](int k, double& scale) -> Field& {
    // A DoF's own column, or for quaternion increments the k-th of the triple.
    const auto dof = static_cast<std::size_t>(ch.dof + (increments ? 0 : k));
    const auto column = static_cast<std::size_t>(column_of[dof] + (increments ? k : 0));
    scale = !increments && angle_dof_[dof] != 0 ? per_radian : 1.0;
    return columns_[column];
  };
  Eigen::Matrix3d lin;
  lin << f.m[0], f.m[1], f.m[2], f.m[4], f.m[5], f.m[6], f.m[8], f.m[9], f.m[10];
  const Eigen::Vector3d t(f.m[3], f.m[7], f.m[11]);
  // F⁻¹: a rigid frame's is its transpose. A translation's velocity has no linear part, so it needs
  // none (nor an invertible frame): any matrix serves there.
  Eigen::Matrix3d inverse = rigid ? Eigen::Matrix3d(lin.transpose()) : Eigen::Matrix3d::Identity();
  if (!rigid && ch.op != ChannelOp::Translate) {
    bool invertible = false;
    lin.computeInverseWithCheck(inverse, invertible, 0.0);
    if (!invertible) singular(skeleton, ch, "the frame it moves in is scaled to zero");
  }
  channel_velocities(skeleton, ch, frame, options, [&](int k, const LocalVelocity& local) {
    double scale = 1.0;
    Field& field = field_of(k, scale);
    if (rigid && ch.op == ChannelOp::Quaternion) {
      // local.lin = [ω]×: a rotation.
      const double u[3] = {local.lin(2, 1), local.lin(0, 2), local.lin(1, 0)};
      add_rotation_field(field, f, u, scale);
      return;
    }
    const Eigen::Matrix3d a = lin * local.lin * inverse * scale;
    const Eigen::Vector3d b = (lin * local.t) * scale - a * t;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) field.a[r * 3 + c] += a(r, c);
      field.b[r] += b(r);
    }
  });
}

void JacobianWorkspace::joint_jacobian(std::size_t joint, const glm::dvec3& point, std::span<double> out) const {
  const std::size_t n = columns_.size();
  if (out.size() != 6 * n) throw std::invalid_argument("joint_jacobian: out must hold 6 × column_count() values");
  std::fill(out.begin(), out.end(), 0.0);
  const Affine& w = world_[joint];
  double x[3];
  for (int r = 0; r < 3; ++r) x[r] = w(r, 0) * point.x + w(r, 1) * point.y + w(r, 2) * point.z + w(r, 3);
  for (std::int32_t j = static_cast<std::int32_t>(joint); j >= 0; j = skeleton_.joints()[static_cast<std::size_t>(j)].parent) {
    for (std::uint32_t c = first_column_[static_cast<std::size_t>(j)]; c < first_column_[static_cast<std::size_t>(j) + 1]; ++c) {
      const Field& field = columns_[c];
      for (int r = 0; r < 3; ++r) {
        out[static_cast<std::size_t>(r) * n + c] =
            field.a[r * 3] * x[0] + field.a[r * 3 + 1] * x[1] + field.a[r * 3 + 2] * x[2] + field.b[r];
      }
      out[3 * n + c] = 0.5 * (field.a[7] - field.a[5]);
      out[4 * n + c] = 0.5 * (field.a[2] - field.a[6]);
      out[5 * n + c] = 0.5 * (field.a[3] - field.a[1]);
    }
  }
}

}  // namespace posec
