// How inputs are read, per format; what happens to their clips afterwards is the pipeline's
// (posec/pipeline/clip_options.hpp).
#pragma once

#include <cstdint>

#include "posec/base/error.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/pose_reader.hpp"

namespace posec {

struct ReadOptions {
  BvhReadOptions bvh;
  GltfReadOptions gltf;
  PoseReadOptions pose;
  Warnings warnings;
  // The threads a run's reading may use (0: one per core): a long BVH is parsed on a thread of its
  // own, a few blocks ahead of its consumer, and on more while the consumer waits for it; a pose
  // CSV's or a world CSV's rows are parsed on them all. Warnings may then come from another thread.
  unsigned threads = 0;
  // A BVH at least this long is parsed ahead when more than one thread may run (one of 64 MiB or
  // more always is, so that its motion is never held whole).
  std::uint64_t read_ahead_from_bytes = std::uint64_t{1} << 20;
};

}  // namespace posec
