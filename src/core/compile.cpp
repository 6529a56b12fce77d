// The compile pipeline: read skeleton and poses, apply limits, evaluate FK in chunks, write.
#include "posec/compile.hpp"

#include <algorithm>
#include <vector>

#include "posec/fk.hpp"
#include "posec/input.hpp"
#include "posec/output_file.hpp"
#include "posec/skeleton_json.hpp"

namespace posec {

namespace {
// Frames evaluated per pass: enough to keep both cores busy, small enough that memory does not grow
// with the clip.
constexpr std::size_t kChunkFrames = 2048;

std::string lower_extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(c >= 'A' && c <= 'Z' ? c + 32 : c); });
  return ext;
}
}  // namespace

Skeleton load_skeleton(const std::string& path) {
  const TextInput input = read_input(path);
  return read_skeleton_json(input.text, input.display_name);
}

OutputFormat resolve_output_format(const std::string& path, const std::string& explicit_format) {
  const std::string format = explicit_format.empty() ? lower_extension(path) : explicit_format;
  if (format == "csv") return OutputFormat::Csv;
  if (format.empty()) {
    throw InputError(in_file(path, path == "-" ? "writing to standard output needs --to FORMAT (csv)"
                                               : "cannot tell the output format from the file name; "
                                                 "use a .csv extension or --to csv"));
  }
  throw InputError(in_file(path, "unknown output format \"" + format + "\"; this posec writes csv"));
}

void compile(const CompileOptions& options) {
  const OutputFormat format = resolve_output_format(options.output_path, options.output_format);
  (void)format;
  // Refuse before reading anything, so an input is never replaced by its own output.
  for (const std::string* input : {&options.skeleton_path}) {
    if (same_file(*input, options.output_path)) {
      throw InputError(in_file(options.output_path, "the output would overwrite an input"));
    }
  }
  for (const std::string& pose : options.pose_paths) {
    if (same_file(pose, options.output_path)) {
      throw InputError(in_file(options.output_path, "the output would overwrite an input"));
    }
  }
  std::size_t stdin_uses = options.skeleton_path == "-" ? 1 : 0;
  for (const std::string& pose : options.pose_paths) stdin_uses += pose == "-" ? 1 : 0;
  if (stdin_uses > 1) throw InputError(in_file("<stdin>", "standard input can be read only once"));
  if (options.pose_paths.size() > 1) {
    throw InputError(in_file(options.output_path,
                             "a CSV file holds one clip; got " +
                                 std::to_string(options.pose_paths.size()) +
                                 " pose files (compile them one at a time)"));
  }

  const Skeleton skeleton = load_skeleton(options.skeleton_path);
  Clip clip;
  std::string source = options.skeleton_path;
  if (options.pose_paths.empty()) {
    clip.dof_count = skeleton.dof_count();
    clip.fps = options.pose.fps_override.value_or(options.pose.default_fps);
    clip.append_frame(skeleton.rest_pose());
  } else {
    const TextInput input = read_input(options.pose_paths.front());
    source = input.display_name;
    clip = read_pose(detect_pose_format(input.path, input.text), input.text, input.display_name,
                     skeleton, options.pose, options.warnings);
  }
  apply_limits(skeleton, clip, options.limits, source, options.warnings);

  OutputFile out(options.output_path);
  WorldCsvWriter writer(out, skeleton, clip.fps, options.csv);
  const std::size_t frames = clip.frame_count();
  std::vector<Affine> world(std::min(frames, kChunkFrames) * skeleton.joint_count());
  for (std::size_t first = 0; first < frames; first += kChunkFrames) {
    const std::size_t count = std::min(kChunkFrames, frames - first);
    const std::span<Affine> chunk(world.data(), count * skeleton.joint_count());
    evaluate_clip(skeleton, clip, first, count, chunk, options.threads);
    writer.write_frames(first, count, chunk);
  }
  out.commit();
}

}  // namespace posec
