// World-matrix CSV output: one row per frame and joint; see docs/formats.md.
#pragma once

#include <cstddef>
#include <span>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "posec/model/fk.hpp"
#include "posec/model/kinematics.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/model/length_units.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

enum class CsvLayout { Matrices, Positions };

struct WorldCsvOptions {
  CsvLayout layout = CsvLayout::Matrices;
  // Kinematic quantities instead of the layout (formats/kinematics_csv.hpp), when any are listed.
  KinematicsOptions kinematics;
  int precision = 0;  // significant digits; 0: shortest round-trip
  unsigned threads = 1;  // frames are turned into text on this many threads (0: one per core)
};

// Streams frames of world matrices as CSV to an output; frames arrive in chunks, in order.
class WorldCsvWriter {
 public:
  WorldCsvWriter(OutputFile& out, const Skeleton& skeleton, FrameRate rate, WorldCsvOptions options);
  // world holds frame_count × joints matrices for frames first_frame, first_frame + 1, …; their text
  // goes to the output during the next call, or at finish().
  void write_frames(std::size_t first_frame, std::size_t frame_count,
                    std::span<const Affine> world);
  // Writes the last frames' text: call it before committing the output.
  void finish();

 private:
  // Writes the frames' rows at the start of text, growing it as needed; returns their length.
  std::size_t format_frames(std::size_t first_frame, std::size_t frame_count, std::span<const Affine> world,
                            std::string& text) const;

  OutputFile& out_;
  const Skeleton& skeleton_;
  FrameRate rate_;
  WorldCsvOptions options_;
  std::vector<std::string> quoted_names_;
  std::vector<std::string> padded_names_;  // the same, each followed by room for a fixed-size copy
  void write_pending();

  // Two sets of texts, one piece of the frames each, kept between calls for their capacity: one set
  // is formatted while the other, the frames before, is written.
  std::vector<std::string> texts_[2];
  std::vector<std::size_t> lengths_[2];
  int pending_ = -1;  // the set formatted and not yet written, if any
};

// A world series as read back: every frame's world matrices, for `diff`.
struct WorldSeries {
  std::vector<std::string> joints;
  std::vector<Affine> world;
  std::size_t frames = 0;
  std::vector<double> times;                // each frame's time in seconds
  bool positions_only = false;              // a `--csv positions` file: no rotations or scales
  bool float32 = false;                     // from a glTF animation: key times and values are float32
  std::optional<LengthUnit> length_unit;    // unknown for world CSV files
  std::vector<std::int32_t> parents;        // per joint: its parent's index, −1 for a root; empty: unknown (a CSV)
};

// Reads a world-matrix (or positions) CSV as posec writes it.
[[nodiscard]] WorldSeries read_world_csv(std::string_view text, const std::string& source, unsigned threads = 1);

}  // namespace posec
