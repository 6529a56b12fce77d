// The BVH reader's push interface for its motion, some whole frames at a time: what the read-ahead
// frame source (bvh_source.cpp) and validate's discarding reader build on. Everything else pulls
// frames from a FrameSource.
#pragma once

#include <span>
#include <vector>

#include "posec/formats/bvh.hpp"

namespace posec {

// Takes a BVH's motion while it is read, some whole frames at a time, so that a long clip need not be
// held in memory.
class BvhFrameSink {
 public:
  virtual ~BvhFrameSink() = default;
  // Once, before any frame: the document's skeleton, euler_order, and its clip's fps and dof_count.
  virtual void begin(const BvhDocument& document) = 0;
  // The next `count` frames of the clip: count × dof_count values, Φ order, as written.
  virtual void frames(std::span<const double> values, std::size_t count) = 0;
  // The same, as the vector the reader parsed them into: its first value_count values (it may be
  // longer). A sink that keeps the frames may take the vector and leave another in its place (of
  // any size) for the reader to parse into next, instead of copying. By default, frames().
  virtual void take_frames(FrameValues& values, std::size_t value_count, std::size_t count) {
    frames({values.data(), value_count}, count);
  }
  // How many of the reader's `most` threads to parse the next piece of text on: one when the sink
  // has frames waiting for its consumer (parsing faster would only compete with it for the
  // cores), all of them when the consumer waits for the reader. By default, all.
  virtual unsigned parse_threads(unsigned most) { return most; }
};

}  // namespace posec
