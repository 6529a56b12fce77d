// The keyframe reduction's shared inputs: tracks of much the same keys get their union and one
// input; tracks of unlike keys keep their own; the bytes decide, as the costs given say.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "formats/gltf_shared_inputs.hpp"

namespace {

using posec::gltf_write::KeyCosts;
using posec::gltf_write::KeyedTrack;
using posec::gltf_write::share_inputs;
using Keys = std::vector<std::uint32_t>;

TEST(SharedInputs, AlikeKeysShareTheirUnion) {
  // 100 frames; two tracks keep every tenth frame, one of them frame 55 too: one input of 12 keys
  // costs 160 + 12·(4 + 16) = 400 bytes, two cost 2·160 + 11·20 + 12·20 = 780.
  Keys a = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 99};
  Keys b = {0, 10, 20, 30, 40, 50, 55, 60, 70, 80, 90, 99};
  std::vector<KeyedTrack> tracks = {{&a, 8.0}, {&b, 8.0}};
  share_inputs(tracks, 100, KeyCosts{4.0, 160.0});
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, (Keys{0, 10, 20, 30, 40, 50, 55, 60, 70, 80, 90, 99}));
}

TEST(SharedInputs, UnlikeKeysKeepTheirOwn) {
  // Keys on even frames and on odd frames: the union doubles each track's values, for more than an
  // input's JSON saves.
  Keys even, odd;
  for (std::uint32_t f = 0; f < 1000; f += 2) even.push_back(f), odd.push_back(f + 1);
  const Keys even_before = even, odd_before = odd;
  std::vector<KeyedTrack> tracks = {{&even, 8.0}, {&odd, 8.0}};
  share_inputs(tracks, 1001, KeyCosts{4.0, 160.0});
  EXPECT_EQ(even, even_before);
  EXPECT_EQ(odd, odd_before);
}

TEST(SharedInputs, MergesTheMostSavingPairFirst) {
  // a and b differ by one key, c by many from both: a and b merge; c, whose union with them would
  // add 40 keys to each of three tracks, stays alone.
  Keys a = {0, 50, 99}, b = {0, 50, 70, 99}, c;
  for (std::uint32_t f = 0; f < 100; f += 2) c.push_back(f);
  c.push_back(99);
  const Keys c_before = c;
  std::vector<KeyedTrack> tracks = {{&a, 8.0}, {&b, 8.0}, {&c, 8.0}};
  share_inputs(tracks, 100, KeyCosts{4.0, 160.0});
  EXPECT_EQ(a, (Keys{0, 50, 70, 99}));
  EXPECT_EQ(b, a);
  EXPECT_EQ(c, c_before);
}

TEST(SharedInputs, TracksOfTheSameKeysAreOneGroupAlready) {
  Keys a = {0, 3, 9}, b = {0, 3, 9};
  std::vector<KeyedTrack> tracks = {{&a, 8.0}, {&b, 8.0}};
  share_inputs(tracks, 10, KeyCosts{4.0, 160.0});
  EXPECT_EQ(a, (Keys{0, 3, 9}));
  EXPECT_EQ(b, (Keys{0, 3, 9}));
}

}  // namespace
