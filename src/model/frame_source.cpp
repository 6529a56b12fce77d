#include "posec/model/frame_source.hpp"

#include <algorithm>

namespace posec {

Diagnostic FrameSource::locate(std::size_t /*frame*/, std::string message) const {
  return in_options(std::move(message));
}

std::size_t ClipSource::next(FrameValues& values) {
  const std::size_t count = std::min(block_frames_, clip_.frame_count() - next_frame_);
  if (count == 0) return 0;
  const std::size_t dofs = clip_.dof_count;
  const auto first = clip_.values.begin() + static_cast<std::ptrdiff_t>(next_frame_ * dofs);
  values.assign(first, first + static_cast<std::ptrdiff_t>(count * dofs));
  next_frame_ += count;
  return count;
}

Diagnostic ClipSource::locate(std::size_t /*frame*/, std::string message) const {
  return in_options(std::move(message));
}

HeldClip::HeldClip(Skeleton skeleton, Clip clip)
    : skeleton_(std::move(skeleton)), clip_(std::move(clip)), frames_(skeleton_, clip_) {}

Clip read_whole(FrameSource& source) {
  Clip clip;
  clip.dof_count = source.skeleton().dof_count();
  // Sized once from the source's estimate, so that a long clip is not copied as its array grows.
  clip.values.reserve(source.expected_frames() * clip.dof_count);
  FrameValues piece;
  while (const std::size_t count = source.next(piece)) {
    if (clip.dof_count == 0) {
      clip.frames += count;
    } else {
      clip.append_piece(piece, count);
    }
  }
  clip.rate = source.rate();
  return clip;
}

}  // namespace posec
