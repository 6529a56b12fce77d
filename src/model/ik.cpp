// Damped least squares with Levenberg–Marquardt damping and an active set for limits (ik.hpp).
#include "posec/model/ik.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "model/euler.hpp"
#include "posec/model/fk.hpp"

namespace posec {

namespace {

// μ (see solve) within these: above the largest no step lowers the error, and the pose is a
// local minimum.
constexpr double kMaxDamping = 1e12;
constexpr double kMinScale = 1e-6;
// A limit counts as reached within this fraction of its DoF's unit (rounding of Φ's text).
constexpr double kAtLimit = 1e-12;

glm::dvec3 transform_point(const Affine& w, const glm::dvec3& p) {
  return {w.m[0] * p.x + w.m[1] * p.y + w.m[2] * p.z + w.m[3],
          w.m[4] * p.x + w.m[5] * p.y + w.m[6] * p.z + w.m[7],
          w.m[8] * p.x + w.m[9] * p.y + w.m[10] * p.z + w.m[11]};
}

}  // namespace

glm::dquat frame_rotation(const Affine& w) {
  glm::dmat3 r;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) r[column][row] = w(row, column);
  }
  if (rotation_defect(w) > 1e-9) {
    Eigen::Matrix3d m;
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 3; ++column) m(row, column) = w(row, column);
    }
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d u = svd.matrixU();
    if ((u * svd.matrixV().transpose()).determinant() < 0.0) u.col(2) = -u.col(2);
    const Eigen::Matrix3d polar = u * svd.matrixV().transpose();
    for (int row = 0; row < 3; ++row) {
      for (int column = 0; column < 3; ++column) r[column][row] = polar(row, column);
    }
  }
  return glm::quat_cast(r);
}

namespace {

// The world-frame rotation vector taking `from` to `to`: log(to · from⁻¹), the shorter way round.
glm::dvec3 rotation_error(const glm::dquat& to, const glm::dquat& from) {
  glm::dquat q = to * glm::conjugate(from);
  if (q.w < 0.0) q = -q;
  const glm::dvec3 v(q.x, q.y, q.z);
  const double s = glm::length(v);
  if (s == 0.0) return glm::dvec3(0.0);
  return v * (2.0 * std::atan2(s, q.w) / s);
}

}  // namespace

