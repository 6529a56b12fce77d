// The pipeline: read skeleton and clips, apply limits, evaluate FK in chunks, write one format.
#include "posec/pipeline/compile.hpp"

#include <algorithm>
#include <cstdint>
#include <deque>
#include <optional>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "pipeline/bvh_feed.hpp"
#include "pipeline/converted_feed.hpp"
#include "pipeline/pose_feed.hpp"
#include "posec/model/fk.hpp"
#include "posec/formats/input.hpp"
#include "posec/model/length_units.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/model/resample.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {

namespace {
std::string clip_name_of(const std::string& source) {
  const auto slash = source.find_last_of('/');
  std::string base = slash == std::string::npos ? source : source.substr(slash + 1);
  const auto dot = base.find('.');
  if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
  return base == "<stdin>" ? "stdin" : base;
}

// --fps relabels a clip's frames, whatever rate its source gave them.
FrameRate relabelled(FrameRate source, const ReadOptions& read) {
  return read.pose.fps_override ? FrameRate::per_second(*read.pose.fps_override) : source;
}

// --resample, then --fps: what every clip goes through once read (a glTF is resampled by its
// reader, from its own samplers).
void retime(const Skeleton& skeleton, Clip& clip, const ReadOptions& read, bool resampled_already = false) {
  if (read.resample_fps && !resampled_already) {
    const FrameRate rate = FrameRate::per_second(*read.resample_fps);
    clip = resample_clip(skeleton, clip, rate);
  }
  clip.rate = relabelled(clip.rate, read);
}

// Frames evaluated per pass: enough to keep both cores busy, small enough that memory does not grow
// with the clip.
constexpr std::size_t kChunkFrames = 2048;

// A BVH this long always streams, so that its motion is never held; a shorter one streams when
// longer than the reader's one-megabyte piece and a core is free for the reader.
constexpr std::uint64_t kHoldAtMostBytes = std::uint64_t{64} << 20;
constexpr std::uint64_t kOnePieceBytes = std::uint64_t{1} << 20;

// The CSV writer formats on as many threads as FK runs on.
WorldCsvOptions csv_options(const WriteOptions& options) {
  WorldCsvOptions csv = options.csv;
  csv.threads = options.threads;
  return csv;
}

void write_world_csv(const Skeleton& skeleton, const Clip& clip, OutputFile& out,
                     const WriteOptions& options) {
  WorldCsvWriter writer(out, skeleton, clip.rate, csv_options(options));
  const std::size_t frames = clip.frame_count();
  std::vector<Affine> world(std::min(frames, kChunkFrames) * skeleton.joint_count());
  for (std::size_t first = 0; first < frames; first += kChunkFrames) {
    const std::size_t count = std::min(kChunkFrames, frames - first);
    const std::span<Affine> chunk(world.data(), count * skeleton.joint_count());
    evaluate_clip(skeleton, clip, first, count, chunk, options.threads);
    writer.write_frames(first, count, chunk);
    if (options.progress) options.progress(first + count, frames);
  }
}

// BVH → world CSV a piece at a time: frames go from the reader through FK to the writer as they are
// parsed, so memory does not grow with the clip. Every step is the one the whole-clip path takes, in
// the same order, so the bytes are the same.
class StreamedWorldCsv {
 public:
  StreamedWorldCsv(const WriteOptions& options, const ReadOptions& read) : options_(options), read_(read) {}

  void begin(const BvhDocument& document) {
    skeleton_ = document.skeleton;
    source_unit_ = skeleton_.length_unit;
    if (options_.length_unit) convert_lengths(skeleton_, {}, *options_.length_unit);
    chunk_.dof_count = document.clip.dof_count;
    chunk_.rate = relabelled(document.clip.rate, read_);
    declared_frames_ = static_cast<std::size_t>(std::min(document.declared_frames, 1e15));
    out_.emplace(options_.output_path);
    writer_.emplace(*out_, skeleton_, chunk_.rate, csv_options(options_));
  }

  void frames(std::span<const double> values, std::size_t count) {
    const std::size_t dofs = chunk_.dof_count;
    for (std::size_t f = 0; f < count; ++f) {
      if (dofs == 0) {
        ++chunk_.frames;
      } else {
        (void)chunk_.append_frame(values.subspan(f * dofs, dofs));
      }
      if (chunk_.frames == kChunkFrames) flush();
    }
  }

