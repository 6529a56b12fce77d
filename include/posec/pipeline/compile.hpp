// The pipeline as library calls: read (skeleton, clips) → FK → write, for `compile` and `convert`.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "posec/formats/bvh.hpp"
#include "posec/base/error.hpp"
#include "posec/formats/formats.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/input.hpp"
#include "posec/model/limits.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/world_csv.hpp"

namespace posec {


struct ReadOptions {
  BvhReadOptions bvh;
  GltfReadOptions gltf;
  PoseReadOptions pose;  // its fps_override is --fps: the frames relabelled, whatever the input
  LimitPolicy limits = LimitPolicy::Clamp;
  // --resample: every clip resampled at this rate (a glTF by its own samplers, other inputs by
  // resample_clip), before --fps relabels it.
  std::optional<double> resample_fps;
  Warnings warnings;
};

// A skeleton and the clips to evaluate on it, as read.
struct Scene {
  Skeleton skeleton;
  std::vector<Clip> clips;
  std::vector<std::string> clip_sources;  // the file each clip came from
  std::vector<std::string> clip_names;    // a name for each clip: its file's name up to the first dot
  std::string euler_order;                // a BVH source's rotation order, else empty
  std::vector<std::string> files_read;
};

// Reads the skeleton (posec JSON or BVH) and the pose files. Without pose files the clip is a BVH's
// own motion, or the rest pose as one frame. Limits are applied to every clip.
[[nodiscard]] Scene load_scene(const std::string& skeleton_path,
                               const std::vector<std::string>& pose_paths,
                               const ReadOptions& options);

struct WriteOptions {
  std::string output_path;    // "-" for standard output
  std::string output_format;  // "csv", "bvh", "json", "glb", "gltf"; empty: from the extension
  WorldCsvOptions csv;
  BvhWriteOptions bvh;
  GltfWriteOptions gltf;
  std::string clip_name;      // glTF: the animation's name when there is one clip
  std::string poses_path;     // skeleton JSON output: also write the clip here (.csv or .json)
  unsigned threads = 0;
  std::optional<LengthUnit> length_unit;  // convert lengths to this unit before writing
  // Without length_unit, a BVH is written in the unit posec reads BVH in (BvhReadOptions::units),
  // so that what posec writes reads back as it was meant.
  LengthUnit bvh_units = LengthUnit::Centimetre;
  // Called now and then while a long clip is written: frames done, frames in all.
  std::function<void(std::size_t, std::size_t)> progress;
  Warnings warnings;  // what the output cannot keep of the input
};

// Writes the scene's clip in the chosen format. Throws InputError; writes nothing on error.
void write_scene(const Scene& scene, const WriteOptions& options);

// The same, for a skeleton input already opened, whose first bytes `head` have been read from it
// (to tell its format, say).
[[nodiscard]] Scene load_scene(InputStream& skeleton, std::string head,
                               const std::vector<std::string>& pose_paths, const ReadOptions& options);

// BVH → world CSV without holding the clip: the motion goes through FK to the output as it is read,
// so memory stays the same for any clip length, and the bytes are those write_scene writes. `input`
// is a BVH whose first bytes `head` have been read from it. Throws InputError, writing nothing.
void stream_bvh_to_world_csv(InputStream& input, std::string head, const ReadOptions& read,
                             const WriteOptions& write);

// BVH → glTF/GLB with the motion never held whole: the reader runs a few pieces ahead of the
// writer, which keeps only the tracks it writes. The bytes are those write_scene writes. Needs the
// rest pose as bind pose (no --bind-frame). Here and in stream_bvh_to_world_csv the reader runs on
// a thread of its own, so ReadOptions::warnings is called from that thread: it must be safe to call
// while the caller's thread runs (the write's progress callback, say).
void stream_bvh_to_gltf(InputStream& input, std::string head, const ReadOptions& read,
                        const WriteOptions& write);

// Pose files → glTF/GLB, one animation each, with no clip ever held whole: each file is parsed as
// its animation is written, limits applied on the way. The bytes are those write_scene writes. The
// skeleton must be gltf_streamable, and --bind-frame is not taken (the rest pose binds).
void stream_poses_to_gltf(const Skeleton& skeleton, const std::vector<std::string>& pose_paths,
                          const ReadOptions& read, const WriteOptions& write);

struct CompileOptions {
  std::string skeleton_path;
  std::vector<std::string> pose_paths;
  ReadOptions read;
  WriteOptions write;
  std::string depfile;  // a Make/Ninja depfile: the outputs depend on every file the run read
};

// load_scene then write_scene, after refusing any output that is also an input; then the depfile.
void compile(const CompileOptions& options);

// The files write_scene writes for these options (the output, a .gltf's .bin, --poses).
[[nodiscard]] std::vector<std::string> output_files(const WriteOptions& options);

// A Make/Ninja depfile rule: "targets: prerequisites", with the escapes both tools read.
[[nodiscard]] std::string depfile_text(const std::vector<std::string>& targets,
                                       const std::vector<std::string>& prerequisites);

// Loads a skeleton file (posec JSON) by path ("-": standard input).
[[nodiscard]] Skeleton load_skeleton(const std::string& path);


}  // namespace posec
