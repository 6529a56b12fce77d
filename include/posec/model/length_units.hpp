// Converting a skeleton and its clips to another length unit, for writers told to (`--length-unit`).
#pragma once

#include <span>

#include "posec/model/clip.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

// Scales every length (offsets, boxes, translation DoFs with their rest values and limits, constant
// translations, screw pitches) by the ratio of the units; the skeleton then says `to`.
void convert_lengths(Skeleton& skeleton, std::span<Clip> clips, LengthUnit to);

// The clip's part of that alone: its length DoFs (by the skeleton's DoF kinds) from `from` to `to`,
// for clips that arrive a piece at a time.
void convert_clip_lengths(const Skeleton& skeleton, Clip& clip, LengthUnit from, LengthUnit to);

}  // namespace posec