  void finish() {
    flush();
    out_->commit();
  }

 private:
  void flush() {
    if (chunk_.frames == 0) return;
    if (options_.length_unit) convert_clip_lengths(skeleton_, chunk_, source_unit_, *options_.length_unit);
    const std::size_t count = chunk_.frames;
    world_.resize(count * skeleton_.joint_count());
    evaluate_clip(skeleton_, chunk_, 0, count, world_, options_.threads);
    writer_->write_frames(written_, count, world_);
    written_ += count;
    if (options_.progress) options_.progress(written_, std::max(written_, declared_frames_));
    chunk_.frames = 0;
    chunk_.values.clear();
  }

  const WriteOptions& options_;
  const ReadOptions& read_;
  Skeleton skeleton_;
  LengthUnit source_unit_ = LengthUnit::Metre;
  Clip chunk_;
  std::vector<Affine> world_;
  std::size_t written_ = 0;
  std::size_t declared_frames_ = 0;
  std::optional<OutputFile> out_;
  std::optional<WorldCsvWriter> writer_;
};

void refuse_overwrite(const std::vector<std::string>& inputs, const std::string& output) {
  for (const std::string& input : inputs) {
    if (same_file(input, output)) {
      throw InputError(in_file(output, "the output would overwrite an input (" + input + ")"));
    }
  }
}
}  // namespace

Skeleton load_skeleton(const std::string& path) {
  const TextInput input = read_input(path);
  return read_skeleton_json(input.text, input.display_name);
}

// The kind of a skeleton input (the first input of compile and convert, info's file); any other
// kind is refused with what it is and what was expected.
FileKind skeleton_kind(const std::string& display_name, const std::string& path, std::string_view head) {
  const FileKind kind = sniff_file(path, head);
  switch (kind) {
    case FileKind::Bvh:
    case FileKind::Glb:
    case FileKind::GltfJson:
    case FileKind::SkeletonJson:
      return kind;
    case FileKind::WorldCsv:
      throw InputError(in_file(display_name, "this is " + std::string(describe(kind)) +
                                             "; posec reads world CSVs only to compare them (posec diff), and a "
                                             "skeleton (posec JSON, BVH or glTF) was expected here"));
    case FileKind::PoseJson:
    case FileKind::PoseCsv:
      throw InputError(in_file(display_name, "this is " + std::string(describe(kind)) +
                                             "; a skeleton (posec JSON, BVH or glTF) comes first, then its pose "
                                             "files: posec compile SKELETON POSE…"));
    case FileKind::Unknown:
      break;
  }
  throw InputError(in_file(display_name, head.empty() ? "the file is empty; a skeleton (posec JSON, BVH or glTF) was expected"
                                                      : "not a skeleton posec reads (posec JSON, BVH or glTF)"));
}

Scene load_scene(const std::string& skeleton_path, const std::vector<std::string>& pose_paths,
                 const ReadOptions& options) {
  InputStream input(skeleton_path);
  std::string head;
  (void)input.read_more(head, kSniffBytes);
  return load_scene(input, std::move(head), pose_paths, options);
}

