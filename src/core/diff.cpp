// `diff`: inputs evaluated to world matrices, compared by joint name and frame, worst offenders kept.
#include "posec/diff.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "posec/input.hpp"
#include "posec/number_format.hpp"

namespace posec {

namespace {

// A .csv file is a world CSV (whose reader then says what is wrong with it); standard input is one
// when it starts like one.
bool is_world_csv(const std::string& path, std::string_view text) {
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0) return true;
  return text.starts_with("frame,time,joint,");
}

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

std::string vec_text(const double* v, int n) {
  std::string text = "(";
  for (int i = 0; i < n; ++i) {
    if (i > 0) text += ", ";
    append_number(text, v[i], 9);
  }
  return text + ")";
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

}  // namespace

WorldSeries load_world_series(const std::string& path, const std::string& pose_path, const ReadOptions& options,
                              std::optional<LengthUnit> unit) {
  // The first bytes tell a world CSV from a skeleton; the input is opened once, so standard input
  // works for either.
  InputStream input(path);
  std::string head;
  (void)input.read_more(head, kSniffBytes);
  if (is_world_csv(path, head)) {
    if (!pose_path.empty()) throw InputError(in_file(pose_path, "a world CSV takes no pose file"));
    input.read_rest(head);
    WorldSeries series = read_world_csv(head, input.display_name());
    series.length_unit = unit;
    return series;
  }
  const bool bvh = detect_input_format(path, head) == InputFormat::Bvh;
  const Scene scene = load_scene(input, std::move(head),
                                 pose_path.empty() ? std::vector<std::string>{} : std::vector<std::string>{pose_path},
                                 options);
  if (unit && *unit != scene.skeleton.length_unit && !bvh) {
    throw InputError(in_file(input.display_name(), "its lengths are in " + std::string(to_string(scene.skeleton.length_unit)) +
                                                       ", as the file says; a unit given for it must agree"));
  }
  WorldSeries series;
  const Clip& clip = scene.clips.front();
  for (const Joint& joint : scene.skeleton.joints) series.joints.push_back(joint.name);
  series.frames = clip.frame_count();
  for (std::size_t f = 0; f < series.frames; ++f) series.times.push_back(clip.rate.time(f));
  series.length_unit = scene.skeleton.length_unit;
  series.world.resize(series.frames * series.joints.size());
  evaluate_clip(scene.skeleton, clip, 0, series.frames, series.world);
  return series;
}

DiffReport diff_worlds(const WorldSeries& a, const WorldSeries& b_in, const DiffOptions& options) {
  DiffReport report;
  // B in A's length unit, when both are known.
  double to_a = 1.0;
  if (a.length_unit && b_in.length_unit) to_a = metres_per(*b_in.length_unit) / metres_per(*a.length_unit);
  const WorldSeries& b = b_in;
  report.pos_tol = options.pos_tol.value_or(1e-6 * std::max(height_of(a), 1e-300));
  const double rot_tol = options.rot_tol;
  const double scale_tol = options.scale_tol;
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
  const bool compare_rotation = !a.positions_only && !b.positions_only;
  report.frames_compared = frames;
  report.joints_compared = pairs.size();

  // The worst frame per (joint, quantity).
  std::map<std::pair<std::size_t, int>, DiffEntry> worst;
  std::vector<bool> frame_differs(frames, false);
  std::vector<bool> joint_differs(pairs.size(), false);
  auto consider = [&](std::size_t p, std::size_t f, int quantity, double difference, double tolerance,
                      std::string va, std::string vb) {
    if (difference <= tolerance) return;
    frame_differs[f] = true;
    joint_differs[p] = true;
    const double excess = tolerance > 0 ? difference / tolerance : INFINITY;
    auto key = std::make_pair(p, quantity);
    auto it = worst.find(key);
    if (it == worst.end() || excess > it->second.excess) {
      static const char* names[] = {"position", "rotation", "scale"};
      worst[key] = DiffEntry{a.joints[pairs[p].first], f, names[quantity], std::move(va), std::move(vb), difference, excess};
    }
  };
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const Parts pa = parts(a.world[f * a.joints.size() + pairs[p].first]);
      Parts pb = parts(b.world[f * b.joints.size() + pairs[p].second]);
      for (double& x : pb.position) x *= to_a;
      const double dp = std::sqrt((pa.position[0] - pb.position[0]) * (pa.position[0] - pb.position[0]) +
                                  (pa.position[1] - pb.position[1]) * (pa.position[1] - pb.position[1]) +
                                  (pa.position[2] - pb.position[2]) * (pa.position[2] - pb.position[2]));
      report.max_position = std::max(report.max_position, dp);
      consider(p, f, 0, dp, report.pos_tol, [&] { return vec_text(pa.position, 3); }(), vec_text(pb.position, 3));
      if (!compare_rotation) continue;
      // ‖Ra − Rb‖_F = 2√2 · sin(θ/2): accurate for small angles, unlike acos of the trace.
      double f2 = 0.0;
      for (int k = 0; k < 9; ++k) f2 += (pa.rotation[k] - pb.rotation[k]) * (pa.rotation[k] - pb.rotation[k]);
      const double angle = 2.0 * std::asin(std::min(1.0, std::sqrt(f2) / (2.0 * std::sqrt(2.0)))) * 180.0 / std::numbers::pi;
      report.max_rotation = std::max(report.max_rotation, angle);
      if (angle > rot_tol) consider(p, f, 1, angle, rot_tol, "", "");
      double ds = 0.0;
      for (int k = 0; k < 3; ++k) ds = std::max(ds, std::abs(pa.scale[k] - pb.scale[k]) / std::max(std::abs(pa.scale[k]), 1e-300));
      report.max_scale = std::max(report.max_scale, ds);
      if (ds > scale_tol) consider(p, f, 2, ds, scale_tol, vec_text(pa.scale, 3), vec_text(pb.scale, 3));
    }
  }
  for (auto& [key, entry] : worst) {
    if (entry.quantity == "rotation") {
      entry.a = "-";
      entry.b = "-";
    }
    report.worst.push_back(entry);
  }
  std::stable_sort(report.worst.begin(), report.worst.end(),
                   [](const DiffEntry& x, const DiffEntry& y) { return x.excess > y.excess; });
  if (report.worst.size() > options.max_report) report.worst.resize(options.max_report);
  report.frames_differing = static_cast<std::size_t>(std::count(frame_differs.begin(), frame_differs.end(), true));
  report.joints_differing = static_cast<std::size_t>(std::count(joint_differs.begin(), joint_differs.end(), true));
  report.same = report.frames_differing == 0 && report.only_in_a.empty() && report.only_in_b.empty() &&
                a.frames == b.frames;
  return report;
}

