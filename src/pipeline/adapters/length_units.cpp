// Lengths in another unit: the skeleton converted once, each block's length DoFs as it passes.
#include "posec/model/length_units.hpp"
#include "posec/pipeline/adapters.hpp"

namespace posec {

namespace {
class LengthConverted final : public FrameAdapter {
 public:
  LengthConverted(std::unique_ptr<FrameSource> inner, LengthUnit to) : FrameAdapter(std::move(inner)), to_(to) {}

  [[nodiscard]] const Skeleton& skeleton() override {
    if (!converted_) converted_ = with_length_unit(inner_->skeleton(), to_);
    return *converted_;
  }

  std::size_t next(FrameValues& values) override {
    const Skeleton& source = inner_->skeleton();
    piece_.dof_count = source.dof_count();
    piece_.values = std::move(values);
    piece_.frames = inner_->next(piece_.values);
    convert_clip_lengths(source, piece_, source.length_unit(), to_);
    values = std::move(piece_.values);
    return piece_.frames;
  }

 private:
  LengthUnit to_;
  std::optional<Skeleton> converted_;
  Clip piece_;
};
}  // namespace

std::unique_ptr<FrameSource> convert_lengths(std::unique_ptr<FrameSource> source, LengthUnit to) {
  if (source->skeleton().length_unit() == to) return source;
  return std::make_unique<LengthConverted>(std::move(source), to);
}

}  // namespace posec
