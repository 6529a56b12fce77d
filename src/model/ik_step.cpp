// One IK step (ik.hpp): the damped system over the columns not held at a limit, factored along the
// column tree, the active set's rounds, and Φ moved by the step.
#include <algorithm>
#include <cmath>

#include <glm/gtc/quaternion.hpp>

#include "posec/model/ik.hpp"

namespace posec {

namespace {

// A limit counts as reached within this fraction of its DoF's unit (rounding of Φ's text).
constexpr double kAtLimit = 1e-12;

}  // namespace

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

}  // namespace posec
