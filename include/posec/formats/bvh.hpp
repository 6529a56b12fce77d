// BVH (Biovision Hierarchy): a reader of the whole format as exporters write it, and a writer.
//
// A BVH joint becomes a posec custom joint whose channels are the BVH channels: rotation channels
// multiply in the listed order (R = R_c1 · R_c2 · …, degrees in the file), and position channels form
// the joint's local translation, applied before the rotations.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "posec/model/clip.hpp"
#include "posec/base/error.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

enum class BvhPositionMode {
  Replace,  // a position channel replaces that component of OFFSET (Blender, assimp)
  Add,      // a position channel is added to OFFSET (three.js's BVHLoader)
};

struct BvhReadOptions {
  BvhPositionMode position = BvhPositionMode::Replace;
  bool end_sites = true;            // keep End Sites as fixed joints named <parent>_end
  LengthUnit units = LengthUnit::Centimetre;  // BVH carries none; this labels them
  bool trust_frame_data = false;    // a Frames: count that disagrees with the data is a warning
  // When set (validate), a motion line's error, and a Frames: count that disagrees, go here and the
  // reading goes on; errors in the hierarchy still end it.
  ProblemList* keep_going = nullptr;
  // Threads that parse the motion lines (0: one per core): the same values and errors for any.
  // Each takes a piece of whole lines of about `piece_bytes` (0: from 64 KiB to 1 MiB, by the text
  // at hand); a text shorter than two pieces is parsed on the calling thread. Tests make pieces
  // small, so that short texts are split too.
  unsigned threads = 1;
  std::size_t piece_bytes = 0;
};

struct BvhDocument {
  Skeleton skeleton;
  Clip clip;                 // the MOTION block, its numbers as written (degrees, the file's lengths)
  std::string euler_order;   // the rotation order most joints use, e.g. "zxy" (empty: none)
  double declared_frames = 0;  // the "Frames:" line's count
};

// Reads a whole BVH file. Throws InputError (FILE:LINE:COL) for broken files.
[[nodiscard]] BvhDocument read_bvh(std::string_view text, const std::string& source,
                                   const BvhReadOptions& options, const Warnings& warnings);

class BvhFrameSink;  // formats/bvh_frame_sink.hpp: the reader's own interface for its frames

// Reads a BVH from a stream whose first bytes, `head`, have already been read from it, a piece at a
// time: memory holds the motion array (or, with a sink, a piece of it), not the file's text. With
// a sink, the frames go to it and the returned clip has none. The frame-count checks come at the
// end, so a sink must discard what it made when this throws.
[[nodiscard]] BvhDocument read_bvh(InputStream& input, std::string head, const BvhReadOptions& options,
                                   const Warnings& warnings, BvhFrameSink* sink = nullptr);

struct BvhWriteOptions {
  // Rotation channels for joints whose rotation is not already a list of BVH channels (ball
  // quaternion, hinge about another axis, screw): the letters of the CHANNELS line, e.g. "zxy"
  // writes "Zrotation Xrotation Yrotation" (R = Rz·Rx·Ry). Empty: "zxy".
  std::string euler_order;
  // Every joint's rotation in euler_order, BVH channels in another order re-expressed through the
  // rotation matrix (exact up to rounding), as --euler-order asks; else only those that need it.
  bool reexpress = false;
  int precision = 0;  // significant digits; 0: shortest round-trip
  std::function<void(std::size_t, std::size_t)> progress;  // frames done, frames in all
};

// Writes skeleton and clip as BVH. Throws InputError naming the joint when a joint cannot be
// represented (scale, shear, volume).
void write_bvh(OutputFile& out, const Skeleton& skeleton, const Clip& clip,
               const BvhWriteOptions& options);

}  // namespace posec
