// Frames solved block by block (ik_source.hpp).
#include "pipeline/ik_source.hpp"

#include <algorithm>
#include <atomic>

#include "posec/base/parallel.hpp"

namespace posec {

namespace {

// Frames solved per block: enough to share among threads, few enough to keep memory flat.
constexpr std::size_t kBlockFrames = 256;

}  // namespace

// Each thread's solvers: the numeric one over the effectors it takes, the two-bone chains', and
// one that measures every effector after both.
struct IkSource::Solvers {
  IkSolver numeric;
  std::vector<TwoBoneSolver> chains;
  IkSolver measure;
  std::vector<IkGoal> numeric_goals, all_goals;

  static std::vector<IkEffector> pick(const IkProblem& problem) {
    std::vector<IkEffector> effectors;
    for (const std::size_t e : problem.numeric) effectors.push_back(problem.effectors[e]);
    return effectors;
  }
  static IkSettings with_chains_held(const IkProblem& problem) {
    // The numeric pass leaves a chain's root and middle joint to its closed form.
    IkSettings settings = problem.settings;
    if (settings.movable.empty()) settings.movable.assign(problem.skeleton.dof_count(), 1);
    for (const IkChain& chain : problem.chains) {
      for (const std::uint32_t j : {chain.joints.root, chain.joints.mid}) {
        const Joint& joint = problem.skeleton.joints()[j];
        std::fill_n(settings.movable.begin() + joint.first_dof, joint.dof_count, 0);
      }
    }
    return settings;
  }
  explicit Solvers(const IkProblem& problem)
      : numeric(problem.skeleton, pick(problem), with_chains_held(problem)),
        measure(problem.skeleton, problem.effectors, problem.settings) {
    for (const IkChain& chain : problem.chains) {
      chains.emplace_back(problem.skeleton, chain.joints, measure.position_tolerance(chain.effector), problem.settings.respect_limits);
    }
  }
};

IkSource::IkSource(std::unique_ptr<FrameSource> start, std::unique_ptr<IkTargetSource> targets,
                   std::shared_ptr<const IkProblem> problem, IkStarts starts, FrameRate rate, unsigned threads,
                   IkOutcomeSink& sink)
    : start_(std::move(start)),
      targets_(std::move(targets)),
      problem_(std::move(problem)),
      rate_(rate),
      per_frame_start_(starts.per_frame),
      threads_(per_frame_start_ ? std::max(1u, threads) : 1u),
      sink_(sink),
      previous_(std::move(starts.first)) {
  for (unsigned t = 0; t < threads_; ++t) solvers_.push_back(std::make_unique<Solvers>(*problem_));
}

IkSource::~IkSource() = default;

// The next `count` start frames from the start clip into values.
void IkSource::take_starts(std::size_t count, FrameValues& values) {
  const std::size_t dofs = problem_->skeleton.dof_count();
  std::size_t taken = 0;
  while (taken < count) {
    if (pending_first_ == pending_count_) {
      pending_count_ = start_->next(pending_);
      pending_first_ = 0;
      if (pending_count_ == 0) {
        throw InputError(locate(next_frame_ + taken, "the start clip has " + std::to_string(next_frame_ + taken) +
                                                         " frames and the targets more: start from one frame, or from one per "
                                                         "target frame"));
      }
    }
    const std::size_t n = std::min(count - taken, pending_count_ - pending_first_);
    std::copy_n(pending_.begin() + static_cast<std::ptrdiff_t>(pending_first_ * dofs), n * dofs,
                values.begin() + static_cast<std::ptrdiff_t>(taken * dofs));
    pending_first_ += n;
    taken += n;
  }
}

// The targets ended: so must the start clip, when each frame starts from its own.
void IkSource::check_start_ended() {
  if (!per_frame_start_) return;
  if (pending_first_ == pending_count_) {
    pending_count_ = start_->next(pending_);
    pending_first_ = 0;
  }
  if (pending_count_ > 0) {
    throw InputError(targets_->at_line(0, "the targets end after " + std::to_string(next_frame_) +
                                               " frames and the start clip goes on: start from one frame, or from one per "
                                               "target frame"));
  }
}

Diagnostic IkSource::locate(std::size_t frame, std::string message) const {
  // The block being solved starts at next_frame_ (advanced once it is done).
  const std::size_t first = next_frame_;
  if (frame >= first && frame - first < block_lines_.size()) return targets_->at_line(block_lines_[frame - first], std::move(message));
  return targets_->at_line(0, std::move(message));
}

void IkSource::solve_frame(Solvers& solvers, std::size_t frame, std::span<const IkGoal> goals, std::span<double> phi,
                           IkFrameOutcome& outcome) const {
  const IkProblem& problem = *problem_;
  if (problem.settings.respect_limits) {
    // A start outside the limits is brought inside first: the solver only moves within them.
    for (std::size_t d = 0; d < phi.size(); ++d) {
      if (const auto& limits = problem.skeleton.dofs()[d].limits) phi[d] = std::clamp(phi[d], limits->min, limits->max);
    }
  }
  solvers.all_goals.clear();
  outcome.has_target.clear();
  bool any = false;
  for (std::size_t e = 0; e < problem.effectors.size(); ++e) {
    solvers.all_goals.push_back(goals[problem.used[e]]);
    outcome.has_target.push_back(solvers.all_goals.back().active ? 1 : 0);
    any = any || solvers.all_goals.back().active;
  }
  outcome.targets = any;
  if (!any) {
    outcome.iterations = 0;
    outcome.effectors.assign(problem.effectors.size(), IkEffectorResult{0.0, 0.0, true});
    return;
  }
  solvers.numeric_goals.clear();
  for (const std::size_t e : problem.numeric) solvers.numeric_goals.push_back(solvers.all_goals[e]);
  const IkResult numeric = solvers.numeric.solve(solvers.numeric_goals, phi, frame);
  outcome.iterations = numeric.iterations;
  if (problem.chains.empty()) {
    outcome.effectors = numeric.effectors;
    return;
  }
  for (std::size_t c = 0; c < problem.chains.size(); ++c) {
    const IkGoal& goal = solvers.all_goals[problem.chains[c].effector];
    const bool turn_tip = problem.effectors[problem.chains[c].effector].orientation;
    if (goal.active) (void)solvers.chains[c].solve(goal.position, problem.chains[c].pole, phi, turn_tip ? &goal.orientation : nullptr);
  }
  outcome.effectors = solvers.measure.measure(solvers.all_goals, phi).effectors;
}

std::size_t IkSource::next(FrameValues& values) {
  const IkProblem& problem = *problem_;
  const std::size_t count = targets_->next(kBlockFrames, block_goals_, block_lines_);
  if (count == 0) {
    check_start_ended();
    return 0;
  }
  const std::size_t dofs = problem.skeleton.dof_count();
  const std::size_t n = problem.target_effectors;
  values.resize(count * dofs);
  outcomes_.resize(count);
  auto goals_of = [&](std::size_t i) { return std::span<const IkGoal>(block_goals_.data() + i * n, n); };
  if (per_frame_start_) {
    take_starts(count, values);
    // Each thread takes the next frame as it finishes one (frames differ in iterations); a frame's
    // result does not depend on which thread's solvers take it.
    std::atomic<std::size_t> next{0};
    parallel_for(threads_, threads_, [&](std::size_t t) {
      for (std::size_t i = next++; i < count; i = next++) {
        solve_frame(*solvers_[t], next_frame_ + i, goals_of(i), std::span<double>(values.data() + i * dofs, dofs), outcomes_[i]);
      }
    });
  } else {
    // Each frame from the one before: continuous through twists and Euler branches.
    for (std::size_t i = 0; i < count; ++i) {
      const std::span<double> phi(values.data() + i * dofs, dofs);
      std::copy(previous_.begin(), previous_.end(), phi.begin());
      solve_frame(*solvers_.front(), next_frame_ + i, goals_of(i), phi, outcomes_[i]);
      std::copy(phi.begin(), phi.end(), previous_.begin());
    }
  }
  for (std::size_t i = 0; i < count; ++i) sink_.frame(next_frame_ + i, outcomes_[i]);
  next_frame_ += count;
  return count;
}

}  // namespace posec
