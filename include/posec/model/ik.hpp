// Inverse kinematics: Φ that brings effectors (points fixed in joints' frames) to goals in world
// space, position and orientation, weighted, within the DoFs' limits.
//
// The solver is damped least squares on the analytic Jacobian (jacobian.hpp), with the damping of
// Sugihara's Levenberg–Marquardt IK ("Solvability-unconcerned inverse kinematics by the
// Levenberg–Marquardt method", 2011): each step solves (JᵀWJ + λI)·Δ = JᵀW·e with λ = E + λ̄,
// E = ½·eᵀWe the weighted squared error, so that the step is Gauss–Newton near a solution (fast,
// exact) and steepest descent far from one or at a singularity (stable); a step that does not
// lower E is refused and λ̄ raised, one that does lowers λ̄ again. Rows are made comparable by a
// characteristic length ℓ: a position error of ℓ weighs as an orientation error of one radian, and
// a length DoF moves in units of ℓ.
//
// Limits: an active set. A DoF at a limit that the error pushes outward is held there for the
// step; a DoF whose step would cross a limit is stopped at it, held, and the step solved again
// without it. No pose the solver returns is outside a limit. A quaternion DoF steps on the rotation
// manifold: three columns of a rotation increment (R ← exp([δθ]×)·R), renormalised.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "posec/model/jacobian.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

// A point fixed in a joint's frame, and what of it the solver is to bring where.
struct IkEffector {
  std::uint32_t joint = 0;
  glm::dvec3 point{0.0};  // in the joint's frame, in the skeleton's length unit
  bool position = true;
  bool orientation = false;
  double position_weight = 1.0;
  double orientation_weight = 1.0;
  // Reached when the position is within this distance (the skeleton's length unit) and the
  // orientation within this angle (radians). Unset: IkSettings' defaults.
  std::optional<double> position_tolerance;
  std::optional<double> orientation_tolerance;
};

// Where one effector is to be, for one pose. Parts an effector does not constrain are not read;
// `active` false leaves the effector out of this pose (a frame without its target).
struct IkGoal {
  glm::dvec3 position{0.0};
  glm::dquat orientation{1.0, 0.0, 0.0, 0.0};  // world frame, unit
  bool active = true;
};

struct IkSettings {
  int max_iterations = 100;
  // When a solve ends without reaching every target, up to this many more from pseudo-random
  // starts within the limits (TRAC-IK's way out of a local minimum), the best kept; each start
  // depends only on the solve's seed, so results do not depend on threads.
  int restarts = 0;
  // ℓ: see above. 0: characteristic_length(skeleton).
  double characteristic_length = 0.0;
  // Defaults for effectors that give none: 1e-7 × ℓ and 1e-7 rad.
  std::optional<double> position_tolerance;
  double orientation_tolerance = 1e-7;
  // Per DoF, whether the solver may move it; empty: all.
  std::vector<std::uint8_t> movable;
  bool respect_limits = true;
  // Joints of three Euler angles, without limits, step by a rotation increment in their own frame
  // (no gimbal lock in the solve); false: by their angles, as every other DoF.
  bool euler_increments = true;
  double base_damping = 1e-9;  // λ̄, in the scaled units
};

// The rotation of a frame: its 3×3 part when that is a rotation, else the nearest rotation (the
// polar factor), what an orientation target of a frame that scales or shears is compared with.
[[nodiscard]] glm::dquat frame_rotation(const Affine& world);

// The skeleton's height: the largest extent of its rest pose's joint origins along one world axis
// (the length unit); 1 when the rest pose is a point.
[[nodiscard]] double characteristic_length(const Skeleton& skeleton);

// An effector's tolerances: its own, else the settings', else their defaults (`length`: ℓ).
[[nodiscard]] double position_tolerance(const IkEffector& effector, const IkSettings& settings, double length);
[[nodiscard]] double orientation_tolerance(const IkEffector& effector, const IkSettings& settings);

struct IkEffectorResult {
  double position_error = 0.0;     // the length unit
  double orientation_error = 0.0;  // radians
  bool reached = false;            // within its tolerances (an inactive goal counts as reached)
};

struct IkResult {
  int iterations = 0;
  bool converged = false;  // every effector reached
  std::vector<IkEffectorResult> effectors;
};

// One solver for a skeleton and a set of effectors, reused pose after pose (its scratch grows
// once). Not for two threads at once: one solver per thread.
class IkSolver {
 public:
  IkSolver(const Skeleton& skeleton, std::vector<IkEffector> effectors, IkSettings settings = {});

  // Moves phi (all of Φ, in the skeleton's units; its start) towards the goals, one per effector.
  // phi must be within the limits where they are respected (clamp it first); it stays so. `seed`
  // picks the restarts' starts (a clip passes its frame number).
  IkResult solve(std::span<const IkGoal> goals, std::span<double> phi, std::uint64_t seed = 0);

