// The pipeline, one path for every input and output: inputs opened through the format table,
// every clip wrapped in the adapters its options ask for, the output's writer pulling the frames.
// Whether a clip is held whole is decided here alone, from what the writer declares.
#include "posec/pipeline/compile.hpp"

#include <algorithm>

#include "posec/base/parallel.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/model/skeleton_compare.hpp"

namespace posec {

namespace {

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

void refuse_stdin_twice(const CompileOptions& options) {
  std::size_t uses = 0;
  for (const std::string* path : {&options.skeleton_path}) uses += *path == "-" ? 1 : 0;
  for (const std::string& path : options.pose_paths) uses += path == "-" ? 1 : 0;
  for (const std::string& path : options.more_inputs) uses += path == "-" ? 1 : 0;
  if (uses > 1) throw InputError(in_file("<stdin>", "standard input can be read only once"));
}

// A pose file opened when its writer first asks for its frames, so that a run over many files
// holds one open at a time.
class PoseFileSource final : public FrameSource {
 public:
  PoseFileSource(std::string path, const Skeleton& skeleton, const ReadOptions& options)
      : path_(std::move(path)), skeleton_(skeleton), options_(options) {}

  [[nodiscard]] const Skeleton& skeleton() override { return skeleton_; }
  [[nodiscard]] FrameRate rate() override { return opened().rate(); }
  [[nodiscard]] bool rate_final() override { return opened().rate_final(); }
  [[nodiscard]] std::size_t expected_frames() override { return opened().expected_frames(); }
  std::size_t next(FrameValues& values) override { return opened().next(values); }
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return source_ ? source_->locate(frame, std::move(message)) : in_file(display_name(), std::move(message));
  }
  [[nodiscard]] std::string display_name() const { return path_ == "-" ? "<stdin>" : path_; }

 private:
  FrameSource& opened() {
    if (!source_) {
      input_ = std::make_unique<InputStream>(path_);
      std::string head;
      (void)input_->read_more(head, kSniffBytes);
      source_ = open_pose_input(*input_, std::move(head), skeleton_, options_);
    }
    return *source_;
  }

  std::string path_;
  const Skeleton& skeleton_;
  const ReadOptions& options_;
  std::unique_ptr<InputStream> input_;
  std::unique_ptr<FrameSource> source_;
};

// Limits, joint edits, the frame range, resampling, relabelling, lengths: what every clip goes
// through, in that order.
std::unique_ptr<FrameSource> adapted(std::unique_ptr<FrameSource> clip, const std::string& name,
                                     const CompileOptions& options, bool resampled,
                                     std::optional<LengthUnit> length_unit) {
  const ClipOptions& o = options.clip;
  clip = enforce_limits(std::move(clip), o.limits, name, options.read.warnings);
  clip = edited_joints(std::move(clip), o.joints);
  clip = select_frames(std::move(clip), o.range, name);
  if (o.resample_fps && !resampled) clip = resample(std::move(clip), FrameRate::per_second(*o.resample_fps));
  if (o.fps) clip = relabel_rate(std::move(clip), FrameRate::per_second(*o.fps));
  if (length_unit) clip = convert_lengths(std::move(clip), *length_unit);
  return clip;
}

// Opens a skeleton input, the stream kept in `streams` for as long as its frames are read.
OpenedInput open_input(const std::string& path, const ReadOptions& read,
                       std::vector<std::unique_ptr<InputStream>>& streams) {
  auto stream = std::make_unique<InputStream>(path);
  std::string head;
  (void)stream->read_more(head, kSniffBytes);
  InputStream& input = *streams.emplace_back(std::move(stream));
  return open_skeleton_input(input, std::move(head), read);
}

}  // namespace

OpenedClips open_clips(const CompileOptions& options, std::optional<LengthUnit> length_unit) {
  refuse_stdin_twice(options);
  auto stream = std::make_unique<InputStream>(options.skeleton_path);
  std::string head;
  (void)stream->read_more(head, kSniffBytes);
  InputStream& input = *stream;
  OpenedClips run = open_clips(input, std::move(head), options, length_unit);
  run.streams.insert(run.streams.begin(), std::move(stream));
  return run;
}

OpenedClips open_clips(InputStream& first_input, std::string head, const CompileOptions& options,
                       std::optional<LengthUnit> length_unit) {
  refuse_stdin_twice(options);
  OpenedClips run;
  // The read options live as long as the clips: a pose file is opened with them when first read.
  auto read = std::make_shared<ReadOptions>(options.read);
  if (options.clip.resample_fps) read->gltf.resample = FrameRate::per_second(*options.clip.resample_fps);
  run.read = read;
  run.inputs.push_back(open_skeleton_input(first_input, std::move(head), *read));
  run.files_read = run.inputs.front().files_read;
  if (!options.pose_paths.empty()) {
    const Skeleton& skeleton = run.inputs.front().frames->skeleton();
    for (const std::string& path : options.pose_paths) {
      auto pose = std::make_unique<PoseFileSource>(path, skeleton, *read);
      const std::string name = pose->display_name();
      run.names.push_back(clip_name_of(name));
      run.clips.push_back(adapted(std::move(pose), name, options, false, length_unit));
      run.files_read.push_back(path);
    }
    return run;
  }
  for (const std::string& path : options.more_inputs) run.inputs.push_back(open_input(path, *read, run.streams));
  for (std::size_t i = 1; i < run.inputs.size(); ++i) {
    // Clips of one output share its skeleton.
    const Skeleton& first = run.inputs.front().frames->skeleton();
    if (const auto difference = first_difference(first, run.inputs[i].frames->skeleton())) {
      throw InputError(in_file(display_name(options.more_inputs[i - 1]),
                               "its skeleton differs from " + display_name(options.skeleton_path) + "'s: " + *difference));
    }
    run.files_read.insert(run.files_read.end(), run.inputs[i].files_read.begin(), run.inputs[i].files_read.end());
  }
  for (std::size_t i = 0; i < run.inputs.size(); ++i) {
    OpenedInput& input = run.inputs[i];
    const std::string name = display_name(i == 0 ? options.skeleton_path : options.more_inputs[i - 1]);
    run.names.push_back(input.clip_name);
    run.clips.push_back(adapted(std::move(input.frames), name, options, input.resampled, length_unit));
  }
  return run;
}

