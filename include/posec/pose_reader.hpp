// Pose files: Φ per frame, as posec-pose JSON or CSV; see docs/formats.md.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "posec/clip.hpp"
#include "posec/error.hpp"
#include "posec/skeleton.hpp"

namespace posec {

enum class PoseFormat { Json, Csv };

struct PoseReadOptions {
  // Frame rate for files that do not give one (CSV without a time column). Overrides the file's when
  // `fps_override` is set.
  double default_fps = 30.0;
  std::optional<double> fps_override;
};

// Picks the format from the file name (.json / .csv), else from the first non-blank character.
[[nodiscard]] PoseFormat detect_pose_format(const std::string& path, std::string_view text);

// Reads a pose file into a clip of the skeleton's Φ, in internal units. DoFs a frame leaves out take
// their rest values; quaternions are normalised. Throws InputError for bad input.
[[nodiscard]] Clip read_pose_json(std::string_view text, const std::string& source,
                                  const Skeleton& skeleton, const PoseReadOptions& options,
                                  const Warnings& warnings);
[[nodiscard]] Clip read_pose_csv(std::string_view text, const std::string& source,
                                 const Skeleton& skeleton, const PoseReadOptions& options,
                                 const Warnings& warnings);
[[nodiscard]] Clip read_pose(PoseFormat format, std::string_view text, const std::string& source,
                             const Skeleton& skeleton, const PoseReadOptions& options,
                             const Warnings& warnings);

// Checks a pose file's structure without a skeleton (DoF names are not resolved).
void check_pose_structure(PoseFormat format, std::string_view text, const std::string& source);

}  // namespace posec

#include "posec/output_file.hpp"

namespace posec {

// A clip as a pose file: CSV with a leading `time` column (so the frame rate survives), or
// posec-pose JSON with dense rows. Angles in the skeleton's angle unit.
void write_pose_csv(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision = 0);
void write_pose_json(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision = 0);

}  // namespace posec
