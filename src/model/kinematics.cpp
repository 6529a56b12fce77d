// Kinematic quantities of a sampled clip: see kinematics.hpp for the formulas.
#include "posec/model/kinematics.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/suggest.hpp"
#include "model/trs.hpp"
#include "posec/base/error.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

namespace {


constexpr std::string_view kNames[] = {"matrices", "positions", "quaternions", "euler:ORDER", "velocity",
                                       "acceleration", "angular-velocity", "angular-acceleration", "speed"};

bool valid_euler_order(std::string_view order) {
  if (order.size() != 3) return false;
  for (const char c : order) {
    if (c != 'x' && c != 'y' && c != 'z') return false;
  }
  return order[0] != order[1] && order[1] != order[2] && order[0] != order[2];
}

// Fornberg's weights: w[k] for the derivative of order `m` at x0 of the polynomial through (x_k).
std::vector<double> difference_weights(std::span<const double> x, double x0, int m) {
  const std::size_t n = x.size();
  std::vector<std::vector<double>> c(n, std::vector<double>(static_cast<std::size_t>(m) + 1, 0.0));
  double c1 = 1.0;
  double c4 = x[0] - x0;
  c[0][0] = 1.0;
  for (std::size_t i = 1; i < n; ++i) {
    const int mn = std::min<int>(static_cast<int>(i), m);
    double c2 = 1.0;
    const double c5 = c4;
    c4 = x[i] - x0;
    for (std::size_t j = 0; j < i; ++j) {
      const double c3 = x[i] - x[j];
      c2 *= c3;
      if (j == i - 1) {
        for (int k = mn; k >= 1; --k) {
          c[i][static_cast<std::size_t>(k)] =
              c1 * (k * c[i - 1][static_cast<std::size_t>(k - 1)] - c5 * c[i - 1][static_cast<std::size_t>(k)]) / c2;
        }
        c[i][0] = -c1 * c5 * c[i - 1][0] / c2;
      }
      for (int k = mn; k >= 1; --k) {
        c[j][static_cast<std::size_t>(k)] =
            (c4 * c[j][static_cast<std::size_t>(k)] - k * c[j][static_cast<std::size_t>(k - 1)]) / c3;
      }
      c[j][0] = c4 * c[j][0] / c3;
    }
    c1 = c2;
  }
  std::vector<double> w(n);
  for (std::size_t k = 0; k < n; ++k) w[k] = c[k][static_cast<std::size_t>(m)];
  return w;
}

Quat conjugate(const Quat& q) { return {-q[0], -q[1], -q[2], q[3]}; }

// The rotation vector (axis · angle, |angle| ≤ π) of a unit quaternion.
Vec3 log_map(Quat q) {
  if (q[3] < 0) q = {-q[0], -q[1], -q[2], -q[3]};
  const double s = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  if (s < 1e-300) return {0, 0, 0};
  const double k = 2.0 * std::atan2(s, q[3]) / s;
  return {q[0] * k, q[1] * k, q[2] * k};
}

// The rotation of a matrix's linear part (its columns normalised first, so that axis scales do not
// count), as a unit quaternion.
Quat quaternion_of(const Affine& m) {
  double r[9];
  for (int col = 0; col < 3; ++col) {
    const double n = std::sqrt(m(0, col) * m(0, col) + m(1, col) * m(1, col) + m(2, col) * m(2, col));
    for (int row = 0; row < 3; ++row) r[row * 3 + col] = n > 0 ? m(row, col) / n : m(row, col);
  }
  return quaternion_from_rotation(r);
}

Affine relative_to(const Affine& parent, const Affine& child) {
  Eigen::Matrix4d p = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d c = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 4; ++k) {
      p(r, k) = parent(r, k);
      c(r, k) = child(r, k);
    }
  }
  const Eigen::Matrix4d rel = p.inverse() * c;
  Affine out;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 4; ++k) out(r, k) = rel(r, k);
  }
  return out;
}

// The Savitzky–Golay weights of a window, for each position in it: the least-squares polynomial
// of `order` through the window's samples, evaluated there.
std::vector<std::vector<double>> savgol_weights(const SavitzkyGolay& sg) {
  const auto w = static_cast<Eigen::Index>(sg.window);
  const auto terms = static_cast<Eigen::Index>(sg.order) + 1;
  const double centre = static_cast<double>(sg.window - 1) / 2;
  Eigen::MatrixXd v(w, terms);
  for (Eigen::Index i = 0; i < w; ++i) {
    for (Eigen::Index j = 0; j < terms; ++j) v(i, j) = std::pow(static_cast<double>(i) - centre, static_cast<double>(j));
  }
  const Eigen::MatrixXd fit = (v.transpose() * v).ldlt().solve(v.transpose());  // terms × window
  std::vector<std::vector<double>> weights(sg.window, std::vector<double>(sg.window));
  for (Eigen::Index at = 0; at < w; ++at) {
    const Eigen::RowVectorXd row = v.row(at) * fit;
    for (Eigen::Index k = 0; k < w; ++k) weights[static_cast<std::size_t>(at)][static_cast<std::size_t>(k)] = row(k);
  }
  return weights;
}

}  // namespace