namespace {
void refuse_stdin_twice(const std::string& skeleton_path, const std::vector<std::string>& pose_paths) {
  std::size_t stdin_uses = skeleton_path == "-" ? 1 : 0;
  for (const std::string& pose : pose_paths) stdin_uses += pose == "-" ? 1 : 0;
  if (stdin_uses > 1) throw InputError(in_file("<stdin>", "standard input can be read only once"));
}

// The skeleton input, with its own clip (a BVH's motion, a glTF's animation, else the rest pose as
// one frame) only when `with_clip`; limits applied to it.
Scene read_skeleton_input(InputStream& stream, std::string head, bool with_clip, const ReadOptions& options) {
  Scene scene;
  // A BVH is parsed as it is read, so its text is never held whole; other formats are read whole.
  TextInput input{stream.path(), stream.display_name(), std::move(head)};
  scene.files_read.push_back(stream.path());
  const FileKind format = skeleton_kind(input.display_name, stream.path(), input.text);
  if (format != FileKind::Bvh) stream.read_rest(input.text);
  if (format == FileKind::Bvh) {
    BvhDocument document = read_bvh(stream, std::move(input.text), options.bvh, options.warnings);
    scene.skeleton = std::move(document.skeleton);
    scene.euler_order = document.euler_order;
    if (with_clip) {
      retime(scene.skeleton, document.clip, options);
      scene.clips.push_back(std::move(document.clip));
    }
  } else if (format == FileKind::Glb || format == FileKind::GltfJson) {
    GltfReadOptions gltf = options.gltf;
    if (options.resample_fps) gltf.resample = FrameRate::per_second(*options.resample_fps);
    GltfDocument document = read_gltf(input.text, input.display_name, gltf, options.warnings);
    retime(document.skeleton, document.clip, options, true);
    scene.skeleton = std::move(document.skeleton);
    for (const std::string& file : document.external_files) scene.files_read.push_back(file);
    if (with_clip) scene.clips.push_back(std::move(document.clip));
  } else {
    scene.skeleton = read_skeleton_json(input.text, input.display_name);
    if (with_clip) {
      Clip rest;
      rest.dof_count = scene.skeleton.dof_count();
      rest.rate = FrameRate::per_second(options.pose.fps_override.value_or(options.resample_fps.value_or(options.pose.default_fps)));
      rest.append_frame(scene.skeleton.rest_pose());
      scene.clips.push_back(std::move(rest));
    }
  }
  if (with_clip) {
    scene.clip_sources.push_back(input.display_name);
    scene.clip_names.push_back(format == FileKind::SkeletonJson ? std::string("rest")
                                                                   : clip_name_of(input.display_name));
    apply_limits(scene.skeleton, scene.clips.front(), options.limits, input.display_name, options.warnings);
  }
  return scene;
}

// Reads each pose file whole (through the same steps as a streamed one) into the scene, then
// resamples and relabels it (so --fps relabels after --resample, as for every input).
void add_pose_clips(Scene& scene, const std::vector<std::string>& pose_paths, const ReadOptions& options) {
  ReadOptions as_read = options;
  as_read.pose.fps_override.reset();
  for (const std::string& path : pose_paths) {
    PoseFeed pose(path, scene.skeleton, as_read);
    scene.clips.push_back(pose.read_whole());
    retime(scene.skeleton, scene.clips.back(), options);
    scene.files_read.push_back(path);
    scene.clip_sources.push_back(pose.display_name());
    scene.clip_names.push_back(clip_name_of(pose.display_name()));
  }
}
}  // namespace

Scene load_scene(InputStream& stream, std::string head, const std::vector<std::string>& pose_paths,
                 const ReadOptions& options) {
  refuse_stdin_twice(stream.path(), pose_paths);
  Scene scene = read_skeleton_input(stream, std::move(head), pose_paths.empty(), options);
  add_pose_clips(scene, pose_paths, options);
  return scene;
}

void stream_bvh_to_world_csv(InputStream& input, std::string head, const ReadOptions& read,
                             const WriteOptions& write) {
  // A BVH skeleton has no DoF limits, so the limit policy has nothing to do here. The reader runs on
  // its own thread, so parsing overlaps FK and the writing of the text.
  BvhFeed feed(input, std::move(head), read);
  StreamedWorldCsv csv(write, read);
  csv.begin(feed.document());
  std::vector<double> values;
  while (const std::size_t count = feed.next(values)) csv.frames(values, count);
  csv.finish();
}

