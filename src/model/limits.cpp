// Limit policies over a whole clip.
#include "posec/model/limits.hpp"

#include <algorithm>

#include "posec/base/number_format.hpp"

namespace posec {

std::optional<LimitPolicy> parse_limit_policy(std::string_view text) {
  if (text == "clamp") return LimitPolicy::Clamp;
  if (text == "warn") return LimitPolicy::Warn;
  if (text == "error") return LimitPolicy::Error;
  if (text == "ignore") return LimitPolicy::Ignore;
  return std::nullopt;
}

namespace {
// Limits as the skeleton gives them, with the unit of angles.
std::string limits_text(const Skeleton& skeleton, const Dof& dof) {
  std::string text = "[" + format_number(dof.limits->min) + ", " + format_number(dof.limits->max) + "]";
  if (dof.kind == DofKind::Angle) text += " " + std::string(to_string(skeleton.angle_unit()));
  return text;
}
}  // namespace

LimitEnforcer::LimitEnforcer(const Skeleton& skeleton, LimitPolicy policy, std::string source, Warnings warnings)
    : skeleton_(skeleton), policy_(policy), source_(std::move(source)), warnings_(std::move(warnings)) {
  if (policy == LimitPolicy::Ignore) return;
  for (std::size_t d = 0; d < skeleton.dofs().size(); ++d) {
    if (skeleton.dofs()[d].limits) limited_.push_back(static_cast<std::uint32_t>(d));
  }
  outside_.assign(limited_.size(), 0);
}

void LimitEnforcer::apply(std::span<double> values, std::size_t first_frame,
                          const std::function<Diagnostic(std::size_t, std::string)>& locate) {
  if (limited_.empty()) return;
  const std::size_t n = skeleton_.dofs().size();
  const std::size_t frames = values.size() / n;
  for (std::size_t i = 0; i < frames; ++i) {
    double* const row = values.data() + i * n;
    for (std::size_t k = 0; k < limited_.size(); ++k) {
      const Dof& dof = skeleton_.dofs()[limited_[k]];
      double& value = row[limited_[k]];
      if (value >= dof.limits->min && value <= dof.limits->max) continue;
      if (policy_ == LimitPolicy::Error) {
        const std::size_t f = first_frame + i;
        throw InputError(locate(f, dof.full_name + " = " + format_number(value) + " at frame " +
                                       std::to_string(f) + " is outside its limits " + limits_text(skeleton_, dof)));
      }
      ++outside_[k];
      if (policy_ == LimitPolicy::Clamp) value = std::clamp(value, dof.limits->min, dof.limits->max);
    }
  }
}

void LimitEnforcer::finish(std::size_t frames) {
  for (std::size_t k = 0; k < limited_.size(); ++k) {
    if (outside_[k] == 0) continue;
    const Dof& dof = skeleton_.dofs()[limited_[k]];
    warnings_(source_ + ": " + dof.full_name + ": " + std::to_string(outside_[k]) + " of " + std::to_string(frames) +
              " frame" + (frames == 1 ? "" : "s") + " outside " + limits_text(skeleton_, dof) +
              (policy_ == LimitPolicy::Clamp ? ", clamped" : ", left as they are"));
  }
}

void apply_limits(const Skeleton& skeleton, Clip& clip, LimitPolicy policy, const std::string& source,
                  const Warnings& warnings) {
  LimitEnforcer enforcer(skeleton, policy, source, warnings);
  enforcer.apply(std::span<double>(clip.values.data(), clip.frames * clip.dof_count), 0,
                 [&](std::size_t, std::string message) { return in_file(source, std::move(message)); });
  enforcer.finish(clip.frames);
}

}  // namespace posec
