// Damped least squares with Levenberg–Marquardt damping (ik.hpp): the solver set up for a skeleton,
// the error and its Jacobian, the iterations and restarts. A step is in ik_step.cpp, the Euler
// joints in ik_euler.cpp.
#include "posec/model/ik.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
