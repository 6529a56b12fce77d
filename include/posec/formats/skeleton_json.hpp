// posec's skeleton JSON format ("format": "posec-skeleton", "version": 1); see docs/formats.md.
#pragma once

#include <string>
#include <string_view>

#include "posec/model/skeleton.hpp"

namespace posec {

// Parses and validates a skeleton file. Throws InputError with every problem found, each located by
// JSON pointer (or line and column for syntax errors). `source` names the file in messages.
[[nodiscard]] Skeleton read_skeleton_json(std::string_view text, const std::string& source);

}  // namespace posec

namespace posec {

// The skeleton as posec-skeleton JSON (2-space indented, keys in a fixed order). Reading it back
// gives the same joints, DoFs, rest values and limits.
[[nodiscard]] std::string write_skeleton_json(const Skeleton& skeleton);

}  // namespace posec
