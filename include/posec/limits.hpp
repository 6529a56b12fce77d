// DoF limits over a clip: clamp, warn, error or ignore.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "posec/clip.hpp"
#include "posec/error.hpp"
#include "posec/skeleton.hpp"

namespace posec {

enum class LimitPolicy { Clamp, Warn, Error, Ignore };
[[nodiscard]] std::optional<LimitPolicy> parse_limit_policy(std::string_view text);

// Applies the policy to every frame. Clamp and Warn report one warning per DoF that left its limits,
// with the number of frames; Error throws an InputError naming the first offending DoF and frame.
// `source` names the pose file in messages.
void apply_limits(const Skeleton& skeleton, Clip& clip, LimitPolicy policy,
                  const std::string& source, const Warnings& warnings);

}  // namespace posec
