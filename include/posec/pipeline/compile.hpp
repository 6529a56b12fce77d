// The pipeline as library calls: open the inputs as frame sources, wrap them in the adapters the
// options ask for, and let the output's writer pull their frames; for `compile` and `convert`.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/formats/clip_writer.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/read_options.hpp"
#include "posec/model/joint_edits.hpp"
#include "posec/model/limits.hpp"
#include "posec/pipeline/adapters.hpp"

namespace posec {

// What happens to every clip between its reader and its writer, in this order: limits, joint
// edits, the frame range, resampling, relabelling, and the writer's length unit.
struct ClipOptions {
  LimitPolicy limits = LimitPolicy::Clamp;
  JointEdits joints;
  FrameRange range;
  // Every clip resampled at this rate (a glTF by its own samplers, other inputs by resample_clip),
  // before `fps` relabels it.
  std::optional<double> resample_fps;
  std::optional<double> fps;  // the frames relabelled at this rate, whatever the input says
};

struct CompileOptions {
  std::string skeleton_path;            // a skeleton input: posec JSON, BVH or glTF
  std::vector<std::string> pose_paths;  // its pose files, a clip each; none: the input's own clip
  // More skeleton inputs whose own clips are written with the first's into one output (several
  // BVH clips into one GLB): their skeletons must be the first's.
  std::vector<std::string> more_inputs;
  ReadOptions read;
  ClipOptions clip;
  WriteOptions write;
  std::string depfile;  // a Make/Ninja depfile: the outputs depend on every file the run read
  // Hold every clip whole before writing, even where the writer would pull it block by block: the
  // bytes are the same either way, which is what tests and benchmarks compare.
  bool hold_whole = false;
};

// The clips of a run, opened and adapted, ready for a writer to pull.
struct OpenedClips {
  // First, so that they go last: a reader parsing ahead reads its stream until it is stopped.
  std::vector<std::unique_ptr<InputStream>> streams;
  std::shared_ptr<const ReadOptions> read;  // what the pose files are opened with, when first read
  std::vector<OpenedInput> inputs;  // the skeleton inputs (they own what the pose files read for)
  std::vector<std::unique_ptr<FrameSource>> clips;
  std::vector<std::string> names;   // a name for each clip
  std::vector<std::string> files_read;
  [[nodiscard]] const Skeleton& skeleton() { return clips.front()->skeleton(); }
};

// Opens the inputs and wraps every clip in the adapters `clip` asks for, the lengths converted to
// `length_unit` when set. Nothing is read beyond the headers yet (a skeleton input read whole, a
// glTF, is the exception).
[[nodiscard]] OpenedClips open_clips(const CompileOptions& options, std::optional<LengthUnit> length_unit);
// The same, the skeleton input already opened and its first bytes `head` read from it (to tell
// what it is); options.skeleton_path then only names it.
[[nodiscard]] OpenedClips open_clips(InputStream& skeleton_input, std::string head, const CompileOptions& options,
                                     std::optional<LengthUnit> length_unit);

// Writes the clips with the output's writer, holding a clip whole only when the writer needs it.
void write_clips(OpenedClips& clips, const WriteOptions& options, bool hold_whole = false);
// The same with a writer of the caller's, one the format table does not make (`posec jacobian`'s):
// held, threaded and refused for too many clips by the same rules. options gives the output's name
// and the threads.
void write_clips(OpenedClips& clips, ClipWriter& writer, const WriteOptions& options, bool hold_whole = false);

// Refuses, before anything is read, an output that would replace an input, and option pairs that
// cannot go together (poses_path without a skeleton JSON output, a depfile for standard output).
void check_outputs(const CompileOptions& options);

// open_clips then write_clips, after refusing any output that is also an input; then the depfile.
void compile(const CompileOptions& options);

// The skeleton of a skeleton input (posec JSON, BVH or glTF), its motion not kept.
[[nodiscard]] Skeleton load_skeleton(const std::string& path, const ReadOptions& options = {});

// The files a run with these options writes (the output, a .gltf's .bin, --poses).
[[nodiscard]] std::vector<std::string> output_files(const WriteOptions& options);

// A Make/Ninja depfile rule: "targets: prerequisites", with the escapes both tools read.
[[nodiscard]] std::string depfile_text(const std::vector<std::string>& targets,
                                       const std::vector<std::string>& prerequisites);

}  // namespace posec
