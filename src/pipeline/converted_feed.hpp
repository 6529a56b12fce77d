// A feed's frames with their lengths converted to another unit, piece by piece as write_scene
// converts a whole clip, so streamed and whole-clip runs write the same bytes.
#pragma once

#include <optional>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/model/length_units.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

class LengthConvertedFeed final : public FrameFeed {
 public:
  // `skeleton` is the source's, still in unit `from`.
  LengthConvertedFeed(FrameFeed& source, const Skeleton& skeleton, LengthUnit from, LengthUnit to)
      : source_(source), skeleton_(skeleton), from_(from), to_(to) {}

  std::size_t next(std::vector<double>& values) override {
    piece_.dof_count = skeleton_.dof_count();
    piece_.values = std::move(values);
    piece_.frames = source_.next(piece_.values);
    convert_clip_lengths(skeleton_, piece_, from_, to_);
    values = std::move(piece_.values);
    return piece_.frames;
  }
  std::size_t expected_frames() override { return source_.expected_frames(); }
  [[nodiscard]] std::optional<FrameRate> rate() const override { return source_.rate(); }

 private:
  FrameFeed& source_;
  const Skeleton& skeleton_;
  LengthUnit from_;
  LengthUnit to_;
  Clip piece_;
};

}  // namespace posec
