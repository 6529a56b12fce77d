// `diff`: inputs evaluated to world matrices, compared by joint name and frame, worst offenders kept.
#include "posec/pipeline/diff.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "model/trs.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

namespace {

struct Parts {
  double position[3];
  double rotation[9];  // columns normalised
  double scale[3];
};

Parts parts(const Affine& m) {
  Parts p{};
  for (int r = 0; r < 3; ++r) p.position[r] = m(r, 3);
  for (int c = 0; c < 3; ++c) {
    const double n = std::sqrt(m(0, c) * m(0, c) + m(1, c) * m(1, c) + m(2, c) * m(2, c));
    p.scale[c] = n;
    for (int r = 0; r < 3; ++r) p.rotation[r * 3 + c] = n > 0 ? m(r, c) / n : 0.0;
  }
  return p;
}

double height_of(const WorldSeries& s) {
  if (s.frames == 0 || s.joints.empty()) return 0.0;
  double lo[3] = {1e300, 1e300, 1e300};
  double hi[3] = {-1e300, -1e300, -1e300};
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    for (int r = 0; r < 3; ++r) {
      lo[r] = std::min(lo[r], s.world[j](r, 3));
      hi[r] = std::max(hi[r], s.world[j](r, 3));
    }
  }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

// Frame f of the joints both sides have, positions only; circled: the joints whose position
// differs there beyond the tolerance, or that a worst entry names at that frame.
OverlaidFrame overlaid_frame(const WorldSeries& a, const WorldSeries& b,
                             const std::vector<std::pair<std::size_t, std::size_t>>& pairs, double to_a, std::size_t f,
                             const DiffReport& report) {
  OverlaidFrame out;
  out.frame = f;
  out.time = f < a.times.size() ? a.times[f] : 0.0;
  std::vector<std::int32_t> pair_of_a(a.joints.size(), -1), pair_of_b(b.joints.size(), -1);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    pair_of_a[pairs[p].first] = static_cast<std::int32_t>(p);
    pair_of_b[pairs[p].second] = static_cast<std::int32_t>(p);
  }
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto [ja, jb] = pairs[p];
    out.joints.push_back(a.joints[ja]);
    std::int32_t parent = -1;
    if (!a.parents.empty() && a.parents[ja] >= 0) {
      parent = pair_of_a[static_cast<std::size_t>(a.parents[ja])];
    } else if (a.parents.empty() && !b.parents.empty() && b.parents[jb] >= 0) {
      parent = pair_of_b[static_cast<std::size_t>(b.parents[jb])];
    }
    out.parents.push_back(parent);
    out.a.push_back(origin(a.world[f * a.joints.size() + ja]));
    out.b.push_back(origin(b.world[f * b.joints.size() + jb]) * to_a);
    bool circled = glm::length(out.a.back() - out.b.back()) > report.pos_tol;
    for (const DiffEntry& e : report.worst) circled = circled || (e.frame == f && e.joint == a.joints[ja]);
    out.circled.push_back(circled ? 1 : 0);
  }
  return out;
}

}  // namespace

namespace {

std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// The unit quaternion (x, y, z, w), w ≥ 0, of a rotation given as its normalised columns.
std::vector<double> quaternion_of(const double rotation[9]) {
  const Quat q = quaternion_from_rotation(rotation);
  const double sign = q[3] < 0 ? -1.0 : 1.0;
  return {sign * q[0], sign * q[1], sign * q[2], sign * q[3]};
}

}  // namespace

double time_tolerance(const WorldSeries& a, const WorldSeries& b, const DiffOptions& options) {
  if (options.time_tol) return *options.time_tol;
  for (const WorldSeries* s : {&a, &b}) {
    if (s->frames > 1) return 1e-3 * (s->times.back() - s->times.front()) / static_cast<double>(s->frames - 1);
  }
  return 1e-3;
}

