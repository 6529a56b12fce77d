// Resampling: each new frame from the two source frames around its time, rotations by slerp.
#include "posec/model/resample.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "model/euler.hpp"
#include "model/trs.hpp"

namespace posec {

namespace {

// Three rotations about distinct coordinate axes, one after another in a joint's channels, each
// driven by its own DoF: an Euler rotation, interpolated as one.
struct EulerRotation {
  std::array<std::uint32_t, 3> dofs{};
  std::array<double, 3> coefficients{};  // radians per unit of each DoF
  std::string order;                     // the axes in multiplication order
};

struct Plan {
  std::vector<std::uint32_t> quaternions;  // the first DoF of each
  std::vector<EulerRotation> eulers;
  std::vector<std::uint32_t> linear;       // every other DoF
};

Plan plan_rotations(const Skeleton& skeleton) {
  Plan plan;
  std::vector<bool> taken(skeleton.dof_count(), false);
  for (const std::uint32_t q : skeleton.quaternion_dofs()) {
    plan.quaternions.push_back(q);
    for (std::uint32_t k = 0; k < 4; ++k) taken[q + k] = true;
  }
  for (const Joint& joint : skeleton.joints()) {
    const auto is_axis_rotation = [&](std::uint32_t c) {
      const Channel& ch = skeleton.channels()[joint.first_channel + c];
      return ch.op == ChannelOp::Rotate && ch.axis.index >= 0 && ch.dof >= 0 && ch.coefficient != 0.0 &&
             !taken[static_cast<std::size_t>(ch.dof)];
    };
    for (std::uint32_t c = 0; c + 3 <= joint.channel_count; ++c) {
      if (!is_axis_rotation(c) || !is_axis_rotation(c + 1) || !is_axis_rotation(c + 2)) continue;
      EulerRotation euler;
      for (std::uint32_t k = 0; k < 3; ++k) {
        const Channel& ch = skeleton.channels()[joint.first_channel + c + k];
        euler.dofs[k] = static_cast<std::uint32_t>(ch.dof);
        euler.coefficients[k] = ch.coefficient;
        euler.order += static_cast<char>('x' + ch.axis.index);
      }
      const bool distinct = euler.order[0] != euler.order[1] && euler.order[1] != euler.order[2] &&
                            euler.order[0] != euler.order[2] && euler.dofs[0] != euler.dofs[1] &&
                            euler.dofs[1] != euler.dofs[2] && euler.dofs[0] != euler.dofs[2];
      if (!distinct) continue;
      for (const std::uint32_t d : euler.dofs) taken[d] = true;
      plan.eulers.push_back(std::move(euler));
      c += 2;
    }
  }
  for (std::uint32_t d = 0; d < skeleton.dof_count(); ++d) {
    if (!taken[d]) plan.linear.push_back(d);
  }
  return plan;
}

Quat axis_rotation(int axis, double angle) {
  Quat q{0.0, 0.0, 0.0, std::cos(angle / 2)};
  q[static_cast<std::size_t>(axis)] = std::sin(angle / 2);
  return q;
}

Quat euler_quaternion(const EulerRotation& euler, const double* phi) {
  Quat q{0.0, 0.0, 0.0, 1.0};
  for (int k = 0; k < 3; ++k) {
    q = multiply(q, axis_rotation(euler.order[static_cast<std::size_t>(k)] - 'x',
                                  euler.coefficients[static_cast<std::size_t>(k)] * phi[euler.dofs[static_cast<std::size_t>(k)]]));
  }
  return q;
}

// The Euler angles of the slerped rotation, in DoF units, nearest the linear blend of the two
// frames' angles: of the two triples every rotation has, the one closer to it, each angle in the
// turn closest to it. When only one angle moves, the two frames differ by a turn about one fixed
// axis, along which slerp is the linear blend: that is taken as it is, free of rounding.
void interpolate_euler(const EulerRotation& euler, const double* a, const double* b, double s, double* out) {
  int moving = 0;
  for (const std::uint32_t d : euler.dofs) moving += a[d] != b[d] ? 1 : 0;
  if (moving <= 1) {
    for (const std::uint32_t d : euler.dofs) out[d] = a[d] + s * (b[d] - a[d]);
    return;
  }
  const Quat q = slerp(euler_quaternion(euler, a), euler_quaternion(euler, b), s);
  const std::array<double, 3> e = euler_from_matrix(trs_matrix({{0, 0, 0}, q, {1, 1, 1}}), euler.order);
  const double pi = std::numbers::pi;
  const std::array<std::array<double, 3>, 2> candidates = {e, std::array<double, 3>{e[0] + pi, pi - e[1], e[2] + pi}};
  std::array<double, 3> blend{};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::uint32_t d = euler.dofs[k];
    blend[k] = euler.coefficients[k] * (a[d] + s * (b[d] - a[d]));
  }
  double best = INFINITY;
  for (const auto& candidate : candidates) {
    std::array<double, 3> angles{};
    double distance = 0.0;
    for (std::size_t k = 0; k < 3; ++k) {
      angles[k] = nearest_turn(candidate[k], blend[k]);
      distance += std::abs(angles[k] - blend[k]);
    }
    if (distance < best) {
      best = distance;
      for (std::size_t k = 0; k < 3; ++k) out[euler.dofs[k]] = angles[k] / euler.coefficients[k];
    }
  }
}

// The clip at positions in its own frames (7.5: halfway from frame 7 to 8).
Clip resample_at(const Skeleton& skeleton, const Clip& clip, std::span<const double> positions, FrameRate rate) {
  const Plan plan = plan_rotations(skeleton);
  const std::size_t n = clip.dof_count;
  const std::size_t frames = clip.frame_count();
  Clip out;
  out.name = clip.name;
  out.rate = rate;
  out.dof_count = n;
  out.values.reserve(positions.size() * n);
  for (const double position : positions) {
    // On a frame (to a millionth of one), that frame.
    const double at = frames > 0 ? std::clamp(position, 0.0, static_cast<double>(frames - 1)) : 0.0;
    const double nearest = std::round(at);
    if (frames < 2 || std::abs(at - nearest) <= 1e-6) {
      (void)out.append_frame(clip.frame(static_cast<std::size_t>(nearest)));
      continue;
    }
    const auto k = static_cast<std::size_t>(std::floor(at));
    const double s = at - static_cast<double>(k);
    const double* a = clip.frame(k).data();
    const double* b = clip.frame(k + 1).data();
    std::span<double> phi = out.append_frame(clip.frame(k));
    for (const std::uint32_t d : plan.linear) phi[d] = a[d] + s * (b[d] - a[d]);
    for (const std::uint32_t q : plan.quaternions) {
      const Quat r = slerp({a[q], a[q + 1], a[q + 2], a[q + 3]}, {b[q], b[q + 1], b[q + 2], b[q + 3]}, s);
      std::copy(r.begin(), r.end(), phi.begin() + q);
    }
    for (const EulerRotation& euler : plan.eulers) interpolate_euler(euler, a, b, s, phi.data());
  }
  return out;
}

}  // namespace

Clip resample_clip(const Skeleton& skeleton, const Clip& clip, std::span<const double> times, FrameRate rate) {
  std::vector<double> positions(times.begin(), times.end());
  const double fps = clip.rate.fps();
  for (double& p : positions) p *= fps;
  return resample_at(skeleton, clip, positions, rate);
}

Clip resample_clip(const Skeleton& skeleton, const Clip& clip, FrameRate rate) {
  const double duration = clip.frame_count() > 0 ? clip.rate.time(clip.frame_count() - 1) : 0.0;
  const auto count = static_cast<std::size_t>(std::floor(duration * rate.fps() + kOnTheGrid)) + 1;
  const double ratio = clip.rate.fps() / rate.fps();
  std::vector<double> positions(count);
  for (std::size_t k = 0; k < count; ++k) positions[k] = static_cast<double>(k) * ratio;
  return resample_at(skeleton, clip, positions, rate);
}

}  // namespace posec
