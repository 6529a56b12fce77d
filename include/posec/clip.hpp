// A clip: Φ for every frame, frames in one contiguous row-major array (frames × DoFs).
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <string>
#include <vector>

namespace posec {

struct Clip {
  std::string name;
  double fps = 30.0;
  std::size_t dof_count = 0;
  std::size_t frames = 0;
  std::vector<double> values;  // frames × dof_count, internal units
  // Where each frame came from, for messages about it: its line in a text file, or, for pose JSON,
  // its index under /frames. Empty when unknown.
  std::vector<std::size_t> frame_lines;
  bool json_frames = false;

  [[nodiscard]] std::size_t frame_count() const { return frames; }
  // Appends one frame and returns it.
  std::span<double> append_frame(std::span<const double> initial) {
    values.insert(values.end(), initial.begin(), initial.end());
    ++frames;
    return {values.data() + (frames - 1) * dof_count, dof_count};
  }
  // Appends the first `count` frames of `piece`, taking its storage when the clip has none yet.
  void append_piece(std::vector<double>& piece, std::size_t count) {
    const std::size_t size = count * dof_count;
    if (values.empty()) {
      piece.resize(size);
      values = std::move(piece);
      piece = {};
    } else {
      values.insert(values.end(), piece.begin(), piece.begin() + static_cast<std::ptrdiff_t>(size));
    }
    frames += count;
  }
  [[nodiscard]] std::span<const double> frame(std::size_t index) const {
    return {values.data() + index * dof_count, dof_count};
  }
  [[nodiscard]] std::span<double> frame(std::size_t index) {
    return {values.data() + index * dof_count, dof_count};
  }
};

}  // namespace posec
