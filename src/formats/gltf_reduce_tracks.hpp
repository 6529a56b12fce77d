// The glTF writer's keyframe reduction (--optimize): of each sampled track, the frames kept as keys,
// so that at every frame of the clip every joint's world position, and every point of a shell
// around it, played back as a glTF player interpolates (LINEAR: lerp, slerp for rotations), stays
// within the tolerance of the track-per-frame animation.
//
// The tolerance is spent down the node tree: a track's error moves the points below its node by at
// most its error times its lever (a rotation: the angle times the farthest point below the node; a
// translation: the distance times the parent's scale; a scale: the relative change times the lever),
// and the errors of the tracks on a path from a root add up, at worst linearly, more often as a
// random walk: each track starts with the tolerance over the square root of the most varying
// tracks on a path through its node (as ozz-animation derives a joint's tolerance from its
// descendants), the verification below catching where the errors do line up. On
// cmu_12_01_walk.bvh at 1 mm that start gave 125.0 KB; the tolerance itself 126.5 KB, half of it
// 126.5 KB (more tightening rounds), the tolerance over the count (the linear worst case) 204.5 KB. Each track's keys are chosen by splitting at the worst frame
// (Douglas–Peucker on the track's own error), every removed frame checked against the segment that
// replaces it; a track whose keys would take more bytes than every frame keeps every frame, on
// the clip's shared input. A forward greedy choice (from each key the farthest next key that
// holds, found by galloping and bisection) chose the keys of the 100 MB clip 2.6 times as fast,
// but took 2.3 % more bytes over ../shared/data/bvh at 1 mm (0.4 % with 16-bit rotations and
// meshopt): not kept. Keys every s-th frame (the longest step that holds, tracks of one step
// sharing their times) where they cost fewer bytes were tried: 0.01 % smaller over
// ../shared/data/bvh at 1 mm, not kept. Then the whole skeleton is played back at every frame and measured in world space;
// where a point is off by more than the tolerance, the tracks above it that move it most get a key
// at the worst frame of each run of such frames (iterative worst-error insertion, in world space),
// and only the frames between their keys around it are played again. Where that has not settled
// after 16 rounds, the shares of the tracks above such points are halved and their keys chosen
// again (after 8 rounds of that they keep every frame). Tracks of much the same keys share one
// input (gltf_shared_inputs).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/gltf_write_nodes.hpp"
#include "formats/gltf_write_tracks.hpp"

namespace posec::gltf_write {

struct ReductionOptions {
  double tolerance = 1e-3;     // metres (glTF space)
  double shell_radius = 0.1;   // metres: points this far along each joint's axes count too
  // Rotations stored as normalised integers of 16 (shorts) or 8 (bytes) bits, 0: floats; with
  // meshopt_filters, through meshopt's QUATERNION filter at 4 to 16 bits. The keys are then chosen,
  // and verified, on the values a player decodes from them.
  int rotation_bits = 0;
  // The file is meshopt-compressed: translations go through its EXPONENTIAL filter too, rounded to
  // a sixteenth of the tolerance in world space, and quantised rotations through QUATERNION.
  bool meshopt_filters = false;
  // Tracks stored as floats may take CUBICSPLINE keys where they take fewer bytes (gltf_cubic_fit).
  bool cubic = false;
  unsigned threads = 1;  // the verification's
};

// Per node, per path (translation, rotation, scale): the frames kept as keys, in order, the first
// and the last always; empty for a track that does not vary, or that is left at its node's rest
// value (within its share of the tolerance at every frame) and gets no channel.
struct ReducedClip {
  std::vector<std::array<std::vector<std::uint32_t>, 3>> keys;
  // Per node, per path: a CUBICSPLINE track's tangents, per key its in-tangent then its out-tangent
  // (per second, as glTF stores them); empty for a LINEAR track.
  std::vector<std::array<std::vector<float>, 3>> tangents;
  double max_error = 0.0;    // the largest world-space distance found in the verification
  std::size_t kept = 0;      // keys kept over all varying tracks
  std::size_t sampled = 0;   // frames × varying tracks
  unsigned rounds = 0;       // verifications run
};

// With rotation_bits, fills each varying rotation track's `quantized` (every frame), and with
// meshopt_filters each translation track's `encoded`. Throws InputError when the quantised values
// alone put a joint farther than the tolerance.
[[nodiscard]] ReducedClip reduce_clip(const NodeTree& tree, ClipTracks& tracks, const ReductionOptions& options);

// A default shell radius: a tenth of the bind pose's height (its extent along glTF's up axis, y),
// or of its largest extent when it is flat, or 1 cm for a single point.
[[nodiscard]] double default_shell_radius(const NodeTree& tree);

}  // namespace posec::gltf_write
