// The format table: every format posec reads or writes, with how to recognise it, how to open it
// as a frame source and how to make its writer. Commands, help texts, the sniffing rule and
// `posec formats` (which the shell completion reads) all go through it.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "posec/formats/clip_writer.hpp"
#include "posec/formats/formats.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/read_options.hpp"
#include "posec/model/frame_source.hpp"

namespace posec {

// A skeleton input opened: its skeleton and its own clip (a BVH's motion, a glTF animation, a
// skeleton's rest pose as one frame) as a frame source.
struct OpenedInput {
  std::unique_ptr<FrameSource> frames;
  std::string clip_name;    // a name for the clip: its file's name up to the first dot, or "rest"
  std::string euler_order;  // a BVH's rotation order, else empty
  std::vector<std::string> files_read;  // the input and any file it refers to (a .gltf's .bin)
  bool rest_pose = false;   // the clip is the rest pose (the input has no motion of its own)
  bool resampled = false;   // already at ReadOptions::gltf.resample's rate (a glTF's own samplers)
  // The input's skinned mesh, when its reader was asked for it (a glTF's, GltfReadOptions::read_mesh).
  std::shared_ptr<const SkinnedMesh> mesh;
};

using OpenSkeletonInput = OpenedInput (*)(InputStream& input, std::string head, const ReadOptions& options);
using OpenPoseInput = std::unique_ptr<FrameSource> (*)(InputStream& input, std::string head,
                                                       const Skeleton& skeleton, const ReadOptions& options);
using MakeWriter = std::unique_ptr<ClipWriter> (*)(const WriteOptions& options);

// What `validate` checks a file with: every problem the reader can go on past goes to `problems`
// (the others are thrown); a pose file is checked against `skeleton` when there is one.
struct CheckOptions {
  const Skeleton* skeleton = nullptr;
  ReadOptions read;
  ProblemList* problems = nullptr;
};
using CheckFile = void (*)(InputStream& input, std::string head, const CheckOptions& options);

struct FormatEntry {
  FileKind kind;
  std::string_view name;         // --to's name and the written extension ("" when not written)
  std::string_view what;         // "a BVH file", for messages
  std::string_view help;         // what --help says of it as an output
  // Extensions that name this kind when the bytes do not tell (longest match wins).
  std::span<const std::string_view> read_extensions;
  std::optional<OutputFormat> output;  // set when posec writes it
  OpenSkeletonInput open_skeleton = nullptr;  // set when it is a skeleton input
  OpenPoseInput open_poses = nullptr;         // set when it is a pose file
  MakeWriter make_writer = nullptr;           // set when posec writes it
  CheckFile check = nullptr;                  // reads it whole for validate, keeping nothing
};

[[nodiscard]] std::span<const FormatEntry> format_table();
[[nodiscard]] const FormatEntry& format_entry(FileKind kind);
[[nodiscard]] const FormatEntry& format_entry(OutputFormat format);

// Opens a skeleton input whose first bytes `head` have been read, as what its bytes say; another
// kind of file is refused with what it is and what was expected.
[[nodiscard]] OpenedInput open_skeleton_input(InputStream& input, std::string head, const ReadOptions& options);
// Opens a pose file for `skeleton`; another kind of file is refused the same way.
[[nodiscard]] std::unique_ptr<FrameSource> open_pose_input(InputStream& input, std::string head,
                                                           const Skeleton& skeleton, const ReadOptions& options);
// The writer for these options (the format from the output's name, or output_format).
[[nodiscard]] std::unique_ptr<ClipWriter> make_writer(const WriteOptions& options);

// The opening functions and writers the table names, one pair a format (each in its format's
// files).
[[nodiscard]] OpenedInput open_bvh_input(InputStream& input, std::string head, const ReadOptions& options);
[[nodiscard]] OpenedInput open_gltf_input(InputStream& input, std::string head, const ReadOptions& options);
[[nodiscard]] OpenedInput open_skeleton_json_input(InputStream& input, std::string head, const ReadOptions& options);
[[nodiscard]] std::unique_ptr<FrameSource> open_pose_file(InputStream& input, std::string head,
                                                          const Skeleton& skeleton, const ReadOptions& options);
[[nodiscard]] std::unique_ptr<ClipWriter> make_world_csv_writer(const WriteOptions& options);
[[nodiscard]] std::unique_ptr<ClipWriter> make_picture_writer(const WriteOptions& options);
[[nodiscard]] std::unique_ptr<ClipWriter> make_bvh_writer(const WriteOptions& options);
[[nodiscard]] std::unique_ptr<ClipWriter> make_skeleton_json_writer(const WriteOptions& options);
[[nodiscard]] std::unique_ptr<ClipWriter> make_gltf_writer(const WriteOptions& options);
void check_bvh_file(InputStream& input, std::string head, const CheckOptions& options);
void check_gltf_file(InputStream& input, std::string head, const CheckOptions& options);
void check_skeleton_json_file(InputStream& input, std::string head, const CheckOptions& options);
void check_pose_json_file(InputStream& input, std::string head, const CheckOptions& options);
void check_pose_csv_file(InputStream& input, std::string head, const CheckOptions& options);
void check_world_csv_file(InputStream& input, std::string head, const CheckOptions& options);

// A clip's name from its file: the name up to the first dot ("walk" for clips/walk.pose.json).
[[nodiscard]] std::string clip_name_of(const std::string& display_name);

}  // namespace posec
