// World CSV with kinematic quantities out. Numbers as in the world-matrix CSV: shortest round trip,
// or --precision digits.
#include "posec/formats/kinematics_csv.hpp"

#include <cmath>
#include <numbers>

#include "posec/base/number_format.hpp"
#include "formats/csv_text.hpp"
#include "model/euler.hpp"
#include "model/trs.hpp"

namespace posec {

KinematicsCsvWriter::KinematicsCsvWriter(OutputFile& out, const Skeleton& skeleton, const KinematicsOptions& options,
                                         int precision)
    : out_(out), options_(options), precision_(precision),
      rate_factor_(options.rate_unit == AngleUnit::Degree ? 180.0 / std::numbers::pi : 1.0) {
  for (const Joint& joint : skeleton.joints()) names_.push_back(quote_csv(joint.name));
  std::size_t euler = 0;
  for (const QuantitySpec& q : options_.quantities) euler += q.kind == Quantity::Euler ? 1 : 0;
  previous_euler_.assign(euler * names_.size(), {0, 0, 0});
  std::string header;
  if (options_.smooth) {
    header += "# smoothed: Savitzky-Golay, window " + std::to_string(options_.smooth->window) + " frames, order " +
              std::to_string(options_.smooth->order) + ", on positions and orientations before differencing\n";
  }
  header += "frame,time,joint";
  for (const QuantitySpec& q : options_.quantities) {
    for (const std::string& column : quantity_columns(q)) header += "," + column;
  }
  header += '\n';
  out_.write(header);
}

void KinematicsCsvWriter::write_frame(std::size_t frame, double time, std::span<const JointKinematics> joints) {
  text_.clear();
  std::string prefix = std::to_string(frame) + ",";
  append_number(prefix, time, precision_);
  prefix += ',';
  auto number = [&](double v) {
    text_ += ',';
    append_number(text_, v, precision_);
  };
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointKinematics& k = joints[j];
    text_ += prefix;
    text_ += names_[j];
    std::size_t euler = 0;
    for (const QuantitySpec& q : options_.quantities) {
      switch (q.kind) {
        case Quantity::Matrices:
          for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 4; ++c) number(k.matrix(r, c));
          }
          text_ += ",0,0,0,1";
          break;
        case Quantity::Positions:
          for (const double v : k.position) number(v);
          break;
        case Quantity::Quaternions:
          for (const double v : k.quaternion) number(v);
          break;
        case Quantity::Euler: {
          std::array<double, 3>& previous = previous_euler_[euler++ * joints.size() + j];
          std::array<double, 3> angles = euler_from_matrix(trs_matrix({{0, 0, 0}, k.quaternion, {1, 1, 1}}), q.euler_order);
          for (std::size_t a = 0; a < 3; ++a) {
            angles[a] = first_frame_ ? angles[a] : nearest_turn(angles[a], previous[a]);
            previous[a] = angles[a];
            number(angles[a] * 180.0 / std::numbers::pi);
          }
          break;
        }
        case Quantity::Velocity:
          for (const double v : k.velocity) number(v);
          break;
        case Quantity::Acceleration:
          for (const double v : k.acceleration) number(v);
          break;
        case Quantity::AngularVelocity:
          for (const double v : k.angular_velocity) number(v * rate_factor_);
          break;
        case Quantity::AngularAcceleration:
          for (const double v : k.angular_acceleration) number(v * rate_factor_);
          break;
        case Quantity::Speed:
          number(std::sqrt(k.velocity[0] * k.velocity[0] + k.velocity[1] * k.velocity[1] + k.velocity[2] * k.velocity[2]));
          break;
      }
    }
    text_ += '\n';
  }
  first_frame_ = false;
  out_.write(text_);
}

}  // namespace posec