namespace {
// The glTF writer's options for this output.
GltfWriteOptions gltf_options(const WriteOptions& write) {
  GltfWriteOptions gltf = write.gltf;
  gltf.binary = resolve_output_format(write.output_path, write.output_format) == OutputFormat::Glb;
  gltf.threads = write.threads;
  gltf.progress = write.progress;
  return gltf;
}

// Animations named after their files' stems: two files of one stem (walk.csv in two folders) would
// give two animations of one name, which no player can tell apart, so the later ones get _2, _3, …
void make_clip_names_unique(std::vector<GltfClip>& clips, const Warnings& warnings) {
  std::set<std::string> taken;
  for (const GltfClip& clip : clips) taken.insert(clip.name);
  std::set<std::string> seen;
  for (GltfClip& clip : clips) {
    if (seen.insert(clip.name).second) continue;
    std::string name;
    for (int n = 2; taken.contains(name = clip.name + "_" + std::to_string(n)); ++n) {
    }
    warnings("two clips are named \"" + clip.name + "\"; this one is written as \"" + name + "\"");
    clip.name = name;
    taken.insert(name);
    seen.insert(name);
  }
}

// --name renames the one clip there is.
void apply_clip_name(std::vector<GltfClip>& clips, const WriteOptions& write) {
  if (write.clip_name.empty()) return;
  if (clips.size() != 1) {
    throw InputError(in_file(write.output_path, "--name names one clip; got " + std::to_string(clips.size())));
  }
  clips.front().name = write.clip_name;
}

void refuse_gltf_to_stdout_with_external_buffers(const WriteOptions& write) {
  if (write.output_path == "-" && resolve_output_format(write.output_path, write.output_format) == OutputFormat::Gltf &&
      write.gltf.buffers == GltfBuffers::External) {
    throw InputError(in_file("<stdout>", "a .gltf on standard output needs --buffers embed"));
  }
}
}  // namespace

void stream_bvh_to_gltf(InputStream& input, std::string head, const ReadOptions& read,
                        const WriteOptions& write) {
  refuse_gltf_to_stdout_with_external_buffers(write);
  BvhFeed feed(input, std::move(head), read);
  Skeleton skeleton = feed.document().skeleton;
  std::vector<GltfClip> clips(1);
  clips[0].name = clip_name_of(input.display_name());
  clips[0].rate = relabelled(feed.document().clip.rate, read);
  clips[0].feed = &feed;
  apply_clip_name(clips, write);
  // Lengths go through the unit asked for first, as write_scene converts them, for the same bytes.
  std::optional<LengthConvertedFeed> converted;
  if (write.length_unit && *write.length_unit != skeleton.length_unit) {
    converted.emplace(feed, feed.document().skeleton, skeleton.length_unit, *write.length_unit);
    convert_lengths(skeleton, {}, *write.length_unit);
    clips[0].feed = &*converted;
  }
  // The reader thread counts as one of the threads: writer workers on every core would take turns
  // with it (measured: 0.37 s with one worker beside it, 0.44 s with two, on 2 cores; at -j 2
  // given, 0.41 s against 0.33 s).
  GltfWriteOptions gltf = gltf_options(write);
  const unsigned threads = gltf.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : gltf.threads;
  gltf.threads = std::max(2u, threads) - 1;
  write_gltf(write.output_path, skeleton, clips, gltf);
}

void stream_poses_to_gltf(const Skeleton& source, const std::vector<std::string>& pose_paths,
                          const ReadOptions& read, const WriteOptions& write) {
  refuse_gltf_to_stdout_with_external_buffers(write);
  refuse_stdin_twice("", pose_paths);
  if (!gltf_streamable(source)) {
    throw InputError(in_file(write.output_path, "this skeleton has joints that are not T·R·S by construction; "
                                                "its clips are written whole (write_scene)"));
  }
  Skeleton skeleton = source;
  const bool convert = write.length_unit && *write.length_unit != source.length_unit;
  if (convert) convert_lengths(skeleton, {}, *write.length_unit);
  // Each file is opened when the writer comes to its animation, and read as it is written.
  std::deque<PoseFeed> poses;
  std::deque<LengthConvertedFeed> converted;
  std::vector<GltfClip> clips;
  for (const std::string& path : pose_paths) {
    PoseFeed& pose = poses.emplace_back(path, source, read);
    GltfClip clip;
    clip.name = clip_name_of(pose.display_name());
    clip.rate = FrameRate::per_second(read.pose.fps_override.value_or(read.pose.default_fps));
    clip.feed = convert ? &converted.emplace_back(pose, source, source.length_unit, *write.length_unit)
                        : static_cast<FrameFeed*>(&pose);
    clips.push_back(clip);
  }
  make_clip_names_unique(clips, write.warnings);
  apply_clip_name(clips, write);
  write_gltf(write.output_path, skeleton, clips, gltf_options(write));
}

