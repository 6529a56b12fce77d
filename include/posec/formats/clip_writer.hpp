// Writers: each takes a skeleton and its clips as frame sources and pulls their frames. What a
// writer needs (clips whole, or a rate before the first frame) it declares; the pipeline decides
// from that alone whether a clip is held in memory.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "posec/base/error.hpp"
#include "posec/base/units.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/picture.hpp"
#include "posec/formats/world_csv.hpp"
#include "posec/model/frame_source.hpp"

namespace posec {

struct WriteOptions {
  std::string output_path;    // "-" for standard output
  std::string output_format;  // a format table name ("csv", "glb", …); empty: from the extension
  WorldCsvOptions csv;
  BvhWriteOptions bvh;
  GltfWriteOptions gltf;
  PictureOptions picture;
  std::string clip_name;      // the name of the one clip, where a format names clips (glTF)
  std::string poses_path;     // skeleton JSON output: the clip goes to this pose file (.csv or .json)
  unsigned threads = 0;       // 0: one per core
  std::optional<LengthUnit> length_unit;  // lengths converted to this unit before writing
  // A format that carries no unit (BVH) is written in this one unless length_unit says otherwise,
  // the unit posec reads it in, so that what posec writes reads back as it was meant.
  LengthUnit bvh_units = LengthUnit::Centimetre;
  // Called now and then while a long clip is written: frames done, frames in all.
  std::function<void(std::size_t, std::size_t)> progress;
  Warnings warnings;  // what the output cannot keep of the input
};

// One clip for a writer: its frames as a source, or whole when the writer asked for that.
struct WriterClip {
  std::string name;
  FrameSource* frames = nullptr;
  // Set when the clip is in memory: the writer's needs made the pipeline hold it, or its reader
  // read it whole. A writer that streams may then read it in place rather than pull copies.
  const Clip* whole = nullptr;
};

class ClipWriter {
 public:
  virtual ~ClipWriter() = default;
  // Whether the writer needs every clip whole before it writes (random access, a count first).
  [[nodiscard]] virtual bool needs_whole_clips(const Skeleton& skeleton) const = 0;
  // Whether it needs whole clips whatever the skeleton: then a reader gains nothing by parsing
  // ahead on a thread of its own, except to keep a very long text from being held too.
  [[nodiscard]] virtual bool always_needs_whole_clips() const { return false; }
  // Whether it must know a clip's rate before its first frame (it writes times as it goes).
  [[nodiscard]] virtual bool needs_rate_first() const { return false; }
  // How many clips one output holds.
  [[nodiscard]] virtual std::size_t max_clips() const { return 1; }
  // Whether it reads frames at all (a skeleton alone needs none).
  [[nodiscard]] virtual bool reads_frames() const { return true; }
  // The unit the format writes lengths in when none is asked for; empty: the skeleton's own.
  [[nodiscard]] virtual std::optional<LengthUnit> default_length_unit() const { return std::nullopt; }
  // How many threads its own parallel work may use (FK, formatting); the pipeline sets it.
  virtual void set_threads(unsigned threads) = 0;
  // Writes everything, or nothing (outputs go to temporary files renamed at the end).
  virtual void write(const Skeleton& skeleton, std::span<const WriterClip> clips) = 0;
};

}  // namespace posec
