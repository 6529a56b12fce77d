// `validate`: reads each file with the same readers as every other command (the file's kind told
// by the one sniffing rule), going on past every error the reader can recover from.
#include "posec/pipeline/validate.hpp"

#include <optional>
#include <span>
#include <vector>

#include "formats/pose_finish.hpp"
#include "formats/bvh_frame_sink.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/pipeline/diff.hpp"
#include "posec/formats/formats.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {

namespace {

// Checking a BVH needs every frame read, none kept.
class DiscardedFrames final : public BvhFrameSink {
 public:
  void begin(const BvhDocument&) override {}
  void frames(std::span<const double>, std::size_t) override {}
};

// Reads one file as what it is, adding what the readers found to `problems`. BVH and pose CSV are
// read as they are parsed, so a long clip is checked in little memory.
void validate_file(const std::string& path, const ValidateOptions& options, const Skeleton* skeleton,
                   ProblemList& problems) {
  InputStream stream(path);
  std::string text;
  (void)stream.read_more(text, kSniffBytes);
  const FileKind kind = sniff_file(path, text);
  switch (kind) {
    case FileKind::Bvh: {
      BvhReadOptions bvh = options.bvh;
      bvh.keep_going = &problems;
      DiscardedFrames discarded;
      (void)read_bvh(stream, std::move(text), bvh, options.warnings, &discarded);
      return;
    }
    case FileKind::PoseCsv: {
      if (skeleton == nullptr) {
        check_pose_csv_structure(stream, std::move(text), &problems);
        return;
      }
      PoseReadOptions pose;
      pose.keep_going = &problems;
      const auto poses = open_pose_stream(stream, std::move(text), *skeleton, pose, options.warnings);
      std::vector<double> frames;
      while (poses->next(frames) != 0) {
      }
      return;
    }
    default:
      break;
  }
  stream.read_rest(text);
  switch (kind) {
    case FileKind::Glb:
    case FileKind::GltfJson:
      (void)read_gltf(text, stream.display_name(), options.gltf, options.warnings);
      return;
    case FileKind::SkeletonJson:
      (void)read_skeleton_json(text, stream.display_name());
      return;
    case FileKind::PoseJson:
      if (skeleton != nullptr) {
        (void)read_pose(PoseFormat::Json, text, stream.display_name(), *skeleton, {}, options.warnings);
      } else {
        check_pose_structure(PoseFormat::Json, text, stream.display_name());
      }
      return;
    case FileKind::WorldCsv:
      (void)read_world_csv(text, stream.display_name());
      return;
    default:
      throw InputError(in_file(stream.display_name(), text.empty() ? "the file is empty" : "not a file posec reads"));
  }
}

}  // namespace

ValidateReport validate_files(const ValidateOptions& options) {
  ValidateReport report;
  std::optional<Skeleton> skeleton;
  if (!options.skeleton_path.empty()) {
    try {
      ReadOptions read;
      read.bvh = options.bvh;
      read.gltf = options.gltf;
      read.bvh.trust_frame_data = true;  // only the skeleton is wanted
      read.warnings = options.warnings;
      read.threads = 1;
      skeleton = load_skeleton(options.skeleton_path, read);
    } catch (const InputError& e) {
      report.diagnostics = e.diagnostics();
      return report;
    }
  }
  for (const std::string& path : options.files) {
    ProblemList problems(options.max_errors_per_file);
    try {
      validate_file(path, options, skeleton ? &*skeleton : nullptr, problems);
    } catch (const InputError& e) {
      for (const Diagnostic& d : e.diagnostics()) problems.add(d);
    }
    if (problems.empty()) {
      ++report.valid_files;
      continue;
    }
    report.diagnostics.insert(report.diagnostics.end(), problems.kept().begin(), problems.kept().end());
    if (problems.more() > 0) {
      const std::string name = path == "-" ? "<stdin>" : path;
      report.diagnostics.push_back(in_file(name, "and " + std::to_string(problems.more()) + " more error" +
                                                     (problems.more() == 1 ? "" : "s") + " (the first " +
                                                     std::to_string(problems.kept().size()) + " are listed)"));
    }
  }
  return report;
}

}  // namespace posec