double allowed_time_difference(double tolerance, bool float32, double ta, double tb) {
  return tolerance + (float32 ? std::ldexp(std::max({std::abs(ta), std::abs(tb), 1e-30}), -23) : 0.0);
}

DiffReport diff_worlds(const WorldSeries& a, const WorldSeries& b, const DiffOptions& options) {
  DiffReport report;
  // B in A's length unit, when both are known.
  double to_a = 1.0;
  if (a.length_unit && b.length_unit) to_a = metres_per(*b.length_unit) / metres_per(*a.length_unit);
  report.pos_tol = options.pos_tol.value_or(1e-6 * std::max(height_of(a), 1e-300));
  report.rot_tol = options.rot_tol;
  report.scale_tol = options.scale_tol;
  report.float32 = a.float32 || b.float32;
  report.time_tol = time_tolerance(a, b, options);
  report.frames_a = a.frames;
  report.frames_b = b.frames;
  std::map<std::string, std::size_t, std::less<>> b_index;
  for (std::size_t j = 0; j < b.joints.size(); ++j) b_index.emplace(b.joints[j], j);
  std::map<std::string, std::size_t, std::less<>> a_index;
  for (std::size_t j = 0; j < a.joints.size(); ++j) a_index.emplace(a.joints[j], j);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    if (auto it = b_index.find(a.joints[j]); it != b_index.end()) {
      pairs.emplace_back(j, it->second);
    } else {
      report.only_in_a.push_back(a.joints[j]);
    }
  }
  for (const std::string& name : b.joints) {
    if (!a_index.contains(name)) report.only_in_b.push_back(name);
  }
  const std::size_t frames = std::min(a.frames, b.frames);
  report.rotations_compared = !a.positions_only && !b.positions_only;
  report.frames_compared = frames;
  report.joints_compared = pairs.size();

  // The worst frame per (joint, quantity); times are per frame, under the joint "".
  enum Quantity { kPosition, kRotation, kScale, kTime };
  static const char* const kNames[] = {"position", "rotation", "scale", "time"};
  std::map<std::pair<std::size_t, int>, DiffEntry> worst;
  std::vector<bool> frame_differs(frames, false);
  std::vector<bool> joint_differs(pairs.size(), false);
  report.frame_position_difference.assign(frames, 0.0);
  if (frames > 1) report.seconds_per_frame = (a.times[frames - 1] - a.times[0]) / static_cast<double>(frames - 1);
  if (a.length_unit) report.length_unit = std::string(to_string(*a.length_unit));
  auto consider = [&](std::size_t p, std::size_t f, Quantity quantity, double difference, double tolerance,
                      const auto& values_a, const auto& values_b) {
    if (difference <= tolerance) return;
    frame_differs[f] = true;
    if (quantity != kTime) joint_differs[p] = true;
    const double excess = tolerance > 0 ? difference / tolerance : INFINITY;
    const auto key = std::make_pair(quantity == kTime ? pairs.size() : p, static_cast<int>(quantity));
    auto it = worst.find(key);
    if (it == worst.end() || excess > it->second.excess) {
      worst[key] = DiffEntry{quantity == kTime ? std::string() : a.joints[pairs[p].first], f, kNames[quantity],
                             values_a(), values_b(), difference, excess};
    }
  };
  for (std::size_t f = 0; f < frames; ++f) {
    const double ta = a.times[f];
    const double tb = b.times[f];
    const double dt = std::abs(ta - tb);
    report.max_time = std::max(report.max_time, dt);
    const double time_tol = allowed_time_difference(report.time_tol, report.float32, ta, tb);
    if (dt > time_tol) ++report.times_differing;
    consider(0, f, kTime, dt, time_tol, [&] { return std::vector<double>{ta}; }, [&] { return std::vector<double>{tb}; });
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const Parts pa = parts(a.world[f * a.joints.size() + pairs[p].first]);
      Parts pb = parts(b.world[f * b.joints.size() + pairs[p].second]);
      for (double& x : pb.position) x *= to_a;
      const double dp = std::sqrt((pa.position[0] - pb.position[0]) * (pa.position[0] - pb.position[0]) +
                                  (pa.position[1] - pb.position[1]) * (pa.position[1] - pb.position[1]) +
                                  (pa.position[2] - pb.position[2]) * (pa.position[2] - pb.position[2]));
      report.max_position = std::max(report.max_position, dp);
      report.frame_position_difference[f] = std::max(report.frame_position_difference[f], dp);
      // float32 keys: a point within 4 float32 steps of its distance from the origin passes too.
      const double float32_floor =
          report.float32 ? 4 * std::ldexp(std::hypot(pa.position[0], pa.position[1], pa.position[2]), -24) : 0.0;
      consider(p, f, kPosition, dp, std::max(report.pos_tol, float32_floor),
               [&] { return std::vector<double>(pa.position, pa.position + 3); },
               [&] { return std::vector<double>(pb.position, pb.position + 3); });
      if (!report.rotations_compared) continue;
      // ‖Ra − Rb‖_F = 2√2 · sin(θ/2): accurate for small angles, unlike acos of the trace.
      double f2 = 0.0;
      for (int k = 0; k < 9; ++k) f2 += (pa.rotation[k] - pb.rotation[k]) * (pa.rotation[k] - pb.rotation[k]);
      const double angle = 2.0 * std::asin(std::min(1.0, std::sqrt(f2) / (2.0 * std::sqrt(2.0)))) * 180.0 / std::numbers::pi;
      report.max_rotation = std::max(report.max_rotation, angle);
      consider(p, f, kRotation, angle, report.rot_tol, [&] { return quaternion_of(pa.rotation); },
               [&] { return quaternion_of(pb.rotation); });
      double ds = 0.0;
      for (int k = 0; k < 3; ++k) ds = std::max(ds, std::abs(pa.scale[k] - pb.scale[k]) / std::max(std::abs(pa.scale[k]), 1e-300));
      report.max_scale = std::max(report.max_scale, ds);
      consider(p, f, kScale, ds, report.scale_tol, [&] { return std::vector<double>(pa.scale, pa.scale + 3); },
               [&] { return std::vector<double>(pb.scale, pb.scale + 3); });
    }
  }
  for (auto& [key, entry] : worst) report.worst.push_back(std::move(entry));
  std::stable_sort(report.worst.begin(), report.worst.end(),
                   [](const DiffEntry& x, const DiffEntry& y) { return x.excess > y.excess; });
  if (!report.worst.empty() || frames > 0) {
    const auto& d = report.frame_position_difference;
    const std::size_t f = !report.worst.empty() ? report.worst.front().frame
                                                : static_cast<std::size_t>(std::max_element(d.begin(), d.end()) - d.begin());
    report.worst_frame = overlaid_frame(a, b, pairs, to_a, f, report);
  }
  if (report.worst.size() > options.max_report) report.worst.resize(options.max_report);
  report.frames_differing = static_cast<std::size_t>(std::count(frame_differs.begin(), frame_differs.end(), true));
  report.joints_differing = static_cast<std::size_t>(std::count(joint_differs.begin(), joint_differs.end(), true));
  report.same = report.frames_differing == 0 && report.only_in_a.empty() && report.only_in_b.empty() &&
                a.frames == b.frames;
  return report;
}

