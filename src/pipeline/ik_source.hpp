// The solved clip as a frame source: each block of frames solved as the writer pulls it, from the
// start the options give, with a report and a summary of what was reached.
#pragma once

#include <memory>
#include <vector>

#include "pipeline/ik_problem.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/model/frame_source.hpp"

namespace posec {

// What the solve of one frame reached, for the report and the summary.
struct IkFrameOutcome {
  int iterations = 0;
  std::vector<IkEffectorResult> effectors;
  std::vector<std::uint8_t> has_target;  // per effector: it had a target in this frame
  bool targets = true;                   // the frame had any
};

// Receives every frame's outcome, in frame order.
class IkOutcomeSink {
 public:
  virtual ~IkOutcomeSink() = default;
  virtual void frame(std::size_t frame, const IkFrameOutcome& outcome) = 0;
};

// Where frames start: each from its own frame of the start clip, or the first from `first` and
// every later one from the frame before.
struct IkStarts {
  bool per_frame = false;
  std::vector<double> first;
};

class IkSource final : public FrameSource {
 public:
  // `start`: the clip to start from (read only for per-frame starts; then it must have as many
  // frames as the targets), its skeleton the one solved for. threads: for frames solved in
  // parallel, which only per-frame starts allow.
  IkSource(std::unique_ptr<FrameSource> start, std::unique_ptr<IkTargetSource> targets, std::shared_ptr<const IkProblem> problem,
           IkStarts starts, FrameRate rate, unsigned threads, IkOutcomeSink& sink);
  ~IkSource() override;

  [[nodiscard]] const Skeleton& skeleton() override { return start_->skeleton(); }
  [[nodiscard]] FrameRate rate() override { return rate_; }
  [[nodiscard]] std::size_t expected_frames() override { return targets_->frame_count().value_or(0); }
  [[nodiscard]] bool count_known() const override { return targets_->frame_count().has_value(); }
  std::size_t next(FrameValues& values) override;
  // Where a frame's targets are, while its block is the one being solved.
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override;

 private:
  struct Solvers;
  void take_starts(std::size_t count, FrameValues& values);
  void check_start_ended();
  void solve_frame(Solvers& solvers, std::size_t frame, std::span<const IkGoal> goals, std::span<double> phi,
                   IkFrameOutcome& outcome) const;

  std::unique_ptr<FrameSource> start_;
  std::unique_ptr<IkTargetSource> targets_;
  std::shared_ptr<const IkProblem> problem_;
  FrameRate rate_;
  bool per_frame_start_;
  unsigned threads_;  // declared after per_frame_start_, which it depends on
  IkOutcomeSink& sink_;
  std::vector<double> previous_;                   // the last frame's solution
  std::vector<std::unique_ptr<Solvers>> solvers_;  // one set per thread
  FrameValues pending_;                    // start frames pulled and not yet used
  std::size_t pending_first_ = 0;                  // frames of pending_ already used
  std::size_t pending_count_ = 0;
  std::size_t next_frame_ = 0;
  std::vector<IkFrameOutcome> outcomes_;
  std::vector<IkGoal> block_goals_;       // the block's frames × the file's effectors
  std::vector<std::size_t> block_lines_;  // the block's frames' lines
};

}  // namespace posec
