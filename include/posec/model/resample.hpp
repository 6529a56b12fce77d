// Resampling a clip at other times: what `--resample FPS` does to any input, and what `diff` does
// to a side whose frame times are not the other side's.
#pragma once

#include <span>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

// The clip's frames at `times` (seconds from its first frame). A time between two frames
// interpolates them: a joint's rotation by slerp where it is one (a quaternion, or three Euler
// angles about distinct coordinate axes, re-expressed in the same order and kept continuous with
// the frames around it), every other DoF linearly. A time on a frame (within a millionth of a
// frame) gives that frame exactly; times before the first frame or after the last give those.
// The result's rate is `rate`.
[[nodiscard]] Clip resample_clip(const Skeleton& skeleton, const Clip& clip, std::span<const double> times,
                                 FrameRate rate);

// The clip at `rate`, from its first frame to its last: the last is kept when it falls on the new
// grid, within kOnTheGrid of a frame. New frame k falls at k · (old fps / new fps) old frames.
[[nodiscard]] Clip resample_clip(const Skeleton& skeleton, const Clip& clip, FrameRate rate);

}  // namespace posec
