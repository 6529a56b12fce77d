// DoF limits over a clip: clamp, warn, error or ignore.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>
#include <string>
#include <string_view>

#include "posec/model/clip.hpp"
#include "posec/base/error.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

enum class LimitPolicy { Clamp, Warn, Error, Ignore };
[[nodiscard]] std::optional<LimitPolicy> parse_limit_policy(std::string_view text);

// Applies the policy to a clip a piece at a time, as its frames arrive. Clamp and Warn report, at
// finish(), one warning per DoF that left its limits, with the number of frames; Error throws an
// InputError naming the first offending frame (in file order) and DoF. `source` names the pose
// file in messages.
class LimitEnforcer {
 public:
  LimitEnforcer(const Skeleton& skeleton, LimitPolicy policy, std::string source, Warnings warnings);
  // Frames of Φ, the first of them frame `first_frame`; `locate(frame, message)` places an error.
  void apply(std::span<double> values, std::size_t first_frame,
             const std::function<Diagnostic(std::size_t, std::string)>& locate);
  // The warnings, for a clip of `frames` frames in all.
  void finish(std::size_t frames);

 private:
  const Skeleton& skeleton_;
  LimitPolicy policy_;
  std::string source_;
  Warnings warnings_;
  std::vector<std::uint32_t> limited_;   // DoFs with limits
  std::vector<std::size_t> outside_;     // per limited DoF, frames outside
};

// The same over a whole clip: apply, then finish. An error names `source` and the frame (a clip
// in memory keeps no lines: the pipeline applies limits as frames come from their reader, which
// places them).
void apply_limits(const Skeleton& skeleton, Clip& clip, LimitPolicy policy,
                  const std::string& source, const Warnings& warnings);

}  // namespace posec
