// A pose file as a FrameFeed: opened when first asked for, read a piece at a time, each piece put
// through the DoF limits as it arrives, so that a long clip is never held whole. Reading a pose
// file whole goes the same way, so both give the same values and the same first error.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/input.hpp"
#include "posec/model/limits.hpp"
#include "posec/formats/pose_reader.hpp"

namespace posec {

class PoseFeed final : public FrameFeed {
 public:
  // `skeleton` and `options` must outlive the feed.
  PoseFeed(std::string path, const Skeleton& skeleton, const ReadOptions& options);

  std::size_t expected_frames() override;
  std::size_t next(std::vector<double>& values) override;
  [[nodiscard]] std::optional<FrameRate> rate() const override;

  // All the frames as one clip.
  [[nodiscard]] Clip read_whole();
  // The file's name in messages: its path, or <stdin>.
  [[nodiscard]] std::string display_name() const { return path_ == "-" ? "<stdin>" : path_; }

 private:
  void open();
  std::size_t pull(std::vector<double>& values);

  std::string path_;
  const Skeleton& skeleton_;
  const ReadOptions& options_;
  std::unique_ptr<InputStream> input_;
  std::unique_ptr<PoseStream> stream_;
  std::optional<LimitEnforcer> limits_;
  std::vector<double> primed_;  // the first piece, read to estimate the rest
  std::size_t primed_count_ = 0;
  bool primed_ready_ = false;
  std::size_t frames_ = 0;
  bool ended_ = false;
};

}  // namespace posec
