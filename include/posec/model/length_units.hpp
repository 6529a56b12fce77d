// Converting a skeleton and its clips to another length unit, for writers told to (`--length-unit`).
#pragma once

#include <span>

#include "posec/model/clip.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

// The skeleton in unit `to`: every length of its description (offsets, boxes, constant
// translations, screw pitches, the rest values and limits of length DoFs) scaled by the ratio of
// the units, and built again.
[[nodiscard]] Skeleton with_length_unit(const Skeleton& skeleton, LengthUnit to);

// The clip's part of that alone: its length DoFs (by the skeleton's DoF kinds) from `from` to `to`,
// for clips that arrive a piece at a time.
void convert_clip_lengths(const Skeleton& skeleton, Clip& clip, LengthUnit from, LengthUnit to);

}  // namespace posec