double characteristic_length(const Skeleton& skeleton) {
  if (skeleton.joint_count() == 0) return 1.0;
  std::vector<Affine> world(skeleton.joint_count());
  evaluate_pose(skeleton, skeleton.rest_pose(), world);
  glm::dvec3 low(world[0].m[3], world[0].m[7], world[0].m[11]);
  glm::dvec3 high = low;
  for (const Affine& w : world) {
    const glm::dvec3 p(w.m[3], w.m[7], w.m[11]);
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  const double extent = std::max({high.x - low.x, high.y - low.y, high.z - low.z});
  return extent > 0.0 && std::isfinite(extent) ? extent : 1.0;
}

IkSolver::IkSolver(const Skeleton& skeleton, std::vector<IkEffector> effectors, IkSettings settings)
    : skeleton_(skeleton), effectors_(std::move(effectors)), settings_(std::move(settings)) {
  if (!settings_.movable.empty() && settings_.movable.size() != skeleton.dof_count()) {
    throw std::invalid_argument("IkSettings::movable: one entry per DoF, or none");
  }
  length_ = settings_.characteristic_length > 0.0 ? settings_.characteristic_length : posec::characteristic_length(skeleton);
  jacobian_options_.quaternion_increments = true;
  const JacobianColumns columns = jacobian_columns(skeleton, jacobian_options_);
  const std::size_t column_count = columns.names.size();
  column_dof_.resize(column_count);
  column_axis_.assign(column_count, -1);
  column_scale_.assign(column_count, 1.0);
  column_unit_.assign(column_count, 1.0);
  column_movable_.assign(column_count, 1);
  const double per_radian = 1.0 / radians_per(skeleton.angle_unit());
  for (std::size_t c = 0; c < column_count; ++c) {
    const std::uint32_t dof = columns.dof[c];
    column_dof_[c] = dof;
    column_axis_[c] = columns.increment_axis[c];
    switch (skeleton.dofs()[dof].kind) {
      case DofKind::Angle: column_unit_[c] = per_radian; break;
      case DofKind::Length:
        column_scale_[c] = length_;
        column_unit_[c] = length_;
        break;
      default: column_unit_[c] = 1.0; break;
    }
    if (!settings_.movable.empty()) {
      // A quaternion moves as a whole: its increment columns when its first component may.
      column_movable_[c] = settings_.movable[dof];
    }
  }
  if (settings_.euler_increments) find_euler_joints(columns);
  column_root_translation_.assign(column_count, 0);
  for (std::size_t c = 0; c < column_count; ++c) {
    const bool root = skeleton.joints()[columns.joint[c]].parent < 0;
    if (root && column_movable_[c] != 0 && skeleton.dofs()[column_dof_[c]].kind == DofKind::Length) {
      column_root_translation_[c] = 1;
      has_root_translation_ = true;
    }
  }
  // The column tree: a column's parent is the column before it in its joint, else the last column
  // of the nearest ancestor joint that has any.
  column_parent_.assign(column_count, -1);
  std::vector<std::int32_t> last_column(skeleton.joint_count(), -1);
  for (std::size_t c = 0; c < column_count; ++c) {
    const std::uint32_t joint = columns.joint[c];
    std::int32_t p = last_column[joint];
    for (std::int32_t j = skeleton.joints()[joint].parent; p < 0 && j >= 0; j = skeleton.joints()[static_cast<std::size_t>(j)].parent) {
      p = last_column[static_cast<std::size_t>(j)];
    }
    column_parent_[c] = p;
    last_column[joint] = static_cast<std::int32_t>(c);
  }
  // An effector's columns: its joint's and its ancestors', walked up the parent indices.
  std::vector<std::uint8_t> on_path(skeleton.joint_count());
  effector_columns_.resize(effectors_.size());
  for (std::size_t e = 0; e < effectors_.size(); ++e) {
    if (effectors_[e].joint >= skeleton.joint_count()) throw std::invalid_argument("IK effector joint out of range");
    std::fill(on_path.begin(), on_path.end(), 0);
    for (std::int32_t j = static_cast<std::int32_t>(effectors_[e].joint); j >= 0; j = skeleton.joints()[static_cast<std::size_t>(j)].parent) {
      on_path[static_cast<std::size_t>(j)] = 1;
    }
    for (std::size_t c = 0; c < column_count; ++c) {
      if (column_movable_[c] != 0 && on_path[columns.joint[c]] != 0) effector_columns_[e].push_back(static_cast<std::uint32_t>(c));
    }
  }
  jacobian_.resize(6 * column_count);
  hessian_.resize(column_count * column_count);
  chain_start_.resize(column_count);
  chain_depth_.resize(column_count);
  diagonal_.resize(column_count);
  gradient_.resize(column_count);
  step_.resize(column_count);
  held_.resize(column_count);
}

// Joints whose rotation is three Euler angles (consecutive rotations about distinct coordinate
// axes, the joint's last channels), free to move and without limits, in a skeleton that neither
// scales nor shears: they step by a rotation increment in the joint's frame instead, so that the
// solve has no gimbal lock (near it, Euler-angle columns lose a rank, and the solver crawls).
void IkSolver::find_euler_joints(const JacobianColumns& columns) {
  for (const Channel& ch : skeleton_.channels()) {
    if (ch.op == ChannelOp::Scale || ch.op == ChannelOp::Volume || ch.op == ChannelOp::Shear) return;
  }
  std::vector<std::int32_t> column_of(skeleton_.dof_count(), -1);
  for (std::size_t c = 0; c < columns.dof.size(); ++c) {
    if (columns.increment_axis[c] < 0) column_of[columns.dof[c]] = static_cast<std::int32_t>(c);
  }
  column_euler_.assign(column_dof_.size(), -1);
  for (std::uint32_t j = 0; j < skeleton_.joint_count(); ++j) {
    const Joint& joint = skeleton_.joints()[j];
    if (joint.channel_count < 3) continue;
    EulerJoint euler;
    euler.joint = j;
    bool usable = true;
    int axes_seen = 0;
    for (int k = 0; k < 3 && usable; ++k) {
      const Channel& ch = skeleton_.channels()[joint.first_channel + joint.channel_count - 3 + static_cast<std::uint32_t>(k)];
      usable = ch.op == ChannelOp::Rotate && ch.dof >= 0 && ch.axis.index >= 0 && (axes_seen & (1 << ch.axis.index)) == 0 &&
               ch.coefficient != 0.0;
      if (!usable) break;
      axes_seen |= 1 << ch.axis.index;
      const auto dof = static_cast<std::uint32_t>(ch.dof);
      const std::int32_t column = column_of[dof];
      usable = column >= 0 && column_movable_[static_cast<std::size_t>(column)] != 0 &&
               !(settings_.respect_limits && skeleton_.dofs()[dof].limits);
      euler.order[k] = static_cast<char>('x' + ch.axis.index);
      euler.dof[static_cast<std::size_t>(k)] = dof;
      euler.column[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(column);
      euler.coefficient[static_cast<std::size_t>(k)] = ch.coefficient;
    }
    // The rest of the joint's channels must come before, and not read these DoFs.
    for (std::uint32_t c = joint.first_channel; usable && c < joint.first_channel + joint.channel_count - 3; ++c) {
      const Channel& ch = skeleton_.channels()[c];
      for (const std::uint32_t dof : euler.dof) usable = usable && ch.dof != static_cast<std::int32_t>(dof);
      usable = usable && (ch.op == ChannelOp::Translate || ch.op == ChannelOp::Rotate);
    }
    if (!usable) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      column_euler_[euler.column[k]] = static_cast<std::int32_t>(euler_joints_.size());
      column_axis_[euler.column[k]] = static_cast<std::int8_t>(k);
      column_unit_[euler.column[k]] = 1.0;
    }
    euler_joints_.push_back(euler);
  }
}

double position_tolerance(const IkEffector& effector, const IkSettings& settings, double length) {
  return effector.position_tolerance.value_or(settings.position_tolerance.value_or(1e-7 * length));
}

double orientation_tolerance(const IkEffector& effector, const IkSettings& settings) {
  return effector.orientation_tolerance.value_or(settings.orientation_tolerance);
}

double IkSolver::position_tolerance(std::size_t effector) const {
  return posec::position_tolerance(effectors_[effector], settings_, length_);
}

double IkSolver::orientation_tolerance(std::size_t effector) const {
  return posec::orientation_tolerance(effectors_[effector], settings_);
}

double IkSolver::evaluate(std::span<const IkGoal> goals, IkResult* result) {
  const std::span<const Affine> world = workspace_.world();
  error_.clear();
  row_weight_.clear();
  if (result != nullptr) {
    result->effectors.assign(effectors_.size(), IkEffectorResult{});
    result->converged = true;
  }
  for (std::size_t e = 0; e < effectors_.size(); ++e) {
    const IkEffector& effector = effectors_[e];
    const IkGoal& goal = goals[e];
    IkEffectorResult measured;
    measured.reached = true;
    if (goal.active) {
      const Affine& w = world[effector.joint];
      if (effector.position) {
        const glm::dvec3 d = goal.position - transform_point(w, effector.point);
        const double k = std::sqrt(effector.position_weight) / length_;
        for (int i = 0; i < 3; ++i) {
          error_.push_back(k * d[i]);
          row_weight_.push_back(k);
        }
        measured.position_error = glm::length(d);
        measured.reached = measured.position_error <= position_tolerance(e);
      }
      if (effector.orientation) {
        const glm::dvec3 d = rotation_error(goal.orientation, frame_rotation(w));
        const double k = std::sqrt(effector.orientation_weight);
        for (int i = 0; i < 3; ++i) {
          error_.push_back(k * d[i]);
          row_weight_.push_back(k);
        }
        measured.orientation_error = glm::length(d);
        measured.reached = measured.reached && measured.orientation_error <= orientation_tolerance(e);
      }
      // NaN residuals (a pose FK cannot evaluate) are never reached.
      if (!std::isfinite(measured.position_error) || !std::isfinite(measured.orientation_error)) measured.reached = false;
    }
    if (result != nullptr) {
      result->effectors[e] = measured;
      result->converged = result->converged && measured.reached;
    }
  }
  double energy = 0.0;
  for (const double r : error_) energy += r * r;
  return 0.5 * energy;
}

namespace {

// H's lower triangle over one effector's path, from its scaled Jacobian stored column by column
// (`Rows` values each: 3 or 6): every entry a dot product of two columns, so that the scattered
// stores into H are one per pair of columns, not one per row.
template <std::size_t Rows>
void add_path_block(const double* columns, const std::vector<std::uint32_t>& path, const double* error,
                    std::size_t n, double* hessian, double* gradient) {
  const std::size_t k = path.size();
  for (std::size_t a = 0; a < k; ++a) {
    const double* ca = columns + a * Rows;
    double g = 0.0;
    for (std::size_t r = 0; r < Rows; ++r) g += ca[r] * error[r];
    gradient[path[a]] += g;
    double* h = hessian + static_cast<std::size_t>(path[a]) * n;
    for (std::size_t b = 0; b <= a; ++b) {
      const double* cb = columns + b * Rows;
      double dot = 0.0;
      for (std::size_t r = 0; r < Rows; ++r) dot += ca[r] * cb[r];
      h[path[b]] += dot;
    }
  }
}

}  // namespace

// JᵀWJ (its lower triangle) and JᵀWe over the movable columns, effector by effector: each touches
// only its path's columns, so many effectors cost the sum of their paths', not rows × columns².
void IkSolver::assemble(std::span<const IkGoal> goals) {
  const std::size_t n = column_dof_.size();
  std::fill(hessian_.begin(), hessian_.end(), 0.0);
  std::fill(gradient_.begin(), gradient_.end(), 0.0);
  const std::span<const Affine> world = workspace_.world();
  std::size_t row = 0;
  for (std::size_t e = 0; e < effectors_.size(); ++e) {
    const IkEffector& effector = effectors_[e];
    if (!goals[e].active) continue;
    workspace_.joint_jacobian(effector.joint, effector.point, jacobian_);
    const std::vector<std::uint32_t>& path = effector_columns_[e];
    const std::size_t k = path.size();
    const std::size_t rows = (effector.position ? 3 : 0) + (effector.orientation ? 3 : 0);
    const double* weight = row_weight_.data() + row;
    const glm::dvec3 x = transform_point(world[effector.joint], effector.point);
    path_rows_.resize(rows * k);
    for (std::size_t i = 0; i < k; ++i) {
      const std::uint32_t c = path[i];
      double* column = path_rows_.data() + i * rows;
      glm::dvec3 linear;
      glm::dvec3 angular;
      if (!column_euler_.empty() && column_euler_[c] >= 0) {
        // An Euler joint's increment about axis k of its world frame, ω = W·e_k through its
        // origin o: the point moves at ω × (x − o) and turns at ω.
        const Affine& w = world[euler_joints_[static_cast<std::size_t>(column_euler_[c])].joint];
        const auto axis = static_cast<int>(column_axis_[c]);
        angular = {w.m[axis], w.m[4 + axis], w.m[8 + axis]};
        linear = glm::cross(angular, x - glm::dvec3(w.m[3], w.m[7], w.m[11]));
      } else {
        for (int r = 0; r < 3; ++r) {
          linear[r] = column_scale_[c] * jacobian_[static_cast<std::size_t>(r) * n + c];
          angular[r] = jacobian_[static_cast<std::size_t>(3 + r) * n + c];
        }
      }
      std::size_t u = 0;
      for (int r = 0; r < 3 && effector.position; ++r, ++u) column[u] = weight[u] * linear[r];
      for (int r = 0; r < 3 && effector.orientation; ++r, ++u) column[u] = weight[u] * angular[r];
    }
    const double* error = error_.data() + row;
    if (rows == 6) {
      add_path_block<6>(path_rows_.data(), path, error, n, hessian_.data(), gradient_.data());
    } else {
      add_path_block<3>(path_rows_.data(), path, error, n, hessian_.data(), gradient_.data());
    }
    row += rows;
  }
}

// A column's DoF value after a scaled step s, in the DoF's own unit.
double IkSolver::moved(std::span<const double> phi, std::size_t column, double s) const {
  return phi[column_dof_[column]] + column_unit_[column] * s;
}

// (H + λI)·s = g − H·s_held over the free columns, into step_. H of a tree has the sparsity of its
// column tree (H_ab ≠ 0 only when a is an ancestor of b or b of a: an effector moves with both),
// so it factors as LᵀL with no fill-in, leaves first (Featherstone's LTL factorisation of the
// joint-space inertia, RBDA §6.5): Σ depth² operations rather than n³/3. Each column's row of L is
// packed along its chain of ancestors, nearest first, so that an ancestor's row is a tail of its
// descendant's and every update is a contiguous loop. Returns false when the system is not
// positive definite to rounding.
bool IkSolver::factor_and_solve(double lambda) {
  const std::size_t n = column_dof_.size();
  free_.clear();
  moved_.clear();
  for (std::size_t c = 0; c < n; ++c) {
    if (held_[c] == 0) {
      free_.push_back(static_cast<std::uint32_t>(c));
    } else if (step_[c] != 0.0) {
      moved_.push_back(static_cast<std::uint32_t>(c));  // stopped at a limit: its share goes first
    }
  }
  if (held_ != chains_held_) lay_out_chains();
  for (const std::uint32_t c : free_) {
    const double* h = hessian_.data() + static_cast<std::size_t>(c) * n;
    const std::uint32_t* chain = chains_.data() + chain_start_[c];
    double* row = rows_.data() + chain_start_[c];
    for (std::uint32_t t = 0; t < chain_depth_[c]; ++t) row[t] = h[chain[t]];
    diagonal_[c] = h[c] + lambda;
    double r = gradient_[c];
    for (const std::uint32_t m : moved_) r -= hessian(c, m) * step_[m];
    step_[c] = r;
  }
  for (auto it = free_.rbegin(); it != free_.rend(); ++it) {
    const std::uint32_t k = *it;
    const double d = diagonal_[k];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double root = std::sqrt(d);
    diagonal_[k] = root;
    const std::uint32_t depth = chain_depth_[k];
    double* row = rows_.data() + chain_start_[k];
    const std::uint32_t* chain = chains_.data() + chain_start_[k];
    for (std::uint32_t t = 0; t < depth; ++t) row[t] /= root;
    for (std::uint32_t m = 0; m < depth; ++m) {
      const std::uint32_t i = chain[m];
      const double ki = row[m];
      diagonal_[i] -= ki * ki;
      double* ancestor = rows_.data() + chain_start_[i];
      const double* tail = row + m + 1;
      for (std::uint32_t t = 0; t + m + 1 < depth; ++t) ancestor[t] -= ki * tail[t];
    }
  }
  // Lᵀy = b from the leaves up, then L·s = y from the root down.
  for (auto it = free_.rbegin(); it != free_.rend(); ++it) {
    const std::uint32_t k = *it;
    const double y = step_[k] / diagonal_[k];
    step_[k] = y;
    const double* row = rows_.data() + chain_start_[k];
    const std::uint32_t* chain = chains_.data() + chain_start_[k];
    for (std::uint32_t t = 0; t < chain_depth_[k]; ++t) step_[chain[t]] -= row[t] * y;
  }
  for (const std::uint32_t k : free_) {
    const double* row = rows_.data() + chain_start_[k];
    const std::uint32_t* chain = chains_.data() + chain_start_[k];
    double v = step_[k];
    for (std::uint32_t t = 0; t < chain_depth_[k]; ++t) v -= row[t] * step_[chain[t]];
    step_[k] = v / diagonal_[k];
  }
  return true;
}

// Each free column's chain of free ancestor columns, nearest first, packed one after another;
// made again only when another set of columns is held.
void IkSolver::lay_out_chains() {
  chains_held_ = held_;
  chains_.clear();
  for (const std::uint32_t c : free_) {
    std::int32_t p = column_parent_[c];
    while (p >= 0 && held_[static_cast<std::size_t>(p)] != 0) p = column_parent_[static_cast<std::size_t>(p)];
    chain_start_[c] = static_cast<std::uint32_t>(chains_.size());
    if (p < 0) {
      chain_depth_[c] = 0;
      continue;
    }
    const auto parent = static_cast<std::uint32_t>(p);
    chains_.push_back(parent);
    // The parent's chain follows: it was laid out before (parents come first).
    const std::uint32_t start = chain_start_[parent];
    for (std::uint32_t t = 0; t < chain_depth_[parent]; ++t) chains_.push_back(chains_[start + t]);
    chain_depth_[c] = chain_depth_[parent] + 1;
  }
  rows_.resize(chains_.size());
}

// Solves (H + λI)·s = g over the free columns, the held ones' steps fixed; a free column whose
// step crosses its limit is stopped there and held, and the rest solved again. Returns false when
// the system cannot be factored (λ too small for rounding).
bool IkSolver::solve_step(std::span<const double> phi, double lambda) {
  const std::size_t n = column_dof_.size();
  const std::vector<Dof>& dofs = skeleton_.dofs();
  // Held at the start: immovable columns, and limited ones at a limit the gradient pushes past.
  for (std::size_t c = 0; c < n; ++c) {
    step_[c] = 0.0;
    held_[c] = column_movable_[c] == 0 || (translation_only_ && column_root_translation_[c] == 0) ? 1 : 0;
    if (held_[c] != 0 || column_axis_[c] >= 0 || !settings_.respect_limits) continue;
    const std::optional<Limits>& limits = dofs[column_dof_[c]].limits;
    if (!limits) continue;
    const double value = phi[column_dof_[c]];
    const double slack = kAtLimit * std::max(1.0, std::abs(value));
    if ((value <= limits->min + slack && gradient_[c] < 0.0) || (value >= limits->max - slack && gradient_[c] > 0.0)) held_[c] = 1;
  }
  for (std::size_t round = 0; round <= n; ++round) {
    if (!factor_and_solve(lambda)) return false;
    bool crossed = false;
    for (const std::uint32_t c : free_) {
      if (column_axis_[c] >= 0 || !settings_.respect_limits) continue;
      const std::optional<Limits>& limits = dofs[column_dof_[c]].limits;
      if (!limits) continue;
      const double value = moved(phi, c, step_[c]);
      if (value < limits->min || value > limits->max) {
        const double bound = value < limits->min ? limits->min : limits->max;
        step_[c] = (bound - phi[column_dof_[c]]) / column_unit_[c];
        held_[c] = 1;
        crossed = true;
      }
    }
    if (!crossed) return true;
  }
  return true;
}

// H's entry for two columns, from the lower triangle assemble filled.
double IkSolver::hessian(std::size_t a, std::size_t b) const {
  const std::size_t n = column_dof_.size();
  return a >= b ? hessian_[a * n + b] : hessian_[b * n + a];
}

// Φ after the step: each column's DoF moved (kept within its limits against rounding), each
// quaternion turned by its increment, R ← exp([δθ]×)·R, and renormalised.
void IkSolver::apply_step(std::span<const double> from, std::span<double> to) const {
  std::copy(from.begin(), from.end(), to.begin());
  const std::vector<Dof>& dofs = skeleton_.dofs();
  for (std::size_t c = 0; c < column_dof_.size(); ++c) {
    const std::uint32_t d = column_dof_[c];
    if (column_axis_[c] < 0) {
      if (step_[c] == 0.0) continue;
      double value = moved(from, c, step_[c]);
      if (settings_.respect_limits && dofs[d].limits) value = std::clamp(value, dofs[d].limits->min, dofs[d].limits->max);
      to[d] = value;
      continue;
    }
    if (column_axis_[c] != 0) continue;
    if (!column_euler_.empty() && column_euler_[c] >= 0) {
      turn_euler(euler_joints_[static_cast<std::size_t>(column_euler_[c])], from, to);
      continue;
    }
    const glm::dvec3 turn(step_[c], step_[c + 1], step_[c + 2]);
    glm::dquat q(from[d + 3], from[d], from[d + 1], from[d + 2]);
    const double norm = glm::length(q);
    if (norm > 0.0) q /= norm;
    const double angle = glm::length(turn);
    if (angle > 0.0) q = glm::angleAxis(angle, turn / angle) * q;
    q = glm::normalize(q);
    to[d] = q.x;
    to[d + 1] = q.y;
    to[d + 2] = q.z;
    to[d + 3] = q.w;
  }
}

// R ← R·exp([δθ]×), as Euler angles again: of the two sets that give R, the one nearest the
// angles before (each angle within a turn of its old value), so that curves do not jump.
void IkSolver::turn_euler(const EulerJoint& euler, std::span<const double> from, std::span<double> to) const {
  glm::dvec3 old;
  glm::dmat3 r(1.0);
  for (int k = 0; k < 3; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    old[k] = euler.coefficient[kk] * from[euler.dof[kk]];
    glm::dvec3 axis(0.0);
    axis[euler.order[k] - 'x'] = 1.0;
    r = r * glm::mat3_cast(glm::angleAxis(old[k], axis));
  }
  const glm::dvec3 turn(step_[euler.column[0]], step_[euler.column[1]], step_[euler.column[2]]);
  const double angle = glm::length(turn);
  if (angle == 0.0) return;
  r = r * glm::mat3_cast(glm::angleAxis(angle, turn / angle));
  Affine m;
  for (int row = 0; row < 3; ++row) {
    for (int column = 0; column < 3; ++column) m(row, column) = r[column][row];
  }
  const std::array<double, 3> a = euler_from_matrix(m, std::string_view(euler.order, 3));
  const glm::dvec3 best = nearest_euler({a[0], a[1], a[2]}, old);
  for (std::size_t k = 0; k < 3; ++k) to[euler.dof[k]] = best[static_cast<int>(k)] / euler.coefficient[k];
}

// Of the Euler angles equal to `angles` as a rotation (the two sets, each angle give or take
// turns), those nearest `reference`.
glm::dvec3 IkSolver::nearest_euler(const glm::dvec3& angles, const glm::dvec3& reference) {
  const double pi = 3.14159265358979323846;
  const glm::dvec3 branches[2] = {angles, {angles[0] + pi, pi - angles[1], angles[2] + pi}};
  glm::dvec3 best(0.0);
  double best_distance = INFINITY;
  for (const glm::dvec3& branch : branches) {
    glm::dvec3 near;
    double distance = 0.0;
    for (int k = 0; k < 3; ++k) {
      near[k] = nearest_turn(branch[k], reference[k]);
      distance += std::abs(near[k] - reference[k]);
    }
    if (distance < best_distance) {
      best_distance = distance;
      best = near;
    }
  }
  return best;
}

// Each Euler joint's angles as the set nearest those it started from: the iterations may wander
// (a root that jumps far turns on the way) and come back by the other set, which would be a flip
// from the frame before.
void IkSolver::keep_euler_branches(std::span<const double> start, std::span<double> phi) const {
  for (const EulerJoint& euler : euler_joints_) {
    glm::dvec3 angles, reference;
    for (int k = 0; k < 3; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      angles[k] = euler.coefficient[kk] * phi[euler.dof[kk]];
      reference[k] = euler.coefficient[kk] * start[euler.dof[kk]];
    }
    const glm::dvec3 best = nearest_euler(angles, reference);
    for (std::size_t k = 0; k < 3; ++k) phi[euler.dof[k]] = best[static_cast<int>(k)] / euler.coefficient[k];
  }
}

IkResult IkSolver::measure(std::span<const IkGoal> goals, std::span<const double> phi) {
  IkResult result;
  workspace_.compute(skeleton_, phi, jacobian_options_);
  evaluate(goals, &result);
  return result;
}

// A step of the roots' translations alone, the rest held: the error is linear in them, so one
// step takes a root that jumps (a cut, a teleport) to where the targets went, before any joint
// turns to make up for it; and it spares most frames of a walk an iteration.
double IkSolver::move_root_first(std::span<const IkGoal> goals, std::span<double> phi, double energy, IkResult& result) {
  assemble(goals);
  translation_only_ = true;
  const bool solved = solve_step(phi, 1e-12 * (energy + settings_.base_damping));
  translation_only_ = false;
  if (!solved) return energy;
  apply_step(phi, trial_);
  workspace_.compute(skeleton_, trial_, jacobian_options_);
  IkResult tried;
  const double trial_energy = evaluate(goals, &tried);
  if (trial_energy < energy) {
    std::copy(trial_.begin(), trial_.end(), phi.begin());
    tried.iterations = result.iterations;
    result = std::move(tried);
    return trial_energy;
  }
  workspace_.compute(skeleton_, phi, jacobian_options_);
  return energy;
}

// The decrease of E the linear model predicts for the step: sᵀg − ½·sᵀHs.
double IkSolver::predicted_decrease() const {
  const std::size_t n = column_dof_.size();
  double linear = 0.0;
  double quadratic = 0.0;
  for (std::size_t a = 0; a < n; ++a) {
    if (step_[a] == 0.0) continue;
    linear += step_[a] * gradient_[a];
    const double* h = hessian_.data() + a * n;
    double row = 0.5 * h[a] * step_[a];
    for (std::size_t b = 0; b < a; ++b) row += h[b] * step_[b];
    quadratic += step_[a] * row;
  }
  return linear - quadratic;
}

IkResult IkSolver::solve(std::span<const IkGoal> goals, std::span<double> phi, std::uint64_t seed) {
  if (goals.size() != effectors_.size()) throw std::invalid_argument("IK: one goal per effector");
  double energy = 0.0;
  if (settings_.restarts > 0) original_.assign(phi.begin(), phi.end());
  IkResult result = solve_from(goals, phi, &energy);
  for (int r = 0; r < settings_.restarts && !result.converged; ++r) {
    restart_.assign(original_.begin(), original_.end());
    random_start(seed * 1000003u + static_cast<std::uint64_t>(r), restart_);
    double restart_energy = 0.0;
    IkResult again = solve_from(goals, restart_, &restart_energy);
    again.iterations += result.iterations;
    if (again.converged || restart_energy < energy) {
      // Euler angles as near the frame's own start as the rotation allows.
      keep_euler_branches(original_, restart_);
      std::copy(restart_.begin(), restart_.end(), phi.begin());
      energy = restart_energy;
      result = std::move(again);
    } else {
      result.iterations = again.iterations;
    }
  }
  return result;
}

// A start within the limits: every movable DoF with limits uniform between them, an unlimited
// angle uniform over a turn, a quaternion uniform over rotations; the rest as they are. From a
// 64-bit mix of the seed (SplitMix64), not a standard library distribution, so that every platform
// gives the same starts.
void IkSolver::random_start(std::uint64_t seed, std::span<double> phi) const {
  std::uint64_t state = seed;
  auto uniform = [&state]() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  };
  const double turn = 2.0 * 3.14159265358979323846 / radians_per(skeleton_.angle_unit());
  for (std::size_t c = 0; c < column_dof_.size(); ++c) {
    if (column_movable_[c] == 0) continue;
    const std::uint32_t d = column_dof_[c];
    const Dof& dof = skeleton_.dofs()[d];
    if (column_axis_[c] > 0) continue;
    if (column_axis_[c] == 0 && dof.kind == DofKind::QuaternionComponent) {
      // A unit quaternion from four normals' directions, by three uniforms (Shoemake).
      const double u1 = uniform(), u2 = uniform(), u3 = uniform();
      const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
      const double pi2 = 2.0 * 3.14159265358979323846;
      phi[d] = a * std::sin(pi2 * u2);
      phi[d + 1] = a * std::cos(pi2 * u2);
      phi[d + 2] = b * std::sin(pi2 * u3);
      phi[d + 3] = b * std::cos(pi2 * u3);
      continue;
    }
    if (dof.limits && settings_.respect_limits) {
      phi[d] = dof.limits->min + uniform() * (dof.limits->max - dof.limits->min);
    } else if (dof.kind == DofKind::Angle) {
      phi[d] = (uniform() - 0.5) * turn;
    }
  }
}