void write_clips(OpenedClips& run, const WriteOptions& options, bool hold_all) {
  const std::unique_ptr<ClipWriter> writer = make_writer(options);
  write_clips(run, *writer, options, hold_all);
}

void write_clips(OpenedClips& run, ClipWriter& writer, const WriteOptions& options, bool hold_all) {
  if (run.clips.size() > writer.max_clips()) {
    throw InputError(in_file(options.output_path, "this output format holds one clip; got " +
                                                      std::to_string(run.clips.size()) +
                                                      " clips (write them one at a time)"));
  }
  const Skeleton& skeleton = run.skeleton();
  const bool whole = hold_all || writer.needs_whole_clips(skeleton);
  std::vector<std::unique_ptr<HeldClip>> held(run.clips.size());
  std::vector<WriterClip> clips;
  for (std::size_t c = 0; c < run.clips.size(); ++c) {
    WriterClip clip{run.names[c], run.clips[c].get(), nullptr};
    if (writer.reads_frames() && (whole || (writer.needs_rate_first() && !run.clips[c]->rate_final()))) {
      held[c] = hold_whole(std::move(run.clips[c]));
      clip.frames = held[c].get();
      clip.whole = &held[c]->clip();
    } else if (const auto* in_memory = dynamic_cast<const HeldClip*>(clip.frames)) {
      clip.whole = &in_memory->clip();  // read whole already: a writer may take it as it is
    }
    clips.push_back(clip);
  }
  // A reader parsing ahead shares the run's threads with the writer through the one pool, so the
  // writer takes them all.
  writer.set_threads(resolve_threads(options.threads));
  writer.write(clips.front().frames->skeleton(), clips);
}

namespace {
void refuse_overwrite(const std::vector<std::string>& inputs, const std::string& output) {
  for (const std::string& input : inputs) {
    if (same_file(input, output)) {
      throw InputError(in_file(output, "the output would overwrite an input (" + input + ")"));
    }
  }
}
}  // namespace

// Refused before anything is read, so that an input is never replaced by its own output.
void check_outputs(const CompileOptions& options) {
  const WriteOptions& write = options.write;
  const OutputFormat format = resolve_output_format(write.output_path, write.output_format);
  std::vector<std::string> inputs = options.pose_paths;
  inputs.insert(inputs.end(), options.more_inputs.begin(), options.more_inputs.end());
  inputs.push_back(options.skeleton_path);
  refuse_overwrite(inputs, write.output_path);
  if (write.poses_path.empty()) {
  } else if (format != OutputFormat::SkeletonJson) {
    throw InputError(in_file(write.poses_path, option_ref("poses_path") + " goes with a skeleton JSON output"));
  } else if (write.poses_path == write.output_path || same_file(write.poses_path, write.output_path)) {
    // Two documents in one stream (or file) would read as neither.
    throw InputError(in_file(write.poses_path == "-" ? "<stdout>" : write.poses_path,
                             option_ref("output_path") + " and " + option_ref("poses_path") + " would write two files into one; give " +
                                 option_ref("poses_path") + " a file of its own"));
  } else {
    refuse_overwrite(inputs, write.poses_path);
  }
  if (!options.depfile.empty() && write.output_path == "-") {
    throw InputError(in_file(options.depfile, "a depfile names its output; -o - has none"));
  }
}

void compile(const CompileOptions& options) {
  check_outputs(options);
  const std::unique_ptr<ClipWriter> probe = make_writer(options.write);
  CompileOptions run_options = options;
  run_options.read.threads = resolve_threads(options.write.threads);
  // A writer that holds every clip whole leaves a reader nothing to overlap with: measured 6–8 %
  // slower on a 10 MiB BVH → BVH at -j 2 when it read ahead anyway.
  if (probe->always_needs_whole_clips()) run_options.read.read_ahead_from_bytes = UINT64_MAX;
  const std::optional<LengthUnit> unit = options.write.length_unit ? options.write.length_unit : probe->default_length_unit();
  OpenedClips run = open_clips(run_options, unit);
  WriteOptions write = options.write;
  // A BVH written from a BVH keeps its rotation order.
  if (write.bvh.euler_order.empty()) write.bvh.euler_order = run.inputs.front().euler_order;
  // A picture draws the input's skinned mesh.
  if (!write.picture.input_mesh) write.picture.input_mesh = run.inputs.front().mesh;
  write_clips(run, write, options.hold_whole);
  if (!options.depfile.empty()) {
    OutputFile depfile(options.depfile);
    depfile.write(depfile_text(output_files(options.write), run.files_read));
    depfile.commit();
  }
}

Skeleton load_skeleton(const std::string& path, const ReadOptions& options) {
  std::vector<std::unique_ptr<InputStream>> streams;
  const OpenedInput input = open_input(path, options, streams);
  return input.frames->skeleton();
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