  // The residuals of phi, without solving.
  IkResult measure(std::span<const IkGoal> goals, std::span<const double> phi);

  [[nodiscard]] const std::vector<IkEffector>& effectors() const { return effectors_; }
  [[nodiscard]] double characteristic_length() const { return length_; }
  [[nodiscard]] double position_tolerance(std::size_t effector) const;
  [[nodiscard]] double orientation_tolerance(std::size_t effector) const;

 private:
  // The weighted, scaled error of the pose last computed, into error_; returns E and fills result.
  double evaluate(std::span<const IkGoal> goals, IkResult* result);
  IkResult solve_from(std::span<const IkGoal> goals, std::span<double> phi, double* energy);
  void random_start(std::uint64_t seed, std::span<double> phi) const;
  void assemble(std::span<const IkGoal> goals);
  bool solve_step(std::span<const double> phi, double lambda);
  void apply_step(std::span<const double> from, std::span<double> to) const;
  [[nodiscard]] double moved(std::span<const double> phi, std::size_t column, double s) const;
  [[nodiscard]] double hessian(std::size_t a, std::size_t b) const;
  [[nodiscard]] double predicted_decrease() const;
  bool factor_and_solve(double lambda);
  double move_root_first(std::span<const IkGoal> goals, std::span<double> phi, double energy, IkResult& result);
  void lay_out_chains();
  struct EulerJoint {
    std::uint32_t joint = 0;
    std::array<std::uint32_t, 3> column{};
    std::array<std::uint32_t, 3> dof{};
    std::array<double, 3> coefficient{};
    char order[3] = {'x', 'y', 'z'};  // the axes in channel (multiplication) order
  };
  void find_euler_joints(const JacobianColumns& columns);
  void turn_euler(const EulerJoint& euler, std::span<const double> from, std::span<double> to) const;
  [[nodiscard]] static glm::dvec3 nearest_euler(const glm::dvec3& angles, const glm::dvec3& reference);
  void keep_euler_branches(std::span<const double> start, std::span<double> phi) const;

  Skeleton skeleton_;
  std::vector<IkEffector> effectors_;
  IkSettings settings_;
  double length_ = 1.0;
  JacobianOptions jacobian_options_;
  JacobianWorkspace workspace_;
  // Per column: its DoF (a quaternion increment's: the quaternion's first) and axis (-1, or 0..2),
  // the factor that scales its Jacobian column (ℓ for a length), the factor from a scaled step to
  // the DoF's own unit, and whether it may move.
  std::vector<std::uint32_t> column_dof_;
  std::vector<std::int8_t> column_axis_;
  std::vector<double> column_scale_;
  std::vector<double> column_unit_;
  std::vector<std::uint8_t> column_movable_;
  std::vector<EulerJoint> euler_joints_;
  std::vector<std::uint8_t> column_root_translation_;  // per column: a root's length DoF, movable
  bool has_root_translation_ = false;
  bool translation_only_ = false;  // solve_step holds every other column
  std::vector<std::int32_t> column_euler_;  // per column: its Euler joint, or -1 (empty: none)
  // Per effector: the movable columns that move it (its joint's and its ancestors').
  std::vector<std::vector<std::uint32_t>> effector_columns_;
  std::vector<double> error_;            // rows: 3 per position, 3 per orientation, scaled and weighted
  std::vector<double> row_weight_;       // √weight / scale per row
  std::vector<double> jacobian_;         // 6 × columns scratch
  std::vector<double> path_rows_;        // one effector's scaled Jacobian on its path, column by column
  std::vector<double> hessian_;          // columns²: JᵀWJ
  std::vector<double> gradient_;         // columns: JᵀWe
  std::vector<double> step_;             // columns: the scaled step
  std::vector<std::uint8_t> held_;       // per column: held at a limit this step
  std::vector<std::uint32_t> free_;      // the columns not held
  std::vector<std::uint32_t> moved_;     // the held columns stopped at a limit, with a step
  std::vector<std::int32_t> column_parent_;  // per column: its parent in the column tree, or -1
  // Per free column: where its chain of free ancestors (and its row of L, packed alike) starts,
  // and how long it is; the held columns they were laid out for.
  std::vector<std::uint32_t> chain_start_, chain_depth_, chains_;
  std::vector<std::uint8_t> chains_held_;
  std::vector<double> rows_, diagonal_;      // L: off the diagonal along each chain, and on it
  std::vector<double> trial_;            // Φ tried
  std::vector<double> start_;            // Φ the solve started from
  std::vector<double> restart_;          // Φ of a restart
  std::vector<double> original_;         // Φ the first of the restarts started from
};

}  // namespace posec
