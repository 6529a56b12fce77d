// Human- and machine-readable descriptions of a skeleton, for `posec info`.
#pragma once

#include <string>

#include <optional>

#include "posec/formats/gltf_facts.hpp"
#include "posec/model/clip.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

// What `info` says of an input beyond its skeleton: its own clip, and what a glTF holds.
struct ClipFacts {
  std::string name;
  std::size_t frames = 0;
  FrameRate rate = FrameRate::per_second(30.0);
  // Seconds from the first frame to the last.
  [[nodiscard]] double duration() const { return frames == 0 ? 0.0 : rate.time(frames - 1); }
};
struct InputFacts {
  std::optional<ClipFacts> clip;  // none for a skeleton alone (whose clip is its rest pose)
  std::optional<GltfFacts> gltf;
};

// A joint's local matrix in words, e.g. "L = T(offset)·Rz(rz)·Ry(ry)·Rx(rx)".
[[nodiscard]] std::string describe_local_product(const Skeleton& skeleton, std::size_t joint);

// The joint tree (indented), the Φ layout and every joint's product, as text.
[[nodiscard]] std::string describe_skeleton_text(const Skeleton& skeleton, const std::string& source,
                                                 const InputFacts& facts = {});
// The same as a JSON document.
[[nodiscard]] std::string describe_skeleton_json(const Skeleton& skeleton, const std::string& source,
                                                 const InputFacts& facts = {});

}  // namespace posec

#include "posec/pipeline/compile.hpp"

namespace posec {

struct InputDescription {
  Skeleton skeleton;  // after the options' joint edits
  InputFacts facts;
};

// Reads a skeleton input for `info`: its skeleton, and its own clip through the options' adapters,
// counted as it is read (never held); for a glTF, what the file holds.
[[nodiscard]] InputDescription describe_input(const CompileOptions& options);

}  // namespace posec