const std::vector<std::string_view>& quantity_names() {
  static const std::vector<std::string_view> names(std::begin(kNames), std::end(kNames));
  return names;
}

std::vector<QuantitySpec> parse_quantities(std::string_view list) {
  std::vector<QuantitySpec> out;
  std::vector<std::string> seen;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item(list.substr(start, comma - start));
    start = comma + 1;
    QuantitySpec spec;
    if (item.starts_with("euler:")) {
      spec.kind = Quantity::Euler;
      spec.euler_order = item.substr(6);
      if (!valid_euler_order(spec.euler_order)) {
        throw std::invalid_argument("\"" + item + "\": an Euler order is three distinct letters of x, y, z (euler:zxy)");
      }
    } else {
      const auto* found = std::find(std::begin(kNames), std::end(kNames), item);
      if (found == std::end(kNames) || item == "euler:ORDER") {
        std::vector<std::string> candidates(std::begin(kNames), std::end(kNames));
        throw std::invalid_argument("unknown quantity \"" + item + "\"" + suggestion_suffix(item, candidates) +
                                    "; the quantities are " + [] {
                                      std::string all;
                                      for (const auto name : kNames) all += (all.empty() ? "" : ", ") + std::string(name);
                                      return all;
                                    }());
      }
      spec.kind = static_cast<Quantity>(found - std::begin(kNames));
    }
    if (std::find(seen.begin(), seen.end(), item) != seen.end()) {
      throw std::invalid_argument("quantity \"" + item + "\" is listed twice");
    }
    seen.push_back(item);
    out.push_back(spec);
    if (comma == list.size()) break;
  }
  return out;
}

std::vector<std::string> quantity_columns(const QuantitySpec& quantity) {
  switch (quantity.kind) {
    case Quantity::Matrices:
      return {"m00", "m01", "m02", "m03", "m10", "m11", "m12", "m13", "m20", "m21", "m22", "m23", "m30", "m31", "m32", "m33"};
    case Quantity::Positions: return {"x", "y", "z"};
    case Quantity::Quaternions: return {"qx", "qy", "qz", "qw"};
    case Quantity::Euler: {
      std::vector<std::string> columns;
      for (const char c : quantity.euler_order) columns.push_back(std::string("r") + c);
      return columns;
    }
    case Quantity::Velocity: return {"vx", "vy", "vz"};
    case Quantity::Acceleration: return {"ax", "ay", "az"};
    case Quantity::AngularVelocity: return {"wx", "wy", "wz"};
    case Quantity::AngularAcceleration: return {"alphax", "alphay", "alphaz"};
    case Quantity::Speed: return {"speed"};
  }
  return {};
}

void check_savitzky_golay(const SavitzkyGolay& sg) {
  if (sg.window < 3 || sg.window % 2 == 0) {
    throw std::invalid_argument(option_ref("smooth") + ": the window is an odd number of frames, at least 3; got " +
                                std::to_string(sg.window));
  }
  if (sg.order >= sg.window) {
    throw std::invalid_argument(option_ref("smooth") + ": the order must be less than the window (" +
                                std::to_string(sg.window) + "); got " + std::to_string(sg.order));
  }
}

bool needs_derivatives(const KinematicsOptions& options) {
  return std::any_of(options.quantities.begin(), options.quantities.end(), [](const QuantitySpec& q) {
    return q.kind == Quantity::Velocity || q.kind == Quantity::Acceleration || q.kind == Quantity::AngularVelocity ||
           q.kind == Quantity::AngularAcceleration || q.kind == Quantity::Speed;
  });
}

KinematicsStream::KinematicsStream(std::vector<std::string> joint_names, std::vector<std::int32_t> parents,
                                   KinematicsOptions options)
    : names_(std::move(joint_names)), parents_(std::move(parents)), options_(std::move(options)) {
  derivatives_ = needs_derivatives(options_);
  if (options_.smooth) {
    check_savitzky_golay(*options_.smooth);
    savgol_ = savgol_weights(*options_.smooth);
  }
  // Acceleration at an end reads four frames, angular acceleration ω of the neighbours (each read
  // over its own three): three frames each side at most, and a smoothing window more.
  reach_ = derivatives_ ? 3 + (options_.smooth ? options_.smooth->window : 0) : 0;
}

