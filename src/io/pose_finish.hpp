// The steps every pose reader ends with: file units to internal units, quaternions normalised,
// values that no transform accepts rejected.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "posec/clip.hpp"
#include "posec/error.hpp"
#include "posec/skeleton.hpp"

namespace posec {

// `angle_factor` converts the file's angles to radians; `locate(frame, message)` builds the
// diagnostic for a bad value in that frame (a line for CSV, a pointer for JSON).
void finish_clip(const Skeleton& skeleton, Clip& clip, double angle_factor,
                 const std::function<Diagnostic(std::size_t frame, std::string message)>& locate,
                 const std::string& source, const Warnings& warnings);

}  // namespace posec

namespace posec {
// Structure checks without a skeleton, for `posec validate`.
void check_pose_json_structure(std::string_view text, const std::string& source);
void check_pose_csv_structure(std::string_view text, const std::string& source);
}  // namespace posec
