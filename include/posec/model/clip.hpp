// A clip: Φ for every frame, frames in one contiguous row-major array (frames × DoFs).
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <string>
#include <memory>
#include <vector>

namespace posec {

// The frame rates posec reads and writes (every reader refuses others, and so do the options).
inline constexpr double kMinFps = 1e-6;
inline constexpr double kMaxFps = 1e6;

// When resampling, the source's last frame is kept when it falls on the new grid within this
// fraction of a frame (a BVH's Frame Time of 0.0333333 s resampled at 30 fps keeps its last frame).
inline constexpr double kOnTheGrid = 1e-3;

// A clip's frame rate in the form its source gives it: frames per second (pose JSON's "fps",
// --fps) or seconds per frame (BVH's Frame Time, the spacing of a CSV's time column). A writer of
// the same form gives back the same digits; the other form is computed.
class FrameRate {
 public:
  static FrameRate per_second(double fps) { return FrameRate(fps, true); }
  static FrameRate period(double seconds) { return FrameRate(seconds, false); }

  [[nodiscard]] bool given_per_second() const { return per_second_; }
  [[nodiscard]] double fps() const { return per_second_ ? value_ : 1.0 / value_; }
  [[nodiscard]] double seconds_per_frame() const { return per_second_ ? 1.0 / value_ : value_; }
  // The time of a frame: frame / fps, or frame · period, from the value as given.
  [[nodiscard]] double time(std::size_t frame) const {
    const auto f = static_cast<double>(frame);
    return per_second_ ? f / value_ : f * value_;
  }
  friend bool operator==(const FrameRate&, const FrameRate&) = default;

 private:
  FrameRate(double value, bool per_second) : value_(value), per_second_(per_second) {}
  double value_ = 30.0;
  bool per_second_ = true;
};

// An allocator whose vectors leave the elements a resize adds unwritten (default-initialised)
// rather than zeroed. A clip's values are each written before they are read, and a reader that
// fills the array on several threads should have each thread fault in the pages it writes,
// rather than one thread zero them all first.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
  using value_type = T;
  UninitializedAllocator() = default;
  template <class U>
  explicit UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
  template <class U>
  struct rebind {
    using other = UninitializedAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

// A clip's frames × DoFs values.
using FrameValues = std::vector<double, UninitializedAllocator<double>>;

struct Clip {
  std::string name;
  FrameRate rate = FrameRate::per_second(30.0);
  std::size_t dof_count = 0;
  std::size_t frames = 0;
  FrameValues values;  // frames × dof_count, in the skeleton's units

  [[nodiscard]] std::size_t frame_count() const { return frames; }
  // Appends one frame and returns it.
  std::span<double> append_frame(std::span<const double> initial) {
    values.insert(values.end(), initial.begin(), initial.end());
    ++frames;
    return {values.data() + (frames - 1) * dof_count, dof_count};
  }
  // Appends the first `count` frames of `piece`, taking its storage when the clip has none yet
  // (nor room reserved for more).
  void append_piece(FrameValues& piece, std::size_t count) {
    const std::size_t size = count * dof_count;
    if (values.empty() && values.capacity() < size) {
      piece.resize(size);
      values = std::move(piece);
      piece = {};
    } else {
      values.insert(values.end(), piece.begin(), piece.begin() + static_cast<std::ptrdiff_t>(size));
    }
    frames += count;
  }
  [[nodiscard]] std::span<const double> frame(std::size_t index) const {
    return {values.data() + index * dof_count, dof_count};
  }
  [[nodiscard]] std::span<double> frame(std::size_t index) {
    return {values.data() + index * dof_count, dof_count};
  }
};

}  // namespace posec
