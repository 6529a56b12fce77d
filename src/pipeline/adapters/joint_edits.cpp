// Joint edits: the skeleton edited once, each block of frames gathered into its DoFs.
#include "posec/pipeline/adapters.hpp"

namespace posec {

namespace {
class EditedJoints final : public FrameAdapter {
 public:
  EditedJoints(std::unique_ptr<FrameSource> inner, const JointEdits& edits)
      : FrameAdapter(std::move(inner)), edited_(edit_joints(inner_->skeleton(), edits)) {}

  [[nodiscard]] const Skeleton& skeleton() override { return edited_.skeleton; }

  std::size_t next(FrameValues& values) override {
    const std::size_t count = inner_->next(original_);
    if (count == 0) return 0;
    edited_frames(edited_, original_, count, values);
    return count;
  }

 private:
  EditedSkeleton edited_;
  FrameValues original_;
};
}  // namespace

std::unique_ptr<FrameSource> edited_joints(std::unique_ptr<FrameSource> source, const JointEdits& edits) {
  if (edits.empty()) return source;
  return std::make_unique<EditedJoints>(std::move(source), edits);
}

}  // namespace posec