std::string DiffReport::summary() const {
  const std::string rotation = rotations_compared ? format_number(max_rotation, 3) + "°" : std::string("not compared");
  const std::string scale = rotations_compared ? format_number(max_scale, 3) : std::string("not compared");
  if (same) {
    return "same: " + plural(frames_compared, "frame") + ", " + plural(joints_compared, "joint") +
           " (max differences: position " + format_number(max_position, 3) + ", rotation " + rotation + ", scale " +
           scale + ", time " + format_number(max_time, 3) + " s)";
  }
  std::string text = "different: " + std::to_string(frames_differing) + " of " + plural(frames_compared, "frame") +
                     " and " + std::to_string(joints_differing) + " of " + plural(joints_compared, "joint") + " differ";
  if (times_differing > 0) text += "; frame times differ in " + plural(times_differing, "frame");
  if (frames_a != frames_b) text += "; A has " + plural(frames_a, "frame") + ", B " + std::to_string(frames_b);
  if (!only_in_a.empty()) text += "; " + plural(only_in_a.size(), "joint") + " only in A";
  if (!only_in_b.empty()) text += "; " + plural(only_in_b.size(), "joint") + " only in B";
  if (!ended_early.empty()) text += "; " + ended_early;
  return text;
}

namespace {
std::string values_text(const std::vector<double>& v) {
  std::string text = v.size() == 1 ? "" : "(";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) text += ", ";
    append_number(text, v[i], 9);
  }
  return text + (v.size() == 1 ? "" : ")");
}
}  // namespace

