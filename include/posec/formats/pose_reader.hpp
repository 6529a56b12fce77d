// Pose files: Φ per frame, as posec-pose JSON or CSV; see docs/formats.md.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/base/error.hpp"
#include "posec/formats/input.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

enum class PoseFormat { Json, Csv };

struct PoseReadOptions {
  // Frame rate for files that do not give one (CSV without a time column). Overrides the file's when
  // `fps_override` is set.
  double default_fps = 30.0;
  std::optional<double> fps_override;
  // When set (validate), a pose CSV's bad rows and unknown columns go here and the reading goes on
  // (the rows left out); other errors still end it.
  ProblemList* keep_going = nullptr;
  // Threads that parse a pose CSV's rows (0: one per core), each a stretch of whole lines of about
  // `chunk_bytes` (0: 256 KiB; a text shorter than two of 16 KiB is parsed on the calling thread):
  // the same values and errors for any number. Tests make chunks small, so that short texts are
  // split too.
  unsigned threads = 1;
  std::size_t chunk_bytes = 0;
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

// A pose file read a piece at a time, for a clip too long to hold whole: the frames come in file
// order, as read_pose gives them (internal units, quaternions normalised). Errors surface where they
// are found, and the checks that need every frame (a CSV's time or frame column) at the end.
class PoseStream {
 public:
  virtual ~PoseStream() = default;
  [[nodiscard]] virtual const std::string& source() const = 0;
  // Replaces `values` with the next frames (count × DoFs) and returns the count; 0 at the end.
  // Throws InputError for bad input.
  virtual std::size_t next(FrameValues& values) = 0;
  // The clip's frame rate. A CSV with a time column tells it only at its end: ask after next()
  // has returned 0.
  [[nodiscard]] virtual FrameRate rate() const = 0;
  // Whether rate() can change no more (asked after the first next()): a CSV without a time column
  // knows its rate from its header on; other files may tell it only at their end.
  [[nodiscard]] virtual bool rate_final() const { return false; }
  // An error about a frame already read, where the file holds it: its line, or its JSON pointer.
  [[nodiscard]] virtual Diagnostic locate(std::size_t frame, std::string message) const = 0;
  // Bytes of the input consumed so far, for estimates of the frames to come.
  [[nodiscard]] virtual std::uint64_t bytes_read() const = 0;
};

// Opens a pose file whose first bytes `head` have been read from `input`; the format from the
// file's name or its first character. Both are parsed as they are read; pose JSON holds its rows
// until the end only when a key that could change how they read may still follow them (`frames`
// before `units`, or no `units` at all; see docs/formats.md).
[[nodiscard]] std::unique_ptr<PoseStream> open_pose_stream(InputStream& input, std::string head,
                                                           const Skeleton& skeleton,
                                                           const PoseReadOptions& options,
                                                           const Warnings& warnings);
[[nodiscard]] std::unique_ptr<PoseStream> open_pose_csv_stream(InputStream& input, std::string head,
                                                               const Skeleton& skeleton,
                                                               const PoseReadOptions& options,
                                                               const Warnings& warnings);

// All of a stream's frames as one clip.
[[nodiscard]] Clip read_all(PoseStream& stream, std::size_t dof_count);

// Checks a pose file's structure without a skeleton (DoF names are not resolved).
void check_pose_structure(PoseFormat format, std::string_view text, const std::string& source);

}  // namespace posec

#include "posec/formats/output_file.hpp"

namespace posec {

// A clip as a pose file: CSV with a leading `time` column (so the frame rate survives), or
// posec-pose JSON with dense rows. Angles in the skeleton's angle unit.
void write_pose_csv(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision = 0);
void write_pose_json(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision = 0);

}  // namespace posec
