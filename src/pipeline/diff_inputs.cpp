// diff's sides: each input read once and evaluated to world matrices, at its own frame times or,
// when the two sides' times differ, at the other side's.
#include <algorithm>
#include <cmath>

#include "posec/pipeline/diff.hpp"
#include "posec/formats/formats.hpp"
#include "posec/formats/input.hpp"
#include "posec/base/number_format.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/resample.hpp"
#include "posec/pipeline/compile.hpp"

namespace posec {

namespace {

// A side as read: a world CSV's matrices; or a skeleton with its clip; or, for a glTF animation,
// also its bytes, to be sampled again at other times by its own samplers.
struct Side {
  std::string name;
  std::optional<WorldSeries> csv;
  Skeleton skeleton;
  Clip clip;
  std::string gltf_bytes;
  bool gltf = false;
};

Side read_side(const DiffInput& input) {
  // The first bytes tell what the input is; it is opened once, so standard input works for any.
  InputStream stream(input.path);
  std::string head;
  (void)stream.read_more(head, kSniffBytes);
  Side side;
  side.name = stream.display_name();
  const FileKind kind = sniff_file(input.path, head);
  if (kind == FileKind::WorldCsv || kind == FileKind::PoseCsv) {
    // A CSV side is a world CSV, whose reader says what is wrong with one that is not.
    if (!input.pose_path.empty()) throw InputError(in_file(input.pose_path, "a world CSV takes no pose file"));
    stream.read_rest(head);
    side.csv = read_world_csv(head, side.name, input.read.threads);
    side.csv->length_unit = input.unit;
    return side;
  }
  side.gltf = (kind == FileKind::Glb || kind == FileKind::GltfJson) && input.pose_path.empty();
  if (side.gltf) {
    stream.read_rest(head);
    side.gltf_bytes = head;
    GltfDocument document = read_gltf(side.gltf_bytes, side.name, input.read.gltf, input.read.warnings);
    side.skeleton = std::move(document.skeleton);
    side.clip = std::move(document.clip);
  } else {
    CompileOptions options;
    options.skeleton_path = input.path;
    if (!input.pose_path.empty()) options.pose_paths.push_back(input.pose_path);
    options.read = input.read;
    options.clip = input.clip;
    OpenedClips opened = open_clips(stream, std::move(head), options, std::nullopt);
    const std::unique_ptr<HeldClip> held = hold_whole(std::move(opened.clips.front()));
    side.skeleton = held->skeleton();
    side.clip = held->clip();
  }
  if (input.unit && *input.unit != side.skeleton.length_unit() && kind != FileKind::Bvh) {
    throw InputError(in_file(side.name, "its lengths are in " + std::string(to_string(side.skeleton.length_unit())) +
                                            ", as the file says; a unit given for it must agree"));
  }
  return side;
}

WorldSeries evaluate(const Skeleton& skeleton, const Clip& clip, std::vector<double> times) {
  WorldSeries series;
  for (const Joint& joint : skeleton.joints()) {
    series.joints.push_back(joint.name);
    series.parents.push_back(joint.parent);
  }
  series.frames = clip.frame_count();
  series.times = std::move(times);
  series.length_unit = skeleton.length_unit();
  series.world.resize(series.frames * series.joints.size());
  evaluate_clip(skeleton, clip, 0, series.frames, series.world);
  return series;
}

// The side's world series at its own frame times, or at `times` (seconds from its first frame).
WorldSeries series_of(const Side& side, const DiffInput& input, const std::vector<double>* times) {
  if (side.csv) {
    if (times != nullptr) {
      throw InputError(in_file(side.name, "a world CSV holds matrices, not poses: it cannot be evaluated at the "
                                          "other side's frame times"));
    }
    return *side.csv;
  }
  const Clip& clip = side.clip;
  if (times == nullptr) {
    std::vector<double> own;
    for (std::size_t f = 0; f < clip.frame_count(); ++f) own.push_back(clip.rate.time(f));
    WorldSeries series = evaluate(side.skeleton, clip, std::move(own));
    series.float32 = side.gltf;
    return series;
  }
  if (side.gltf) {
    GltfReadOptions gltf = input.read.gltf;
    gltf.sample_times = *times;
    const GltfDocument document = read_gltf(side.gltf_bytes, side.name, gltf, {});
    WorldSeries series = evaluate(document.skeleton, document.clip, *times);
    series.float32 = true;
    return series;
  }
  const Clip resampled = resample_clip(side.skeleton, clip, *times, clip.rate);
  return evaluate(side.skeleton, resampled, *times);
}

bool same_times(const WorldSeries& a, const WorldSeries& b, double tolerance) {
  if (a.frames != b.frames) return false;
  const bool float32 = a.float32 || b.float32;
  for (std::size_t f = 0; f < a.frames; ++f) {
    if (!(std::abs(a.times[f] - b.times[f]) <= allowed_time_difference(tolerance, float32, a.times[f], b.times[f]))) {
      return false;
    }
  }
  return true;
}

std::string rate_words(const WorldSeries& s) {
  if (s.frames < 2) return std::to_string(s.frames) + " frame";
  const double fps = static_cast<double>(s.frames - 1) / (s.times.back() - s.times.front());
  return std::to_string(s.frames) + " frames at " + format_number(fps, 6) + " fps";
}

}  // namespace

DiffReport diff_inputs(const DiffInput& a_input, const DiffInput& b_input, const DiffOptions& options) {
  const Side a_side = read_side(a_input);
  const Side b_side = read_side(b_input);
  WorldSeries a = series_of(a_side, a_input, nullptr);
  WorldSeries b = series_of(b_side, b_input, nullptr);
  std::vector<std::string> notes;
  std::string ended_early;
  const double tolerance = time_tolerance(a, b, options);
  if (!same_times(a, b, tolerance)) {
    // The side that can be evaluated at any time is: a glTF by its samplers, or with --resample B.
    const bool b_moves = b_side.gltf || (options.resample && !a_side.gltf);
    if (b_moves || a_side.gltf) {
      const Side& moved = b_moves ? b_side : a_side;
      const WorldSeries& fixed = b_moves ? a : b;
      const std::string words = std::string(b_moves ? "B" : "A") + (moved.gltf ? " (glTF)" : "") + " had " +
                                rate_words(b_moves ? b : a) + "; evaluated at " + (b_moves ? "A" : "B") +
                                "'s " + std::to_string(fixed.frames) + " frame times" +
                                (moved.gltf ? " with its own samplers" : " (slerp for rotations, linear otherwise)");
      const double end = (b_moves ? b : a).times.empty() ? 0.0 : (b_moves ? b : a).times.back();
      WorldSeries evaluated = series_of(moved, b_moves ? b_input : a_input, &fixed.times);
      (b_moves ? b : a) = std::move(evaluated);
      notes.push_back(words);
      // Past its end a side holds its last frame: a shorter clip is a difference of its own.
      if (!fixed.times.empty() && fixed.times.back() > end + allowed_time_difference(tolerance, true, end, end)) {
        ended_early = std::string(b_moves ? "B" : "A") + " ends at " + format_number(end, 6) + " s, " +
                      (b_moves ? "A" : "B") + " at " + format_number(fixed.times.back(), 6) + " s";
      }
    }
  }
  DiffReport report = diff_worlds(a, b, options);
  report.notes = std::move(notes);
  report.ended_early = std::move(ended_early);
  report.same = report.same && report.ended_early.empty();
  return report;
}

}  // namespace posec
