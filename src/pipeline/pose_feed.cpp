#include "pipeline/pose_feed.hpp"

#include <cmath>

#include "posec/formats/formats.hpp"

namespace posec {

PoseFeed::PoseFeed(std::string path, const Skeleton& skeleton, const ReadOptions& options)
    : path_(std::move(path)), skeleton_(skeleton), options_(options) {}

void PoseFeed::open() {
  if (stream_) return;
  input_ = std::make_unique<InputStream>(path_);
  std::string head;
  (void)input_->read_more(head, kSniffBytes);
  const FileKind kind = sniff_file(path_, head);
  if (kind != FileKind::PoseJson && kind != FileKind::PoseCsv && !head.empty()) {
    std::string hint;
    if (kind == FileKind::Bvh || kind == FileKind::Glb || kind == FileKind::GltfJson) {
      hint = ": to convert several clips, give --out-dir DIR (one output each), or convert them one at a time";
    } else if (kind == FileKind::SkeletonJson) {
      hint = ": the skeleton comes first, then its pose files";
    }
    throw InputError(in_file(input_->display_name(), "this is " + std::string(describe(kind)) +
                                                         "; a pose file (JSON or CSV) was expected here" + hint));
  }
  stream_ = open_pose_stream(*input_, std::move(head), skeleton_, options_.pose, options_.warnings);
  limits_.emplace(skeleton_, options_.limits, stream_->source(), options_.warnings);
}

std::size_t PoseFeed::pull(std::vector<double>& values) {
  if (ended_) return 0;
  const std::size_t count = stream_->next(values);
  if (count == 0) {
    ended_ = true;
    limits_->finish(frames_);
    return 0;
  }
  limits_->apply(std::span<double>(values.data(), count * skeleton_.dof_count()), frames_,
                 [this](std::size_t frame, std::string message) { return stream_->locate(frame, std::move(message)); });
  frames_ += count;
  return count;
}

std::size_t PoseFeed::expected_frames() {
  open();
  if (!primed_ready_) {
    primed_count_ = pull(primed_);
    primed_ready_ = true;
  }
  // Rows of mocap are about the same length, so the first piece tells how many the file holds. A
  // guess a little high costs only address space: the tracks' pages are touched as they fill.
  const std::uint64_t read = stream_->bytes_read();
  if (ended_ || !input_->size() || read == 0 || read >= *input_->size()) return primed_count_;
  const double estimate = static_cast<double>(primed_count_) * static_cast<double>(*input_->size()) /
                          static_cast<double>(read);
  return static_cast<std::size_t>(std::ceil(estimate * 1.02));
}

std::size_t PoseFeed::next(std::vector<double>& values) {
  open();
  if (primed_ready_) {
    primed_ready_ = false;
    values = std::move(primed_);
    return primed_count_;
  }
  return pull(values);
}

std::optional<FrameRate> PoseFeed::rate() const {
  if (!stream_) return std::nullopt;
  return stream_->rate();
}

Clip PoseFeed::read_whole() {
  Clip clip;
  clip.dof_count = skeleton_.dof_count();
  std::vector<double> piece;
  while (const std::size_t count = next(piece)) clip.append_piece(piece, count);
  clip.rate = stream_->rate();
  return clip;
}

}  // namespace posec
