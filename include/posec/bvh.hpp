// BVH (Biovision Hierarchy): a reader of the whole format as exporters write it, and a writer.
//
// A BVH joint becomes a posec custom joint whose channels are the BVH channels: rotation channels
// multiply in the listed order (R = R_c1 · R_c2 · …, degrees in the file), and position channels form
// the joint's local translation, applied before the rotations.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "posec/clip.hpp"
#include "posec/error.hpp"
#include "posec/output_file.hpp"
#include "posec/skeleton.hpp"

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
};

struct BvhDocument {
  Skeleton skeleton;
  Clip clip;                 // the MOTION block, internal units (radians)
  std::string euler_order;   // the rotation order most joints use, e.g. "zxy" (empty: none)
};

// Reads a whole BVH file. Throws InputError (FILE:LINE:COL) for broken files.
[[nodiscard]] BvhDocument read_bvh(std::string_view text, const std::string& source,
                                   const BvhReadOptions& options, const Warnings& warnings);

struct BvhWriteOptions {
  // Rotation channels for joints whose rotation is not already a list of BVH channels (ball
  // quaternion, hinge about another axis, screw): the letters of the CHANNELS line, e.g. "zxy"
  // writes "Zrotation Xrotation Yrotation" (R = Rz·Rx·Ry). Empty: "zxy".
  std::string euler_order;
  int precision = 0;  // significant digits; 0: shortest round-trip
  std::function<void(std::size_t, std::size_t)> progress;  // frames done, frames in all
};

// Writes skeleton and clip as BVH. Throws InputError naming the joint when a joint cannot be
// represented (scale, shear, volume).
void write_bvh(OutputFile& out, const Skeleton& skeleton, const Clip& clip,
               const BvhWriteOptions& options);

}  // namespace posec