std::string DiffReport::text() const {
  std::string out = summary() + "\n";
  for (const std::string& note : notes) out += "  note: " + note + "\n";
  if (!ended_early.empty()) out += "  note: " + ended_early + "\n";
  for (const std::string& j : only_in_a) out += "  only in A: " + j + "\n";
  for (const std::string& j : only_in_b) out += "  only in B: " + j + "\n";
  for (const DiffEntry& e : worst) {
    const char* unit = e.quantity == "rotation" ? "°" : e.quantity == "time" ? " s" : "";
    out += "  " + (e.joint.empty() ? std::string() : e.joint + "  ") + "frame " + std::to_string(e.frame) + "  " +
           e.quantity + "  A " + values_text(e.a) + "  B " + values_text(e.b) + "  difference " +
           format_number(e.difference, 6) + unit + "\n";
  }
  return out;
}

std::string DiffReport::json() const {
  nlohmann::ordered_json doc;
  doc["same"] = same;
  doc["summary"] = summary();
  doc["frames"] = {{"a", frames_a}, {"b", frames_b}, {"compared", frames_compared}, {"differing", frames_differing},
                   {"times_differing", times_differing}};
  doc["joints"] = {{"compared", joints_compared}, {"differing", joints_differing}, {"only_in_a", only_in_a}, {"only_in_b", only_in_b}};
  nlohmann::ordered_json tolerances = {{"position", pos_tol}};
  if (float32) tolerances["position_float32_steps"] = 4;
  tolerances["rotation_degrees"] = rot_tol;
  tolerances["scale_relative"] = scale_tol;
  tolerances["time_seconds"] = time_tol;
  if (float32) tolerances["time_float32_steps"] = 1;
  doc["tolerances"] = std::move(tolerances);
  doc["rotations_compared"] = rotations_compared;
  nlohmann::ordered_json max = {{"position", max_position}};
  max["rotation_degrees"] = rotations_compared ? nlohmann::ordered_json(max_rotation) : nlohmann::ordered_json(nullptr);
  max["scale_relative"] = rotations_compared ? nlohmann::ordered_json(max_scale) : nlohmann::ordered_json(nullptr);
  max["time_seconds"] = max_time;
  doc["max"] = std::move(max);
  doc["notes"] = notes;
  if (!ended_early.empty()) doc["notes"].push_back(ended_early);
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const DiffEntry& e : worst) {
    nlohmann::ordered_json entry = {{"joint", e.joint}, {"frame", e.frame}, {"quantity", e.quantity}};
    entry["a"] = e.a;
    entry["b"] = e.b;
    entry["difference"] = e.difference;
    entries.push_back(std::move(entry));
  }
  doc["worst"] = std::move(entries);
  return doc.dump(2) + "\n";
}

}  // namespace posec
