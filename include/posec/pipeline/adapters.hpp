// Adapters: each wraps a frame source and is one at a time what a clip goes through between its
// reader and its writer. Every one keeps memory flat unless it says it holds the clip.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "posec/base/error.hpp"
#include "posec/base/units.hpp"
#include "posec/model/frame_source.hpp"
#include "posec/model/joint_edits.hpp"
#include "posec/model/limits.hpp"

namespace posec {

// Forwards everything to the source it wraps; an adapter overrides what it changes.
class FrameAdapter : public FrameSource {
 public:
  explicit FrameAdapter(std::unique_ptr<FrameSource> inner) : inner_(std::move(inner)) {}
  [[nodiscard]] const Skeleton& skeleton() override { return inner_->skeleton(); }
  [[nodiscard]] FrameRate rate() override { return inner_->rate(); }
  [[nodiscard]] bool rate_final() override { return inner_->rate_final(); }
  [[nodiscard]] std::size_t expected_frames() override { return inner_->expected_frames(); }
  [[nodiscard]] bool count_known() const override { return inner_->count_known(); }
  std::size_t next(FrameValues& values) override { return inner_->next(values); }
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return inner_->locate(frame, std::move(message));
  }

 protected:
  std::unique_ptr<FrameSource> inner_;
};

// The frames relabelled at `rate`, whatever rate the source gave them (no frame added or lost).
[[nodiscard]] std::unique_ptr<FrameSource> relabel_rate(std::unique_ptr<FrameSource> source, FrameRate rate);

// The clip resampled at `rate` (see resample_clip). Holds the clip whole.
[[nodiscard]] std::unique_ptr<FrameSource> resample(std::unique_ptr<FrameSource> source, FrameRate rate);

// The DoF limits applied to every frame as it passes; `name` names the clip in messages.
[[nodiscard]] std::unique_ptr<FrameSource> enforce_limits(std::unique_ptr<FrameSource> source, LimitPolicy policy,
                                                          std::string name, Warnings warnings);

// Lengths (the skeleton's and every length DoF's) in another unit.
[[nodiscard]] std::unique_ptr<FrameSource> convert_lengths(std::unique_ptr<FrameSource> source, LengthUnit to);

// A frame range: frames [first, end) by number, or by time in seconds; negative numbers count from
// the end. The frames kept start at time 0.
struct FrameRange {
  std::optional<long long> first;  // frame numbers; empty: the first, the end
  std::optional<long long> end;
  std::optional<double> start_time;  // seconds; empty: from the first, to the end
  std::optional<double> end_time;
  [[nodiscard]] bool by_time() const { return start_time || end_time; }
  [[nodiscard]] bool empty() const { return !first && !end && !by_time(); }
};
// Parses "A:B" (either side may be empty, as in "10:" or ":-1") as frame numbers or, with
// `seconds`, times; nullopt when the text is not that.
[[nodiscard]] std::optional<FrameRange> parse_frame_range(std::string_view text, bool seconds);

// The frames of the range alone. Holds the clip whole only when the range counts from the end
// (then the count must be known), or is in seconds and the rate is not known before the end.
[[nodiscard]] std::unique_ptr<FrameSource> select_frames(std::unique_ptr<FrameSource> source, const FrameRange& range,
                                                         const std::string& name);

// The skeleton's joints edited (renamed, dropped, a subtree kept; see joint_edits.hpp), the
// frames gathered to match.
[[nodiscard]] std::unique_ptr<FrameSource> edited_joints(std::unique_ptr<FrameSource> source, const JointEdits& edits);

// The source read whole into memory, for writers that need clips whole.
[[nodiscard]] std::unique_ptr<HeldClip> hold_whole(std::unique_ptr<FrameSource> source);

}  // namespace posec
