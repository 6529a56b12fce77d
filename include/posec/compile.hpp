// The pipeline as library calls: read (skeleton, clips) → FK → write, for `compile` and `convert`.
#pragma once

#include <string>
#include <vector>

#include "posec/bvh.hpp"
#include "posec/error.hpp"
#include "posec/gltf.hpp"
#include "posec/limits.hpp"
#include "posec/pose_reader.hpp"
#include "posec/world_csv.hpp"

namespace posec {

enum class InputFormat { SkeletonJson, Bvh, Gltf };
enum class OutputFormat { WorldCsv, Bvh, SkeletonJson, Glb, Gltf };

struct ReadOptions {
  BvhReadOptions bvh;
  GltfReadOptions gltf;
  PoseReadOptions pose;
  LimitPolicy limits = LimitPolicy::Clamp;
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
};

// Writes the scene's clip in the chosen format. Throws InputError; writes nothing on error.
void write_scene(const Scene& scene, const WriteOptions& options);

struct CompileOptions {
  std::string skeleton_path;
  std::vector<std::string> pose_paths;
  ReadOptions read;
  WriteOptions write;
};

// load_scene then write_scene, after refusing any output that is also an input.
void compile(const CompileOptions& options);

// Loads a skeleton file (posec JSON) by path ("-": standard input).
[[nodiscard]] Skeleton load_skeleton(const std::string& path);

[[nodiscard]] InputFormat detect_input_format(const std::string& path, std::string_view text);
[[nodiscard]] OutputFormat resolve_output_format(const std::string& path,
                                                 const std::string& explicit_format);

}  // namespace posec
