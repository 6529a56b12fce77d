// --fps: the same frames under another rate.
#include "posec/pipeline/adapters.hpp"

namespace posec {

namespace {
class RelabelledRate final : public FrameAdapter {
 public:
  RelabelledRate(std::unique_ptr<FrameSource> inner, FrameRate rate) : FrameAdapter(std::move(inner)), rate_(rate) {}
  [[nodiscard]] FrameRate rate() override { return rate_; }
  [[nodiscard]] bool rate_final() override { return true; }

 private:
  FrameRate rate_;
};
}  // namespace

std::unique_ptr<FrameSource> relabel_rate(std::unique_ptr<FrameSource> source, FrameRate rate) {
  return std::make_unique<RelabelledRate>(std::move(source), rate);
}

}  // namespace posec
