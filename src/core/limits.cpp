// Limit policies over a whole clip.
#include "posec/limits.hpp"

#include <algorithm>

#include "posec/number_format.hpp"

namespace posec {

std::optional<LimitPolicy> parse_limit_policy(std::string_view text) {
  if (text == "clamp") return LimitPolicy::Clamp;
  if (text == "warn") return LimitPolicy::Warn;
  if (text == "error") return LimitPolicy::Error;
  if (text == "ignore") return LimitPolicy::Ignore;
  return std::nullopt;
}

namespace {
// Limits and values as the user wrote them (degrees where the skeleton says so).
std::string in_user_units(const Skeleton& skeleton, const Dof& dof, double value) {
  return format_number(value / Skeleton::to_internal_factor(dof.kind, skeleton.angle_unit));
}
std::string limits_text(const Skeleton& skeleton, const Dof& dof) {
  std::string text = "[" + in_user_units(skeleton, dof, dof.limits->min) + ", " +
                     in_user_units(skeleton, dof, dof.limits->max) + "]";
  if (dof.kind == DofKind::Angle) text += " " + std::string(to_string(skeleton.angle_unit));
  return text;
}
}  // namespace

void apply_limits(const Skeleton& skeleton, Clip& clip, LimitPolicy policy,
                  const std::string& source, const Warnings& warnings) {
  if (policy == LimitPolicy::Ignore) return;
  const std::size_t frames = clip.frame_count();
  for (std::size_t d = 0; d < skeleton.dofs.size(); ++d) {
    const Dof& dof = skeleton.dofs[d];
    if (!dof.limits) continue;
    const double lo = dof.limits->min;
    const double hi = dof.limits->max;
    std::size_t outside = 0;
    for (std::size_t f = 0; f < frames; ++f) {
      double& value = clip.values[f * clip.dof_count + d];
      if (value >= lo && value <= hi) continue;
      if (policy == LimitPolicy::Error) {
        const std::string message = dof.full_name + " = " + in_user_units(skeleton, dof, value) + " at frame " +
                                    std::to_string(f) + " is outside its limits " + limits_text(skeleton, dof);
        if (f < clip.frame_lines.size()) throw InputError(at_position(source, clip.frame_lines[f], 1, message));
        if (clip.json_frames) throw InputError(at_pointer(source, "/frames/" + std::to_string(f), message));
        throw InputError(in_file(source, message));
      }
      ++outside;
      if (policy == LimitPolicy::Clamp) value = std::clamp(value, lo, hi);
    }
    if (outside > 0) {
      warnings(source + ": " + dof.full_name + ": " + std::to_string(outside) + " of " +
               std::to_string(frames) + " frame" + (frames == 1 ? "" : "s") + " outside " +
               limits_text(skeleton, dof) +
               (policy == LimitPolicy::Clamp ? ", clamped" : ", left as they are"));
    }
  }
}

}  // namespace posec
