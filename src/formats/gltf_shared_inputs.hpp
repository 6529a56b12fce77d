// The keyframe reduction's inputs: each distinct set of keys costs an input (its times, and the JSON
// of its accessor), so tracks whose keys are much alike are given the union of their keys and share
// one. A track given more keys is played through more of its own frames: the verification that
// follows measures what that changes, as it does everything else.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace posec::gltf_write {

// What a key costs, in bytes (estimates: the choice only compares them).
struct KeyCosts {
  double time = 4.0;     // a time of an input
  double input = 160.0;  // an input's accessor JSON, and its sampler's share of it
};

struct KeyedTrack {
  std::vector<std::uint32_t>* keys = nullptr;  // in order; replaced by the union of its group's
  double value_bytes = 0.0;                    // a value's bytes at one key
};

// Groups the tracks (each of at least one key, over frames [0, frames)) greedily: the two groups
// whose merging saves the most bytes, until no merging saves any; then gives every track its
// group's union. Deterministic: ties go to the lowest pair of groups, which are kept in the order
// of their first track. Merges nothing past `most_groups` distinct sets (the pairs grow as their
// square).
void share_inputs(std::vector<KeyedTrack>& tracks, std::size_t frames, const KeyCosts& costs,
                  std::size_t most_groups = 256);

}  // namespace posec::gltf_write
