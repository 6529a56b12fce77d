// The steps every pose reader ends with: quaternions normalised, values that no transform accepts
// rejected.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>
#include <string>
#include <string_view>

#include "posec/model/clip.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/base/error.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

using FrameLocator = std::function<Diagnostic(std::size_t frame, std::string message)>;

// Finishes frames of the skeleton's Φ (in its units, as the readers store them), a piece at a
// time, checking each frame as it goes, so that the first bad frame in the file is the one
// reported. `locate(frame, message)` builds the diagnostic for a bad value in that frame (a line
// for CSV, a pointer for JSON).
class FrameFinisher {
 public:
  FrameFinisher(const Skeleton& skeleton, std::string source, Warnings warnings);
  // Finishes `values`, whole frames of the skeleton's Φ, the first of them frame `first_frame`.
  void finish(std::span<double> values, std::size_t first_frame, const FrameLocator& locate);

 private:
  const Skeleton& skeleton_;
  std::string source_;
  Warnings warnings_;
  std::vector<std::uint32_t> volumes_;  // scales of volume joints, which must be > 0
  bool warned_ = false;                 // a non-unit quaternion is reported once per file
};

}  // namespace posec

namespace posec {
// Pose JSON whose first bytes `head` have been read from `input`, parsed as it is read.
[[nodiscard]] std::unique_ptr<PoseStream> open_pose_json_stream(InputStream& input, std::string head,
                                                                const Skeleton& skeleton,
                                                                const PoseReadOptions& options,
                                                                const Warnings& warnings);
// Structure checks without a skeleton, for `posec validate`.
void check_pose_json_structure(std::string_view text, const std::string& source);
void check_pose_csv_structure(std::string_view text, const std::string& source);
// The same read as it arrives; with `keep_going`, past the rows it can skip.
void check_pose_csv_structure(InputStream& input, std::string head, ProblemList* keep_going, unsigned threads);
}  // namespace posec