void write_scene(const Scene& original, const WriteOptions& options) {
  const OutputFormat format = resolve_output_format(options.output_path, options.output_format);
  // BVH carries no unit: it is written in the one posec reads it in. Only a conversion of units
  // needs a copy of the scene.
  const std::optional<LengthUnit> unit =
      format == OutputFormat::Bvh ? options.length_unit.value_or(options.bvh_units) : options.length_unit;
  Scene converted;
  if (unit && *unit != original.skeleton.length_unit) {
    converted = original;
    convert_lengths(converted.skeleton, converted.clips, *unit);
  }
  const Scene& scene = converted.clips.empty() ? original : converted;
  if (format == OutputFormat::Glb || format == OutputFormat::Gltf) {
    if (!options.poses_path.empty()) {
      throw InputError(in_file(options.poses_path, "--poses goes with a skeleton JSON output"));
    }
    refuse_gltf_to_stdout_with_external_buffers(options);
    std::vector<GltfClip> clips;
    for (std::size_t c = 0; c < scene.clips.size(); ++c) {
      clips.push_back({&scene.clips[c], scene.clip_names[c]});
    }
    make_clip_names_unique(clips, options.warnings);
    apply_clip_name(clips, options);
    write_gltf(options.output_path, scene.skeleton, clips, gltf_options(options));
    return;
  }
  if (scene.clips.size() > 1) {
    throw InputError(in_file(options.output_path,
                             "this output format holds one clip; got " +
                                 std::to_string(scene.clips.size()) +
                                 " pose files (write them one at a time)"));
  }
  if (!options.poses_path.empty() && format != OutputFormat::SkeletonJson) {
    throw InputError(in_file(options.poses_path, "--poses goes with a skeleton JSON output"));
  }
  const Clip& clip = scene.clips.front();
  switch (format) {
    case OutputFormat::WorldCsv: {
      OutputFile out(options.output_path);
      write_world_csv(scene.skeleton, clip, out, options);
      out.commit();
      break;
    }
    case OutputFormat::Bvh: {
      BvhWriteOptions bvh = options.bvh;
      if (bvh.euler_order.empty()) bvh.euler_order = scene.euler_order;
      bvh.progress = options.progress;
      OutputFile out(options.output_path);
      write_bvh(out, scene.skeleton, clip, bvh);
      out.commit();
      break;
    }
    case OutputFormat::Glb:
    case OutputFormat::Gltf:
      break;  // written above
    case OutputFormat::SkeletonJson: {
      // Both files are complete before either is renamed into place.
      OutputFile out(options.output_path);
      out.write(write_skeleton_json(scene.skeleton));
      if (options.poses_path.empty()) {
        out.commit();
        break;
      }
      OutputFile poses(options.poses_path);
      if (lower_extension(options.poses_path) == "json") {
        write_pose_json(poses, scene.skeleton, clip, options.csv.precision);
      } else {
        // The rate lives in the time column's spacing, which one row does not have.
        if (clip.frame_count() == 1 && clip.rate != FrameRate::per_second(PoseReadOptions{}.default_fps)) {
          options.warnings(options.poses_path + ": a pose CSV of one frame holds no frame rate (this clip's is " +
                           format_number(clip.rate.fps()) + " fps); it reads back at " +
                           format_number(PoseReadOptions{}.default_fps) + " fps unless --fps says otherwise; "
                           "a pose JSON keeps it");
        }
        write_pose_csv(poses, scene.skeleton, clip, options.csv.precision);
      }
      out.commit();
      poses.commit();
      break;
    }
  }
}

