// --frames A:B and --time T0:T1: a range of the clip's frames, renumbered from 0.
#include <cmath>
#include <charconv>

#include "posec/base/number_format.hpp"
#include "posec/pipeline/adapters.hpp"

namespace posec {

namespace {

class SelectedFrames final : public FrameAdapter {
 public:
  SelectedFrames(std::unique_ptr<FrameSource> inner, std::size_t first, std::size_t end)
      : FrameAdapter(std::move(inner)), first_(first), end_(end) {}

  [[nodiscard]] std::size_t expected_frames() override {
    const std::size_t expected = inner_->expected_frames();
    return expected == 0 ? 0 : std::min(expected, end_) - std::min(expected, first_);
  }

  std::size_t next(FrameValues& values) override {
    const std::size_t dofs = inner_->skeleton().dof_count();
    while (position_ < end_) {
      const std::size_t count = inner_->next(values);
      if (count == 0) return 0;
      const std::size_t start = position_;
      position_ += count;
      // The part of this piece inside [first_, end_), moved to its front.
      const std::size_t from = std::max(start, first_);
      const std::size_t to = std::min(position_, end_);
      if (from >= to) continue;
      if (from > start && dofs > 0) {
        std::copy(values.begin() + static_cast<std::ptrdiff_t>((from - start) * dofs),
                  values.begin() + static_cast<std::ptrdiff_t>((to - start) * dofs), values.begin());
      }
      return to - from;
    }
    return 0;
  }

  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return inner_->locate(frame + first_, std::move(message));
  }

 private:
  std::size_t first_;
  std::size_t end_;
  std::size_t position_ = 0;  // frames of the source read so far
};

std::optional<double> parse_number(std::string_view text) {
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

// A frame number of the range: negative ones count from the end, and both are clamped to the clip.
std::size_t resolve(long long number, std::size_t count) {
  if (number < 0) {
    const auto back = static_cast<std::size_t>(-number);
    return back >= count ? 0 : count - back;
  }
  return std::min(static_cast<std::size_t>(number), count);
}

// The first frame at or after `seconds` (a frame within kOnTheGrid of it counts as on it).
std::size_t frame_at(FrameRate rate, double seconds) {
  const double frames = seconds / rate.seconds_per_frame();
  const double nearest = std::round(frames);
  const double first = std::abs(frames - nearest) <= kOnTheGrid ? nearest : std::ceil(frames);
  return first <= 0.0 ? 0 : first >= 1e18 ? SIZE_MAX : static_cast<std::size_t>(first);
}

std::string range_text(const FrameRange& range) {
  if (range.by_time()) {
    return (range.start_time ? format_number(*range.start_time) : "") + ":" +
           (range.end_time ? format_number(*range.end_time) : "") + " s";
  }
  return (range.first ? std::to_string(*range.first) : "") + ":" + (range.end ? std::to_string(*range.end) : "");
}

}  // namespace

std::optional<FrameRange> parse_frame_range(std::string_view text, bool seconds) {
  const auto colon = text.find(':');
  if (colon == std::string_view::npos || text.find(':', colon + 1) != std::string_view::npos) return std::nullopt;
  const std::string_view parts[2] = {text.substr(0, colon), text.substr(colon + 1)};
  FrameRange range;
  for (int i = 0; i < 2; ++i) {
    if (parts[i].empty()) continue;
    const std::optional<double> value = parse_number(parts[i]);
    if (!value) return std::nullopt;
    if (seconds) {
      if (*value < 0.0) return std::nullopt;
      (i == 0 ? range.start_time : range.end_time) = *value;
    } else {
      if (*value != std::floor(*value) || std::abs(*value) > 1e15) return std::nullopt;
      (i == 0 ? range.first : range.end) = static_cast<long long>(*value);
    }
  }
  return range;
}

std::unique_ptr<FrameSource> select_frames(std::unique_ptr<FrameSource> source, const FrameRange& range,
                                           const std::string& name) {
  if (range.empty()) return source;
  const bool from_end = (range.first && *range.first < 0) || (range.end && *range.end < 0);
  // A range from the end needs the count, one in seconds the rate: when the source cannot tell
  // them before its end, it is held whole first.
  if ((from_end && !source->count_known()) || (range.by_time() && !source->rate_final())) {
    source = hold_whole(std::move(source));
  }
  const std::size_t count = source->count_known() ? source->expected_frames() : SIZE_MAX;
  std::size_t first = 0;
  std::size_t end = count;
  if (range.by_time()) {
    const FrameRate rate = source->rate();
    if (range.start_time) first = std::min(frame_at(rate, *range.start_time), count);
    if (range.end_time) end = std::min(frame_at(rate, *range.end_time), count);
  } else {
    if (range.first) first = resolve(*range.first, count);
    if (range.end) end = resolve(*range.end, count);
  }
  if (first >= end) {
    throw InputError(in_file(name, "the frame range " + range_text(range) + " holds no frames" +
                                       (count == SIZE_MAX ? std::string() : " (the clip has " + std::to_string(count) + ")")));
  }
  return std::make_unique<SelectedFrames>(std::move(source), first, end);
}

}  // namespace posec
