// The glTF writer's animations: every node's translation, rotation and scale sampled at every frame
// of a clip (a whole clip or a feed, a block of frames at a time, joints spread over workers),
// channels that never leave their rest value dropped, and each clip's samplers and channels.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "formats/gltf_joint_space.hpp"
#include "formats/gltf_write_document.hpp"
#include "formats/gltf_write_nodes.hpp"
#include "posec/formats/gltf.hpp"

namespace posec::gltf_write {

struct ReducedClip;

// One animated property of a node; `varying` once it has left the rest value (or always, with
// --keep-constant), and only then are its values stored.
struct Track {
  bool varying = false;
  std::vector<float> values;
  // A rotation quantised to normalised integers (--quantize-rotations): 16 bits as shorts, 8 as
  // bytes (in the low byte of each short until written); empty otherwise.
  std::vector<std::int16_t> quantized;
  std::vector<std::int8_t> narrow;  // 8-bit rotations as written
  int bits = 0;
  // With --compress meshopt, the EXT_meshopt_compression filter a reduced track is stored for:
  // "QUATERNION" (a rotation, its shorts in `quantized`) or "EXPONENTIAL" (a translation, its
  // words in `encoded`); null: none.
  const char* filter = nullptr;
  std::vector<std::uint32_t> encoded;
  // A reduced CUBICSPLINE track's output: per key its in-tangent, value and out-tangent.
  std::vector<float> cubic;
};

struct NodeTracks {
  Track translation;  // frames × 3
  Track rotation;     // frames × 4
  Track scale;        // frames × 3
};

// One clip's tracks and frame times, kept alive until the document is written.
struct ClipTracks {
  std::vector<NodeTracks> nodes;  // per node
  std::vector<float> times;       // per frame, in seconds
  std::deque<std::vector<float>> key_times;  // a reduced clip's inputs (a deque: they must not move)
};

// Per joint, which of its tracks cannot move, so that they are not even compared with the rest
// value: all of a joint no DoF drives (a BVH End Site, a fixed joint), and the translation (scale)
// of a T·R·S joint that no DoF translates (scales). All false with --keep-constant.
struct UndrivenTracks {
  std::vector<bool> still;
  std::vector<bool> fixed_translation;
  std::vector<bool> fixed_scale;
};

[[nodiscard]] UndrivenTracks undriven_tracks(const Skeleton& skeleton, bool keep_constant);

// The number of workers that sample a clip: --threads (0: one per hardware thread), at most one
// per joint.
[[nodiscard]] unsigned track_workers(unsigned threads, std::size_t joints);

// Samples every frame of `clip` into `out` (its frames in order, a feed read once). Reports
// progress through options.progress. Rethrows what reading or sampling throws.
void track_clip(const GltfClip& clip, const JointSpace& joints, const NodeTree& tree, const UndrivenTracks& undriven,
                const GltfWriteOptions& options, unsigned workers, ClipTracks& out);

// Adds the clip's time and track accessors to `data` and returns its animation's JSON. A clip with
// no varying track keeps the first joint's rotation, as a glTF animation needs a channel.
// With `reduced`, each track keeps only its keys, over an input of their times (tracks with the
// same keys share one).
[[nodiscard]] ordered_json animation_json(const GltfClip& clip, const NodeTree& tree, ClipTracks& tracks,
                                          BinaryData& data, const ReducedClip* reduced = nullptr);

}  // namespace posec::gltf_write
