// `posec ik`: targets read, names resolved, the solved clip written by the output's writer, the
// report and the summary kept as frames are solved.
#include "posec/pipeline/ik.hpp"

#include <cmath>

#include "pipeline/ik_problem.hpp"
#include "pipeline/ik_source.hpp"
#include "posec/base/number_format.hpp"
#include "posec/base/parallel.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/ik_report.hpp"
#include "posec/formats/output_file.hpp"

namespace posec {

namespace {

// The summary, and the report when one is asked for, streamed frame by frame: CSV, or JSON for a
// .json path.
class IkOutcomes final : public IkOutcomeSink {
 public:
  IkOutcomes(const IkProblem& problem, const std::string& report_path) : problem_(problem) {
    summary_.characteristic_length = problem.settings.characteristic_length;
    if (report_path.empty()) return;
    report_file_ = std::make_unique<OutputFile>(report_path);
    report_ = std::make_unique<IkReportWriter>(
        *report_file_, report_path.ends_with(".json") ? IkReportWriter::Form::Json : IkReportWriter::Form::Csv);
  }

  void frame(std::size_t frame, const IkFrameOutcome& outcome) override {
    ++summary_.frames;
    if (!outcome.targets) ++summary_.frames_without_targets;
    bool missed = false;
    for (std::size_t e = 0; e < outcome.effectors.size(); ++e) {
      const IkEffectorResult& r = outcome.effectors[e];
      if (r.reached) continue;
      missed = true;
      ++summary_.missed;
      // The worst: by the residual relative to its tolerance, position and orientation alike.
      const double position = std::isfinite(r.position_error) ? r.position_error : INFINITY;
      const double orientation = std::isfinite(r.orientation_error) ? r.orientation_error : INFINITY;
      const double badness = std::max(position / std::max(tolerance(e, false), 1e-300), orientation / std::max(tolerance(e, true), 1e-300));
      if (badness > worst_) {
        worst_ = badness;
        summary_.worst_position = position;
        summary_.worst_orientation = orientation;
        summary_.worst_frame = frame;
        summary_.worst_joint = problem_.names[e];
      }
    }
    if (missed) ++summary_.frames_missed;
    if (report_) write_report(frame, outcome);
  }

  IkSummary finish() {
    if (report_) {
      report_->finish();
      report_file_->commit();
    }
    return summary_;
  }

 private:
  [[nodiscard]] double tolerance(std::size_t e, bool orientation) const {
    const IkEffector& effector = problem_.effectors[e];
    if (orientation) return orientation_tolerance(effector, problem_.settings);
    return position_tolerance(effector, problem_.settings, problem_.settings.characteristic_length);
  }

  void write_report(std::size_t frame, const IkFrameOutcome& outcome) {
    entries_.clear();
    for (std::size_t e = 0; e < outcome.effectors.size(); ++e) {
      if (outcome.has_target[e] == 0) continue;
      const IkEffector& effector = problem_.effectors[e];
      entries_.push_back({&problem_.names[e], effector.position, effector.orientation, outcome.effectors[e]});
    }
    report_->write_frame(frame, outcome.iterations, entries_);
  }