void KinematicsStream::push(double time, std::span<const Affine> world) {
  const std::size_t frame = pushed_;
  if (derivatives_ && !samples_.empty() && !(time > samples_.back().time)) {
    throw KinematicsError(frame, "frame " + std::to_string(frame) + ": its time " + format_number(time) +
                                " s is not after the previous frame's (" + format_number(samples_.back().time) +
                                " s); derivatives need increasing times");
  }
  Sample sample;
  sample.time = time;
  sample.matrix.resize(names_.size());
  sample.p.resize(names_.size());
  sample.q.resize(names_.size());
  const Sample* previous = samples_.empty() ? nullptr : &samples_.back();
  for (std::size_t j = 0; j < names_.size(); ++j) {
    for (const double v : world[j].m) {
      if (!std::isfinite(v)) {
        throw KinematicsError(frame, "frame " + std::to_string(frame) + ", joint \"" + names_[j] +
                                    "\": its matrix is not finite (a NaN or an infinity)");
      }
    }
    const std::int32_t parent = parents_[j];
    const Affine m = options_.frame == ReferenceFrame::Parent && parent >= 0
                         ? relative_to(world[static_cast<std::size_t>(parent)], world[j])
                         : world[j];
    sample.matrix[j] = m;
    sample.p[j] = {m(0, 3), m(1, 3), m(2, 3)};
    // The sign follows the previous frame; the first frame has w ≥ 0.
    sample.q[j] = continuous(quaternion_of(m), previous == nullptr ? Quat{0, 0, 0, 1} : previous->q[j]);
  }
  samples_.push_back(std::move(sample));
  ++pushed_;
}

void KinematicsStream::finish() {
  finished_ = true;
  if (options_.smooth && derivatives_ && pushed_ < options_.smooth->window) {
    throw std::invalid_argument(option_ref("smooth") + ": the Savitzky-Golay window (" + std::to_string(options_.smooth->window) +
                                " frames) is longer than the clip (" + std::to_string(pushed_) + " frames)");
  }
}

std::size_t KinematicsStream::count() const { return finished_ ? pushed_ : SIZE_MAX; }

KinematicsStream::Sample& KinematicsStream::at(std::size_t frame) { return samples_[frame - first_]; }

KinematicsStream::Sample& KinematicsStream::smoothed(std::size_t frame) {
  Sample& sample = at(frame);
  if (sample.smoothed || !options_.smooth || !derivatives_) return sample;
  sample.smoothed = true;
  // The window centred on the frame, or the first or last window of the clip near its ends.
  const std::size_t window = options_.smooth->window;
  const std::size_t half = window / 2;
  std::size_t start = frame >= half ? frame - half : 0;
  start = std::min(start, count() - window);
  const std::vector<double>& w = savgol_[frame - start];
  sample.sp.assign(names_.size(), {0, 0, 0});
  sample.sq.assign(names_.size(), {0, 0, 0, 0});
  for (std::size_t k = 0; k < window; ++k) {
    const Sample& other = at(start + k);
    for (std::size_t j = 0; j < names_.size(); ++j) {
      // Quaternions in the hemisphere of this frame's, so that the fit does not average q and −q.
      const Quat q = continuous(other.q[j], sample.q[j]);
      for (int c = 0; c < 3; ++c) sample.sp[j][static_cast<std::size_t>(c)] += w[k] * other.p[j][static_cast<std::size_t>(c)];
      for (int c = 0; c < 4; ++c) sample.sq[j][static_cast<std::size_t>(c)] += w[k] * q[static_cast<std::size_t>(c)];
    }
  }
  for (Quat& q : sample.sq) {
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& c : q) c /= n;
  }
  return sample;
}

std::vector<std::size_t> KinematicsStream::stencil(std::size_t frame, int order) const {
  const std::size_t n = count();
  const std::size_t points = order == 1 ? 3 : 4;
  if (n == 1 || (order == 2 && n == 2)) return {};
  if (n == 2) return {0, 1};
  if (n == 3) return {0, 1, 2};
  if (frame == 0) return order == 1 ? std::vector<std::size_t>{0, 1, 2} : std::vector<std::size_t>{0, 1, 2, 3};
  if (frame + 1 == n) {
    std::vector<std::size_t> s;
    for (std::size_t k = n - points; k < n; ++k) s.push_back(k);
    return s;
  }
  return {frame - 1, frame, frame + 1};
}