// One solve from phi as it is.
IkResult IkSolver::solve_from(std::span<const IkGoal> goals, std::span<double> phi, double* energy_out) {
  IkResult result;
  workspace_.compute(skeleton_, phi, jacobian_options_);
  double energy = evaluate(goals, &result);
  trial_.resize(phi.size());
  start_.assign(phi.begin(), phi.end());
  // λ = μ·(E + λ̄): Sugihara's damping at μ = 1, μ then adapted by how well the linear model
  // predicted each step (Nielsen's rule), so that a long way to go (a root that jumps) is not
  // walked in small steps, nor a curved valley (an Euler joint near gimbal lock) in failed ones.
  double scale = 1.0;
  double raise = 2.0;
  IkResult tried;
  if (!result.converged && has_root_translation_) energy = move_root_first(goals, phi, energy, result);
  while (!result.converged && result.iterations < settings_.max_iterations) {
    ++result.iterations;
    assemble(goals);
    bool accepted = false;
    while (scale < kMaxDamping) {
      if (solve_step(phi, scale * (energy + settings_.base_damping))) {
        apply_step(phi, trial_);
        workspace_.compute(skeleton_, trial_, jacobian_options_);
        const double trial_energy = evaluate(goals, &tried);
        if (trial_energy < energy) {
          const double predicted = predicted_decrease();
          const double gain = predicted > 0.0 ? (energy - trial_energy) / predicted : 1.0;
          std::copy(trial_.begin(), trial_.end(), phi.begin());
          energy = trial_energy;
          tried.iterations = result.iterations;
          std::swap(result, tried);
          const double cube = (2.0 * gain - 1.0) * (2.0 * gain - 1.0) * (2.0 * gain - 1.0);
          scale = std::max(kMinScale, scale * std::max(1.0 / 3.0, 1.0 - cube));
          raise = 2.0;
          accepted = true;
          break;
        }
      }
      scale *= raise;
      raise *= 2.0;
    }
    if (!accepted) {
      // No step lowers the error: the closest pose this start leads to.
      workspace_.compute(skeleton_, phi, jacobian_options_);
      evaluate(goals, &result);
      break;
    }
  }
  if (result.iterations > 0) keep_euler_branches(start_, phi);
  *energy_out = energy;
  return result;
}

}  // namespace posec