std::string DiffReport::summary() const {
  if (same) {
    return "same: " + std::to_string(frames_compared) + " frames, " + std::to_string(joints_compared) +
           " joints (max differences: position " + format_number(max_position, 3) + ", rotation " +
           format_number(max_rotation, 3) + "°, scale " + format_number(max_scale, 3) + ")";
  }
  std::string text = "different: " + std::to_string(frames_differing) + " of " + std::to_string(frames_compared) +
                     " frames and " + std::to_string(joints_differing) + " of " + std::to_string(joints_compared) +
                     " joints differ";
  if (frames_a != frames_b) text += "; A has " + std::to_string(frames_a) + " frames, B " + std::to_string(frames_b);
  if (!only_in_a.empty()) text += "; " + std::to_string(only_in_a.size()) + " joints only in A";
  if (!only_in_b.empty()) text += "; " + std::to_string(only_in_b.size()) + " joints only in B";
  return text;
}

std::string DiffReport::text() const {
  std::string out = summary() + "\n";
  for (const std::string& j : only_in_a) out += "  only in A: " + j + "\n";
  for (const std::string& j : only_in_b) out += "  only in B: " + j + "\n";
  for (const DiffEntry& e : worst) {
    out += "  " + e.joint + "  frame " + std::to_string(e.frame) + "  " + e.quantity + "  A " + e.a + "  B " + e.b +
           "  difference " + format_number(e.difference, 6) + (e.quantity == "rotation" ? "°" : "") + "\n";
  }
  return out;
}

std::string DiffReport::json() const {
  nlohmann::ordered_json doc;
  doc["same"] = same;
  doc["summary"] = summary();
  doc["frames"] = {{"a", frames_a}, {"b", frames_b}, {"compared", frames_compared}, {"differing", frames_differing}};
  doc["joints"] = {{"compared", joints_compared}, {"differing", joints_differing}, {"only_in_a", only_in_a}, {"only_in_b", only_in_b}};
  doc["tolerances"] = {{"position", pos_tol}};
  doc["max"] = {{"position", max_position}, {"rotation_degrees", max_rotation}, {"scale_relative", max_scale}};
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const DiffEntry& e : worst) {
    entries.push_back({{"joint", e.joint}, {"frame", e.frame}, {"quantity", e.quantity}, {"a", e.a}, {"b", e.b}, {"difference", e.difference}});
  }
  doc["worst"] = std::move(entries);
  return doc.dump(2) + "\n";
}

}  // namespace posec
