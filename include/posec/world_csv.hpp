// World-matrix CSV output: one row per frame and joint; see docs/formats.md.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "posec/fk.hpp"
#include "posec/output_file.hpp"
#include "posec/skeleton.hpp"

namespace posec {

enum class CsvLayout { Matrices, Positions };

struct WorldCsvOptions {
  CsvLayout layout = CsvLayout::Matrices;
  int precision = 0;  // significant digits; 0: shortest round-trip
  unsigned threads = 1;  // frames are turned into text on this many threads (0: one per core)
};

// Streams frames of world matrices as CSV to an output; frames arrive in chunks, in order.
class WorldCsvWriter {
 public:
  WorldCsvWriter(OutputFile& out, const Skeleton& skeleton, FrameRate rate, WorldCsvOptions options);
  // world holds frame_count × joints matrices for frames first_frame, first_frame + 1, …
  void write_frames(std::size_t first_frame, std::size_t frame_count,
                    std::span<const Affine> world);

 private:
  void format_frames(std::size_t first_frame, std::size_t frame_count, std::span<const Affine> world,
                     std::string& text) const;

  OutputFile& out_;
  const Skeleton& skeleton_;
  FrameRate rate_;
  WorldCsvOptions options_;
  std::vector<std::string> quoted_names_;
  std::vector<std::string> texts_;  // one per thread, kept between calls for their capacity
};

}  // namespace posec
