// --resample: the clip at another rate, interpolated (see resample_clip). Interpolation needs
// frames on both sides of every new one, so the clip is held whole.
#include "posec/model/resample.hpp"
#include "posec/pipeline/adapters.hpp"

namespace posec {

std::unique_ptr<FrameSource> resample(std::unique_ptr<FrameSource> source, FrameRate rate) {
  std::unique_ptr<HeldClip> held = hold_whole(std::move(source));
  Clip resampled = resample_clip(held->skeleton(), held->clip(), rate);
  held->clip() = std::move(resampled);
  return held;
}

std::unique_ptr<HeldClip> hold_whole(std::unique_ptr<FrameSource> source) {
  // A clip in memory already (a reader that read it whole, an adapter that held it) is not copied.
  if (auto* held = dynamic_cast<HeldClip*>(source.get())) {
    (void)source.release();
    return std::unique_ptr<HeldClip>(held);
  }
  Clip clip = read_whole(*source);
  return std::make_unique<HeldClip>(source->skeleton(), std::move(clip));
}

}  // namespace posec
