// A frame source: a clip's frames (Φ of a skeleton) pulled a block at a time. Every reader gives
// one, every adapter wraps one, every writer pulls from one; a clip held in memory is one too.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/model/clip.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // The skeleton the frames are Φ of. A reader that parses as it goes knows it once the header is
  // read, and may wait for that.
  [[nodiscard]] virtual const Skeleton& skeleton() = 0;

  // The frames' rate. It is final once next() has returned 0; rate_final() says whether it is
  // already (false for a pose CSV whose time column only its end tells, say), and may read ahead
  // to tell.
  [[nodiscard]] virtual FrameRate rate() = 0;
  [[nodiscard]] virtual bool rate_final() { return true; }

  // How many frames are likely to come, to size outputs once (0: unknown). A hint, never a promise.
  [[nodiscard]] virtual std::size_t expected_frames() { return 0; }

  // Whether the count is exact and known before the first frame (a clip in memory). Writers that
  // must write the count first (a BVH's Frames: line) ask.
  [[nodiscard]] virtual bool count_known() const { return false; }

  // Replaces `values` with the next frames (their first count × dof_count values; it may be longer)
  // and returns the count; 0 at the end. Throws InputError when the input turns out broken. The
  // vector handed in may be reused for the next block, so a source can avoid fresh allocations.
  virtual std::size_t next(FrameValues& values) = 0;

  // An error about frame `frame` (counted from 0 in this source's frames), where its input holds
  // it: a line of a text file, a JSON pointer. By default the message alone.
  [[nodiscard]] virtual Diagnostic locate(std::size_t frame, std::string message) const;
};

// A clip in memory as a frame source: its frames in blocks, its count known.
class ClipSource final : public FrameSource {
 public:
  // `skeleton` and `clip` must outlive the source.
  ClipSource(const Skeleton& skeleton, const Clip& clip, std::size_t block_frames = 2048)
      : skeleton_(skeleton), clip_(clip), block_frames_(block_frames) {}

  [[nodiscard]] const Skeleton& skeleton() override { return skeleton_; }
  [[nodiscard]] FrameRate rate() override { return clip_.rate; }
  [[nodiscard]] std::size_t expected_frames() override { return clip_.frame_count(); }
  [[nodiscard]] bool count_known() const override { return true; }
  std::size_t next(FrameValues& values) override;
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override;
  [[nodiscard]] const Clip& clip() const { return clip_; }

 private:
  const Skeleton& skeleton_;
  const Clip& clip_;
  std::size_t block_frames_;
  std::size_t next_frame_ = 0;
};

// A clip a source owns with its skeleton: what a reader of a whole file gives, and what holding a
// streamed source whole makes of it.
class HeldClip final : public FrameSource {
 public:
  HeldClip(Skeleton skeleton, Clip clip);
  HeldClip(const HeldClip&) = delete;  // its block reader refers to its own members
  HeldClip& operator=(const HeldClip&) = delete;
  [[nodiscard]] const Skeleton& skeleton() override { return skeleton_; }
  [[nodiscard]] FrameRate rate() override { return clip_.rate; }
  [[nodiscard]] std::size_t expected_frames() override { return clip_.frame_count(); }
  [[nodiscard]] bool count_known() const override { return true; }
  std::size_t next(FrameValues& values) override { return frames_.next(values); }
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return frames_.locate(frame, std::move(message));
  }
  [[nodiscard]] const Clip& clip() const { return clip_; }
  [[nodiscard]] Clip& clip() { return clip_; }

 private:
  Skeleton skeleton_;
  Clip clip_;
  ClipSource frames_;
};

// Every frame a source has left, as one clip (its rate the source's final one).
[[nodiscard]] Clip read_whole(FrameSource& source);

}  // namespace posec