  const IkProblem& problem_;
  IkSummary summary_;
  double worst_ = 0.0;
  std::unique_ptr<OutputFile> report_file_;
  std::unique_ptr<IkReportWriter> report_;
  std::vector<IkReportEntry> entries_;
};

// The rate of the solved clip: the targets', which a start clip's must agree with.
FrameRate solved_rate(const IkTargetSource& targets, FrameSource* start) {
  const std::optional<FrameRate> given = targets.rate();
  if (start == nullptr) return given.value_or(FrameRate::per_second(30.0));
  const FrameRate rate = start->rate();
  if (given && std::abs(given->fps() - rate.fps()) > 1e-6 * rate.fps()) {
    throw InputError(targets.at_line(targets.rate_line(), "the targets are at " + format_number(given->fps()) + " fps and the start clip at " +
                                            format_number(rate.fps()) + " fps: give targets at the clip's rate (or resample the clip)"));
  }
  return given.value_or(rate);
}

}  // namespace

IkSummary solve_ik(const IkRunOptions& options) {
  CompileOptions checked = options.input;
  checked.more_inputs.push_back(options.targets_path);
  check_outputs(checked);
  if (!options.report_path.empty() && same_file(options.report_path, options.input.write.output_path)) {
    throw InputError(in_file(options.report_path, "the report and the output would be one file"));
  }
  if (options.input.pose_paths.size() > 1) {
    throw InputError(in_options("IK starts from one clip; " + std::to_string(options.input.pose_paths.size()) + " pose files were given"));
  }
  InputStream targets_input(options.targets_path);
  std::unique_ptr<IkTargetSource> targets = open_ik_targets(targets_input);
  OpenedClips run = open_clips(options.input, std::nullopt);
  const Skeleton skeleton = run.skeleton();
  IkRunOptions resolved = options;
  if (resolved.settings.characteristic_length <= 0.0) resolved.settings.characteristic_length = characteristic_length(skeleton);
  auto problem = std::make_shared<IkProblem>(resolve_ik_problem(skeleton, *targets, resolved));

  // Where frames start: the rest pose then each previous solution, or the start clip, whole so
  // that its count is known: one frame starts the first frame, more start one frame each (as many
  // as the targets have).
  IkStarts starts;
  std::unique_ptr<FrameSource> start = std::move(run.clips.front());
  FrameRate rate = FrameRate::per_second(30.0);
  if (options.start == IkStart::Source) {
    auto held = hold_whole(std::move(start));
    rate = solved_rate(*targets, held.get());
    const std::size_t frames = held->clip().frame_count();
    const std::optional<std::size_t> wanted = targets->frame_count();
    if (frames == 1 && wanted.value_or(2) != 1) {
      const auto first = held->clip().frame(0);
      starts.first.assign(first.begin(), first.end());
    } else if (wanted && frames != *wanted) {
      throw InputError(in_file(run.names.front(), "the start clip has " + std::to_string(frames) + " frames and the targets " +
                                                      std::to_string(*wanted) + ": start from one frame, or from one per target frame"));
    } else {
      starts.per_frame = true;
    }
    start = std::move(held);
  } else {
    rate = solved_rate(*targets, nullptr);
    starts.first = skeleton.rest_pose();
  }
  IkOutcomes outcomes(*problem, options.report_path);
  std::unique_ptr<FrameSource> solved = std::make_unique<IkSource>(std::move(start), std::move(targets), problem, std::move(starts),
                                                                   rate, resolve_threads(options.input.write.threads), outcomes);
  const std::unique_ptr<ClipWriter> writer = make_writer(options.input.write);
  const std::optional<LengthUnit> unit =
      options.input.write.length_unit ? options.input.write.length_unit : writer->default_length_unit();
  if (unit) solved = convert_lengths(std::move(solved), *unit);
  run.clips.front() = std::move(solved);
  WriteOptions write = options.input.write;
  // A BVH written from a BVH keeps its rotation order.
  if (write.bvh.euler_order.empty()) write.bvh.euler_order = run.inputs.front().euler_order;
  write_clips(run, *writer, write);
  IkSummary summary = outcomes.finish();
  if (summary.frames_without_targets > 0) {
    options.input.read.warnings(problem->source + ": " + std::to_string(summary.frames_without_targets) +
                                " frame(s) have no targets; each keeps the pose of the frame before");
  }
  if (!options.input.depfile.empty()) {
    std::vector<std::string> read = run.files_read;
    read.push_back(options.targets_path);
    OutputFile depfile(options.input.depfile);
    depfile.write(depfile_text(output_files(options.input.write), read));
    depfile.commit();
  }
  return summary;
}

}  // namespace posec
