// A pose file (JSON or CSV) as a frame source, parsed a piece at a time as it is pulled.
#include <cmath>

#include "posec/formats/format_table.hpp"
#include "formats/pose_finish.hpp"
#include "posec/formats/pose_reader.hpp"

namespace posec {

namespace {

// A pose CSV's rows are parsed on the run's threads.
PoseReadOptions with_threads(const ReadOptions& options) {
  PoseReadOptions pose = options.pose;
  pose.threads = options.threads;
  return pose;
}

class PoseSource final : public FrameSource {
 public:
  PoseSource(InputStream& input, std::string head, const Skeleton& skeleton, const ReadOptions& options)
      : input_(input),
        skeleton_(skeleton),
        stream_(open_pose_stream(input, std::move(head), skeleton, with_threads(options), options.warnings)) {}

  [[nodiscard]] const Skeleton& skeleton() override { return skeleton_; }
  [[nodiscard]] FrameRate rate() override { return stream_->rate(); }
  [[nodiscard]] bool rate_final() override {
    prime();
    return ended_ || stream_->rate_final();
  }

  // Rows of mocap are about the same length, so the first piece tells how many the file holds. A
  // guess a little high costs only address space: the tracks' pages are touched as they fill.
  [[nodiscard]] std::size_t expected_frames() override {
    prime();
    const std::uint64_t read = stream_->bytes_read();
    if (ended_ || !input_.size() || read == 0 || read >= *input_.size()) return primed_count_;
    const double estimate = static_cast<double>(primed_count_) * static_cast<double>(*input_.size()) /
                            static_cast<double>(read);
    return static_cast<std::size_t>(std::ceil(estimate * 1.02));
  }

  std::size_t next(FrameValues& values) override {
    if (primed_ready_) {
      primed_ready_ = false;
      values = std::move(primed_);
      return primed_count_;
    }
    return pull(values);
  }

  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return stream_->locate(frame, std::move(message));
  }

 private:
  void prime() {
    if (primed_ready_ || pulled_) return;
    primed_count_ = pull(primed_);
    primed_ready_ = true;
  }
  std::size_t pull(FrameValues& values) {
    pulled_ = true;
    if (ended_) return 0;
    const std::size_t count = stream_->next(values);
    ended_ = count == 0;
    return count;
  }

  InputStream& input_;
  const Skeleton& skeleton_;
  std::unique_ptr<PoseStream> stream_;
  FrameValues primed_;  // the first piece, read to estimate the rest
  std::size_t primed_count_ = 0;
  bool primed_ready_ = false;
  bool pulled_ = false;
  bool ended_ = false;
};

}  // namespace

std::unique_ptr<FrameSource> open_pose_file(InputStream& input, std::string head, const Skeleton& skeleton,
                                            const ReadOptions& options) {
  return std::make_unique<PoseSource>(input, std::move(head), skeleton, options);
}

}  // namespace posec

namespace posec {

// A pose CSV is read as it is parsed, so a long clip is checked in little memory.
void check_pose_csv_file(InputStream& input, std::string head, const CheckOptions& options) {
  if (options.skeleton == nullptr) {
    check_pose_csv_structure(input, std::move(head), options.problems, options.read.threads);
    return;
  }
  PoseReadOptions pose = with_threads(options.read);
  pose.keep_going = options.problems;
  const auto poses = open_pose_stream(input, std::move(head), *options.skeleton, pose, options.read.warnings);
  FrameValues frames;
  while (poses->next(frames) != 0) {
  }
}

void check_pose_json_file(InputStream& input, std::string head, const CheckOptions& options) {
  input.read_rest(head);
  if (options.skeleton != nullptr) {
    (void)read_pose(PoseFormat::Json, head, input.display_name(), *options.skeleton, {}, options.read.warnings);
  } else {
    check_pose_structure(PoseFormat::Json, head, input.display_name());
  }
}

}  // namespace posec
