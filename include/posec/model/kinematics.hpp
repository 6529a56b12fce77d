// Kinematic quantities of a sampled clip, joint by joint: position, orientation (a unit quaternion,
// its sign following the previous frame), Euler angles, and the derivatives of the samples —
// velocity, acceleration, angular velocity and angular acceleration — from finite differences over
// a few neighbouring frames, so that a clip of any length streams through in flat memory.
//
// The formulas (README, "Kinematic quantities"): with t the frame times, every derivative at frame i
// is a weighted sum over frames i−1, i, i+1 (i, i+1, i+2 at the first frame, i−2, i−1, i at the last)
// whose weights are those of the quadratic through the three samples, differentiated at t_i
// (Fornberg's weights): second order for unequal steps, exact for polynomials of degree ≤ 2.
// Rotations are differenced through the log map, never by their components: the rotation vectors
// r_k = log(q_k ⊗ q_i⁻¹) (world; q_i⁻¹ ⊗ q_k in the joint's own axes) of the neighbours relative to
// frame i take the place of the samples, r_i = 0. Angular acceleration differences ω the same way.
// Acceleration at the ends uses four frames (the cubic through them), when there are four.
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <stdexcept>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "posec/base/units.hpp"
#include "posec/model/fk.hpp"

namespace posec {

enum class Quantity {
  Matrices, Positions, Quaternions, Euler, Velocity, Acceleration, AngularVelocity, AngularAcceleration, Speed
};

struct QuantitySpec {
  Quantity kind = Quantity::Matrices;
  std::string euler_order;  // for Euler: three distinct axis letters in multiplication order
};

// "positions,quaternions,velocity" into specs; throws std::invalid_argument with a message that
// names the unknown or repeated item (with the nearest valid name).
[[nodiscard]] std::vector<QuantitySpec> parse_quantities(std::string_view list);
// The names parse_quantities takes ("euler:ORDER" for Euler angles).
[[nodiscard]] const std::vector<std::string_view>& quantity_names();
// The CSV columns of one quantity: "x", "y", "z" for positions, and so on.
[[nodiscard]] std::vector<std::string> quantity_columns(const QuantitySpec& quantity);

enum class ReferenceFrame { World, Parent, Local };

struct SavitzkyGolay {
  std::size_t window = 0;  // odd, ≥ 3
  std::size_t order = 0;   // < window
};

// Throws std::invalid_argument unless the window is odd and at least 3 and the order below it.
void check_savitzky_golay(const SavitzkyGolay& sg);

struct KinematicsOptions {
  std::vector<QuantitySpec> quantities;
  ReferenceFrame frame = ReferenceFrame::World;
  AngleUnit rate_unit = AngleUnit::Radian;  // of angular velocity and acceleration
  std::optional<SavitzkyGolay> smooth;       // applied to positions and orientations first
};

[[nodiscard]] bool needs_derivatives(const KinematicsOptions& options);

// One joint at one frame. Angular quantities in radians (per second); the writer converts.
struct JointKinematics {
  Affine matrix;  // world, or relative to the parent for ReferenceFrame::Parent
  std::array<double, 3> position{};
  std::array<double, 4> quaternion{0, 0, 0, 1};  // x, y, z, w
  std::array<double, 3> velocity{};
  std::array<double, 3> acceleration{};
  std::array<double, 3> angular_velocity{};
  std::array<double, 3> angular_acceleration{};
};

// A frame the stream cannot take: a matrix that is not finite, a time that does not increase.
struct KinematicsError : std::invalid_argument {
  KinematicsError(std::size_t frame_index, const std::string& message)
      : std::invalid_argument(message), frame(frame_index) {}
  std::size_t frame;
};

// Frames in (their time, every joint's world matrix), their quantities out once the neighbours
// they need have come, in order. Holds a few frames only (three each side, plus a smoothing window).
class KinematicsStream {
 public:
  // joint_names for messages; parents as in the skeleton (for ReferenceFrame::Parent).
  KinematicsStream(std::vector<std::string> joint_names, std::vector<std::int32_t> parents, KinematicsOptions options);

  // Throws std::invalid_argument when a matrix is not finite ("frame N, joint J: …"), or, when
  // derivatives are asked for, when the time does not increase.
  void push(double time, std::span<const Affine> world);
  // No more frames: those held become ready. Throws std::invalid_argument when a smoothing window
  // is longer than the clip.
  void finish();
  // The next ready frame: its index, time and joints; false when none is ready yet.
  bool pop(std::size_t& frame, double& time, std::vector<JointKinematics>& joints);
  [[nodiscard]] std::size_t pushed() const { return pushed_; }

 private:
  struct Sample {
    double time = 0.0;
    std::vector<Affine> matrix;
    std::vector<std::array<double, 3>> p;  // as pushed
    std::vector<std::array<double, 4>> q;  // continuous with the previous frame
    bool smoothed = false;
    std::vector<std::array<double, 3>> sp;  // smoothed, when smoothing is asked for
    std::vector<std::array<double, 4>> sq;
    // What derivatives read: the smoothed samples when smoothing, else those pushed.
    [[nodiscard]] const std::vector<std::array<double, 3>>& fitted_p() const { return smoothed ? sp : p; }
    [[nodiscard]] const std::vector<std::array<double, 4>>& fitted_q() const { return smoothed ? sq : q; }
    bool has_omega = false;
    std::vector<std::array<double, 3>> omega;
  };
  [[nodiscard]] std::size_t count() const;  // frames in the clip: known once finished
  Sample& at(std::size_t frame);
  Sample& smoothed(std::size_t frame);
  Sample& with_omega(std::size_t frame);
  void angular(std::size_t frame, std::vector<JointKinematics>& joints);
  [[nodiscard]] std::vector<std::size_t> stencil(std::size_t frame, int order) const;

  std::vector<std::string> names_;
  std::vector<std::int32_t> parents_;
  KinematicsOptions options_;
  bool derivatives_ = false;
  std::size_t reach_ = 0;      // frames each side a frame's quantities may read
  std::vector<std::vector<double>> savgol_;  // per position in the window
  std::deque<Sample> samples_;
  std::size_t first_ = 0;      // the frame index of samples_.front()
  std::size_t next_out_ = 0;
  std::size_t pushed_ = 0;
  bool finished_ = false;
};

}  // namespace posec