void compile(const CompileOptions& options) {
  std::vector<std::string> inputs = options.pose_paths;
  inputs.push_back(options.skeleton_path);
  (void)resolve_output_format(options.write.output_path, options.write.output_format);
  // Refuse before reading anything, so an input is never replaced by its own output.
  refuse_overwrite(inputs, options.write.output_path);
  if (!options.write.poses_path.empty()) refuse_overwrite(inputs, options.write.poses_path);
  // Two documents in one stream (or file) would read as neither.
  if (!options.write.poses_path.empty() &&
      (options.write.poses_path == options.write.output_path || same_file(options.write.poses_path, options.write.output_path))) {
    throw InputError(in_file(options.write.poses_path == "-" ? "<stdout>" : options.write.poses_path,
                             "-o and --poses would write two files into one; give --poses a file of its own"));
  }
  if (!options.depfile.empty() && options.write.output_path == "-") {
    throw InputError(in_file(options.depfile, "a depfile names its output; -o - has none"));
  }
  std::vector<std::string> files_read;
  InputStream input(options.skeleton_path);
  std::string head;
  (void)input.read_more(head, kSniffBytes);
  const OutputFormat format = resolve_output_format(options.write.output_path, options.write.output_format);
  const bool bvh = sniff_file(options.skeleton_path, head) == FileKind::Bvh;
  const bool gltf = format == OutputFormat::Glb || format == OutputFormat::Gltf;
  // Long clips go through without being held whole where the output allows: a BVH's own motion to
  // CSV or glTF, pose files to glTF. --bind-frame needs a frame before the rest is written.
  const bool gltf_streamed = gltf && !options.write.gltf.bind_frame && !options.read.resample_fps;
  // Streaming keeps memory flat whatever the clip's length; its reader thread pays off only with a
  // core to spare (not at -j 1, as in a batch of several workers) and more than one piece to read.
  const std::uint64_t size = input.size().value_or(UINT64_MAX);
  const bool long_clip = size >= kHoldAtMostBytes || (options.write.threads != 1 && size >= kOnePieceBytes);
  if (options.pose_paths.empty() && options.write.poses_path.empty() && bvh && long_clip && !options.read.resample_fps &&
      (format == OutputFormat::WorldCsv || gltf_streamed)) {
    if (format == OutputFormat::WorldCsv) {
      stream_bvh_to_world_csv(input, std::move(head), options.read, options.write);
    } else {
      stream_bvh_to_gltf(input, std::move(head), options.read, options.write);
    }
    files_read.push_back(options.skeleton_path);
  } else if (!options.pose_paths.empty() && gltf_streamed) {
    refuse_stdin_twice(options.skeleton_path, options.pose_paths);
    Scene scene = read_skeleton_input(input, std::move(head), false, options.read);
    files_read = scene.files_read;
    files_read.insert(files_read.end(), options.pose_paths.begin(), options.pose_paths.end());
    if (gltf_streamable(scene.skeleton)) {
      stream_poses_to_gltf(scene.skeleton, options.pose_paths, options.read, options.write);
    } else {
      add_pose_clips(scene, options.pose_paths, options.read);
      write_scene(scene, options.write);
    }
  } else {
    const Scene scene = load_scene(input, std::move(head), options.pose_paths, options.read);
    write_scene(scene, options.write);
    files_read = scene.files_read;
  }
  if (!options.depfile.empty()) {
    OutputFile depfile(options.depfile);
    depfile.write(depfile_text(output_files(options.write), files_read));
    depfile.commit();
  }
}

std::vector<std::string> output_files(const WriteOptions& options) {
  std::vector<std::string> files = {options.output_path};
  if (resolve_output_format(options.output_path, options.output_format) == OutputFormat::Gltf &&
      options.gltf.buffers == GltfBuffers::External) {
    const std::string& path = options.output_path;
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    const std::string stem = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? path : path.substr(0, dot);
    files.push_back(stem + ".bin");
  }
  if (!options.poses_path.empty()) files.push_back(options.poses_path);
  return files;
}

std::string depfile_text(const std::vector<std::string>& targets, const std::vector<std::string>& prerequisites) {
  // Make and Ninja both read "\ " for a space and "$$" for a dollar in depfiles.
  auto escape = [](const std::string& path) {
    std::string out;
    for (char c : path) {
      if (c == ' ' || c == '#' || c == '\\') out += '\\';
      if (c == '$') out += '$';
      out += c;
    }
    return out;
  };
  std::string text;
  for (std::size_t i = 0; i < targets.size(); ++i) text += (i > 0 ? " " : "") + escape(targets[i]);
  text += ":";
  for (const std::string& p : prerequisites) {
    if (p == "-") continue;
    text += " \\\n  " + escape(p);
  }
  return text + "\n";
}

}  // namespace posec
