// Joint edits on a skeleton: strip a name prefix, rename, keep some subtrees, drop joints, such that
// every joint that remains keeps its world matrix for every pose. A model-level operation: no files,
// no options; readers produce the Skeleton, writers take the result.
//
// Edits apply in this order (each step sees the names the one before it left):
//   1. strip_prefix: every joint whose name starts with it loses it. A name left empty, or two
//      joints left with one name, is an error that names both.
//   2. renames: OLD=NEW pairs, OLD as named after step 1, all applied at once (so A=B with B=A
//      swaps two names). OLD must name a joint and appear once; the names after all renames must
//      stay unique. DoF full names ("joint.dof") follow the joint's new name.
//   3. keep: when not empty, only the subtrees of these joints remain (a kept joint may lie inside
//      another kept subtree). The joints above a kept subtree are folded into its root, as if
//      dropped; every other joint goes.
//   4. drop: these joints go. A dropped joint's children attach to its parent (or become roots)
//      with its transform folded in: child's new local = L_dropped(φ_dropped) · L_child(φ_child).
//      Dropping a joint that is removed by keep anyway changes nothing.
// Names in keep and drop are names after step 2. Leaving no joint at all is an error.
//
// How a fold is written: the child becomes a custom joint whose offset is the dropped joint's
// offset and whose channels are the dropped joint's channels, then the child's own offset as
// constant translations, then the child's own channels. The dropped joint's DoFs are copied into
// each child that takes them, named "<dropped>_<dof>" (with "_2", "_3", … when that is taken in the
// child), their rest values and limits carried. Dropped joints without DoFs that only translate
// (fixed joints, custom joints of constant translations) add their translation to the child's
// offset instead, and the child keeps its own type and spec (a BVH joint stays a BVH joint).
//
// What folds exactly: every channel whose DoF drives it as a custom channel would (once, with the
// plain coefficient): the fixed, hinge, universal, ball (Euler or quaternion), prismatic,
// translation, free, planar, scale, scale3, volume and custom types, a screw of pitch 0, and a
// shear whose terms can be put in an order where no term's column is a later term's row (then the
// one-term shears multiply to the same matrix; "xy" with "yx", or "xy", "yz", "zx", cannot). A
// screw of non-zero pitch drives a translation and a rotation from one DoF, which custom channels
// cannot say: folding it, or folding a joint into it, is an error naming the joint, never an
// approximation. (A folded volume joint is a custom volume channel, which the model runs but
// posec-skeleton JSON cannot yet read back.)
//
// Errors are posec::InputError with in_options diagnostics that speak of joints and edits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "posec/model/clip.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

struct JointEdits {
  std::string strip_prefix;                                  // e.g. "mixamorig:"
  std::vector<std::pair<std::string, std::string>> renames;  // OLD, NEW (OLD after strip_prefix)
  std::vector<std::string> keep;                             // subtree roots (names after renames)
  std::vector<std::string> drop;                             // joints to drop (names after renames)

  [[nodiscard]] bool empty() const;
};

struct EditedSkeleton {
  Skeleton skeleton;
  // For each DoF of the edited skeleton, the DoF of the original it takes its value from (a folded
  // joint's DoFs are copied into each child that takes them, so a source may appear several times).
  std::vector<std::uint32_t> dof_source;
  std::size_t source_dof_count = 0;  // the original's DoF count: the row length edited_frames reads
};

// Applies the edits to a skeleton (see the top of this file); the original is not changed. Throws
// InputError with every problem found in the first step that has any.
//
//   JointEdits edits;
//   edits.strip_prefix = "mixamorig:";
//   edits.drop = {"Spine1"};
//   const EditedSkeleton edited = edit_joints(document.skeleton, edits);
[[nodiscard]] EditedSkeleton edit_joints(const Skeleton& skeleton, const JointEdits& edits);

// Φ of the original skeleton for `count` frames (count × the original's DoF count values, frame-
// major) → Φ of the edited skeleton, into out (resized to count × the edited DoF count). A gather,
// frame by frame, so that a stream can apply it one block of frames at a time. Throws
// std::invalid_argument when `original` holds fewer values than count frames need.
void edited_frames(const EditedSkeleton& edited, std::span<const double> original, std::size_t count,
                   FrameValues& out);

}  // namespace posec
