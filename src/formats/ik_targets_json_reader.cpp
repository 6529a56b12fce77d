// IK targets from posec JSON ("format": "posec-ik-targets", version 1).
#include <cmath>
#include <functional>

#include <glm/gtc/quaternion.hpp>

#include "formats/json_document.hpp"
#include "posec/formats/ik_targets.hpp"

namespace posec {

namespace {

using json::Json;

// A target that is the same in every frame (one array of numbers) or one per frame (an array of
// them, null for a frame without it).
struct Series {
  bool given = false;
  bool constant = false;
  std::vector<std::optional<std::vector<double>>> values;
};

Series read_series(const Json& effector, const std::string& pointer, std::string_view key, std::size_t width,
                   json::Problems& problems) {
  Series series;
  const auto it = effector.find(key);
  if (it == effector.end()) return series;
  series.given = true;
  const std::string at = json::child(pointer, key);
  if (!it->is_array() || it->empty()) {
    problems.add(at, "expected an array of " + std::to_string(width) + " numbers, or an array of them (one per frame, null for none)");
    return series;
  }
  if (!it->front().is_array() && !it->front().is_null()) {
    series.constant = true;
    if (auto v = problems.numbers(*it, at, width)) series.values.emplace_back(std::move(*v));
    return series;
  }
  for (std::size_t f = 0; f < it->size(); ++f) {
    const Json& value = (*it)[f];
    if (value.is_null()) {
      series.values.emplace_back(std::nullopt);
    } else if (auto v = problems.numbers(value, json::child(at, f), width)) {
      series.values.emplace_back(std::move(*v));
    } else {
      series.values.emplace_back(std::nullopt);
    }
  }
  return series;
}

// "weight" or "tolerance": {"position": p, "orientation": o}, each > 0.
void read_pair(const Json& effector, const std::string& pointer, std::string_view key, json::Problems& problems,
               const std::function<void(bool, double)>& set) {
  const auto it = effector.find(key);
  if (it == effector.end()) return;
  const std::string at = json::child(pointer, key);
  if (!problems.expect_object(*it, at)) return;
  problems.check_keys(*it, at, {"position", "orientation"});
  for (const bool orientation : {false, true}) {
    const char* part = orientation ? "orientation" : "position";
    if (const auto v = problems.number_at(*it, at, part, false)) {
      if (!(*v > 0.0)) {
        problems.add(json::child(at, part), std::string(key) + " must be > 0, got " + json::Json(*v).dump());
      } else {
        set(orientation, *v);
      }
    }
  }
}

std::optional<TwoBoneChain> read_two_bone(const Json& effector, const std::string& pointer, json::Problems& problems) {
  const auto it = effector.find("two_bone");
  if (it == effector.end()) return std::nullopt;
  const std::string at = json::child(pointer, "two_bone");
  if (!problems.expect_object(*it, at)) return std::nullopt;
  problems.check_keys(*it, at, {"root", "mid", "pole"});
  TwoBoneChain chain;
  chain.root = problems.string_at(*it, at, "root", true).value_or("");
  chain.mid = problems.string_at(*it, at, "mid", true).value_or("");
  if (const auto pole = it->find("pole"); pole == it->end()) {
    problems.add(at, "missing required key \"pole\"");
  } else if (auto v = problems.numbers(*pole, json::child(at, "pole"), 3)) {
    chain.pole = {(*v)[0], (*v)[1], (*v)[2]};
  }
  return chain;
}

// The frame count the series agree on (constant ones fit any), or a problem.
std::size_t frame_count(const std::vector<Series>& series, std::optional<std::size_t> given, json::Problems& problems) {
  std::optional<std::size_t> count = given;
  for (const Series& s : series) {
    if (!s.given || s.constant) continue;
    if (count && *count != s.values.size()) {
      problems.add("/effectors", "targets of " + std::to_string(s.values.size()) + " frames where others have " +
                                     std::to_string(*count) + ": every per-frame target array must have one entry per frame");
      return 0;
    }
    count = s.values.size();
  }
  return count.value_or(1);
}

}  // namespace

IkTargets read_ik_targets_json(std::string_view text, const std::string& source) {
  const Json document = json::parse_document(text, source);
  json::Problems problems(source);
  IkTargets targets;
  targets.source = source;
  if (!problems.expect_object(document, "")) problems.throw_if_any();
  problems.check_keys(document, "", {"format", "version", "fps", "frames", "effectors"});
  problems.check_header(document, "posec-ik-targets", 1);
  if (const auto fps = problems.number_at(document, "", "fps", false)) {
    if (*fps >= kMinFps && *fps <= kMaxFps) {
      targets.rate = FrameRate::per_second(*fps);
    } else {
      problems.add("/fps", "fps must be between 1e-06 and 1e+06");
    }
  }
  std::optional<std::size_t> frames;
  if (const auto it = document.find("frames"); it != document.end()) {
    if (!it->is_number_integer() || it->get<long long>() < 1) {
      problems.add("/frames", "expected a whole number ≥ 1");
    } else {
      frames = it->get<std::size_t>();
    }
  }
  const auto list = document.find("effectors");
  if (list == document.end() || !list->is_array() || list->empty()) {
    problems.add(list == document.end() ? "" : "/effectors", "expected \"effectors\": a non-empty array of effectors");
    problems.throw_if_any();
  }
  std::vector<Series> positions, orientations;
  for (std::size_t e = 0; e < list->size(); ++e) {
    const Json& item = (*list)[e];
    const std::string at = json::child("/effectors", e);
    if (!problems.expect_object(item, at)) continue;
    problems.check_keys(item, at, {"joint", "point", "position", "orientation", "weight", "tolerance", "two_bone"});
    IkTargetEffector effector;
    effector.where = at;
    effector.joint = problems.string_at(item, at, "joint", true).value_or("");
    if (const auto point = item.find("point"); point != item.end()) {
      if (auto v = problems.numbers(*point, json::child(at, "point"), 3)) effector.settings.point = {(*v)[0], (*v)[1], (*v)[2]};
    }
    positions.push_back(read_series(item, at, "position", 3, problems));
    orientations.push_back(read_series(item, at, "orientation", 4, problems));
    effector.settings.position = positions.back().given;
    effector.settings.orientation = orientations.back().given;
    if (!effector.settings.position && !effector.settings.orientation) {
      problems.add(at, "an effector needs a \"position\" or an \"orientation\" target");
    }
    read_pair(item, at, "weight", problems, [&](bool orientation, double v) {
      (orientation ? effector.settings.orientation_weight : effector.settings.position_weight) = v;
    });
    read_pair(item, at, "tolerance", problems, [&](bool orientation, double v) {
      (orientation ? effector.settings.orientation_tolerance : effector.settings.position_tolerance) = v;
    });
    effector.two_bone = read_two_bone(item, at, problems);
    if (effector.two_bone && !effector.settings.position) problems.add(json::child(at, "two_bone"), "a two-bone chain needs a \"position\" target");
    targets.effectors.push_back(std::move(effector));
  }
  problems.throw_if_any();
  std::vector<Series> all = positions;
  all.insert(all.end(), orientations.begin(), orientations.end());
  targets.frames = frame_count(all, frames, problems);
  problems.throw_if_any();
  const std::size_t n = targets.effectors.size();
  targets.goals.assign(targets.frames * n, IkGoal{});
  targets.lines.assign(targets.frames, 0);
  std::vector<std::uint8_t> any(targets.frames, 0);
  for (std::size_t e = 0; e < n; ++e) {
    for (std::size_t f = 0; f < targets.frames; ++f) {
      IkGoal& goal = targets.goals[f * n + e];
      goal.active = true;
      const Series& p = positions[e];
      const Series& o = orientations[e];
      const auto& pv = p.given ? p.values[p.constant ? 0 : f] : std::optional<std::vector<double>>{};
      const auto& ov = o.given ? o.values[o.constant ? 0 : f] : std::optional<std::vector<double>>{};
      if ((p.given && !pv) || (o.given && !ov)) {
        goal.active = false;
        continue;
      }
      if (pv) goal.position = {(*pv)[0], (*pv)[1], (*pv)[2]};
      if (ov) {
        const glm::dquat q((*ov)[3], (*ov)[0], (*ov)[1], (*ov)[2]);
        const double norm = glm::length(q);
        if (!(norm > 0.0)) {
          const std::string at = json::child(json::child("/effectors", e), "orientation");
          problems.add(o.constant ? at : json::child(at, f), "a zero quaternion is no orientation; give x, y, z, w of a rotation");
          if (o.constant) break;
          continue;
        }
        goal.orientation = q / norm;
      }
      any[f] = 1;
    }
  }
  problems.throw_if_any();
  for (std::size_t f = 0; f < targets.frames; ++f) targets.frames_without_targets += any[f] == 0 ? 1 : 0;
  return targets;
}

}  // namespace posec
