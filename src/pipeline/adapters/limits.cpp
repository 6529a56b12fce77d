// DoF limits applied to each block as it passes; an error is placed where the source holds the
// frame (a line, a JSON pointer).
#include <algorithm>

#include "posec/pipeline/adapters.hpp"

namespace posec {

namespace {
class LimitedFrames final : public FrameAdapter {
 public:
  LimitedFrames(std::unique_ptr<FrameSource> inner, LimitPolicy policy, std::string name, Warnings warnings)
      : FrameAdapter(std::move(inner)), enforcer_(inner_->skeleton(), policy, std::move(name), std::move(warnings)) {}

  std::size_t next(FrameValues& values) override {
    const std::size_t count = inner_->next(values);
    if (count == 0) {
      if (!finished_) enforcer_.finish(frames_);
      finished_ = true;
      return 0;
    }
    enforcer_.apply(std::span<double>(values.data(), count * inner_->skeleton().dof_count()), frames_,
                    [this](std::size_t frame, std::string message) { return inner_->locate(frame, std::move(message)); });
    frames_ += count;
    return count;
  }

 private:
  LimitEnforcer enforcer_;
  std::size_t frames_ = 0;
  bool finished_ = false;
};
}  // namespace

std::unique_ptr<FrameSource> enforce_limits(std::unique_ptr<FrameSource> source, LimitPolicy policy, std::string name,
                                            Warnings warnings) {
  if (policy == LimitPolicy::Ignore) return source;
  const auto& dofs = source->skeleton().dofs();
  if (std::none_of(dofs.begin(), dofs.end(), [](const Dof& dof) { return dof.limits.has_value(); })) return source;
  return std::make_unique<LimitedFrames>(std::move(source), policy, std::move(name), std::move(warnings));
}

}  // namespace posec