KinematicsStream::Sample& KinematicsStream::with_omega(std::size_t frame) {
  Sample& sample = smoothed(frame);
  if (sample.has_omega) return sample;
  sample.has_omega = true;
  sample.omega.assign(names_.size(), {0, 0, 0});
  const std::vector<std::size_t> s = stencil(frame, 1);
  if (s.empty()) return sample;
  std::vector<double> times;
  for (const std::size_t k : s) times.push_back(at(k).time);
  const std::vector<double> w = difference_weights(times, sample.time, 1);
  const bool body = options_.frame == ReferenceFrame::Local;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == frame) continue;  // its rotation vector relative to itself is 0
    const Sample& other = smoothed(s[i]);
    for (std::size_t j = 0; j < names_.size(); ++j) {
      const Quat& here = sample.fitted_q()[j];
      const Quat& there = other.fitted_q()[j];
      const Quat relative = body ? multiply(conjugate(here), there) : multiply(there, conjugate(here));
      const Vec3 r = log_map(relative);
      for (std::size_t c = 0; c < 3; ++c) sample.omega[j][c] += w[i] * r[c];
    }
  }
  return sample;
}

void KinematicsStream::angular(std::size_t frame, std::vector<JointKinematics>& joints) {
  const Sample& sample = with_omega(frame);
  for (std::size_t j = 0; j < names_.size(); ++j) joints[j].angular_velocity = sample.omega[j];
  const std::vector<std::size_t> s = stencil(frame, 1);
  if (s.size() < 3) return;  // ω of two frames is one value: no change to difference
  std::vector<double> times;
  for (const std::size_t k : s) times.push_back(at(k).time);
  const std::vector<double> w = difference_weights(times, sample.time, 1);
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k] == frame) continue;
    const Sample& other = with_omega(s[k]);
    for (std::size_t j = 0; j < names_.size(); ++j) {
      for (std::size_t c = 0; c < 3; ++c) {
        joints[j].angular_acceleration[c] += w[k] * (other.omega[j][c] - sample.omega[j][c]);
      }
    }
  }
}

bool KinematicsStream::pop(std::size_t& frame, double& time, std::vector<JointKinematics>& joints) {
  const std::size_t i = next_out_;
  if (i >= pushed_ || (!finished_ && i + reach_ >= pushed_)) return false;
  Sample& sample = derivatives_ ? with_omega(i) : at(i);
  frame = i;
  time = sample.time;
  joints.resize(names_.size());
  for (std::size_t j = 0; j < names_.size(); ++j) {
    JointKinematics& out = joints[j];
    out.matrix = sample.matrix[j];
    out.position = sample.p[j];
    out.quaternion = sample.q[j];
    out.velocity = out.acceleration = out.angular_velocity = out.angular_acceleration = {0, 0, 0};
  }
  if (derivatives_) {
    const bool local = options_.frame == ReferenceFrame::Local;
    for (int order = 1; order <= 2; ++order) {
      const std::vector<std::size_t> s = stencil(i, order);
      if (s.empty()) continue;
      std::vector<double> times;
      for (const std::size_t k : s) times.push_back(at(k).time);
      const std::vector<double> w = difference_weights(times, sample.time, order);
      // Σ w_k (p_k − p_i), equal to Σ w_k p_k since the weights of a derivative sum to 0, and exactly 0
      // where the joint does not move.
      for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k] == i) continue;
        const Sample& other = smoothed(s[k]);
        for (std::size_t j = 0; j < names_.size(); ++j) {
          Vec3& target = order == 1 ? joints[j].velocity : joints[j].acceleration;
          for (std::size_t c = 0; c < 3; ++c) target[c] += w[k] * (other.fitted_p()[j][c] - sample.fitted_p()[j][c]);
        }
      }
    }
    angular(i, joints);
    if (local) {
      // Linear quantities in the joint's own axes: Rᵀ·v with R the frame's rotation.
      for (std::size_t j = 0; j < names_.size(); ++j) {
        const Affine r = trs_matrix({{0, 0, 0}, sample.fitted_q()[j], {1, 1, 1}});
        for (Vec3* v : {&joints[j].velocity, &joints[j].acceleration}) {
          const Vec3 world_v = *v;
          for (int c = 0; c < 3; ++c) {
            (*v)[static_cast<std::size_t>(c)] = r(0, c) * world_v[0] + r(1, c) * world_v[1] + r(2, c) * world_v[2];
          }
        }
      }
    }
  }
  ++next_out_;
  // Frames no later frame reads any more.
  while (!samples_.empty() && first_ + reach_ + 1 < next_out_) {
    samples_.pop_front();
    ++first_;
  }
  return true;
}

}  // namespace posec
