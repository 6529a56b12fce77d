// The glTF reader's clip (gltf_clip_sampling.hpp).
#include "formats/gltf_clip_sampling.hpp"

#include <algorithm>
#include <cmath>

#include "formats/gltf_read_fault.hpp"
#include "posec/base/number_format.hpp"

namespace posec::gltf_read {

namespace {

// When the clip's frames fall.
struct FrameGrid {
  double start = 0.0;  // of the animated channels' keyframes
  double end = 0.0;
  bool any = false;      // some DoF is animated
  bool uniform = true;   // the frames are the keyframes of `reference`
  const std::vector<double>* reference = nullptr;  // the first channel's key times
  FrameRate rate = FrameRate::per_second(30.0);
  std::size_t frames = 1;
};

// The span of the keyframes, and whether every channel has the same ones.
FrameGrid keyframe_span(const std::vector<DofSource>& sources, const AnimationChannels& channels) {
  FrameGrid grid;
  for (const DofSource& source : sources) {
    const Sampler& s = channels.samplers.at({source.node, source.path});
    grid.start = grid.any ? std::min(grid.start, s.times.front()) : s.times.front();
    grid.end = grid.any ? std::max(grid.end, s.times.back()) : s.times.back();
    grid.any = true;
    if (grid.reference == nullptr) {
      grid.reference = &s.times;
    } else if (s.times != *grid.reference) {
      grid.uniform = false;
    }
  }
  return grid;
}

// The frames: the keyframes themselves when they are evenly spaced (their rate a whole number of
// frames per second when every key time is that, up to float32's rounding), else resampled.
void choose_rate(FrameGrid& grid) {
  if (grid.reference == nullptr || grid.reference->size() <= 1 || !grid.uniform) {
    grid.uniform = false;
    return;
  }
  const auto& t = *grid.reference;
  const double spacing = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(spacing > 0)) {  // every key at one time (repeated times): no rate to take from them
    grid.uniform = false;
    return;
  }
  // Keyframe times are float32: allow their rounding (a few steps of 2^-24 of the time) as well.
  auto fits = [&](const FrameRate& r, double slack) {
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double expected = t.front() + r.time(k);
      if (!(std::abs(t[k] - expected) <= std::max(slack, 8 * std::ldexp(std::abs(expected), -24)))) return false;
    }
    return true;
  };
  grid.uniform = fits(FrameRate::period(spacing), 1e-4 * spacing);
  const FrameRate whole = FrameRate::per_second(std::max(1.0, std::round(1.0 / spacing)));
  if (grid.uniform) grid.rate = fits(whole, 0.0) ? whole : FrameRate::period(spacing);
}

// Channels with keyframes of their own that all fall on one evenly spaced grid (a reduced
// animation's: each channel keeps some frames of the clip it came from) are sampled on that grid,
// its step the smallest gap between key times, a whole rate when every key time is on it: the
// frames of the clip they came from. False when the key times are on no such grid.
bool on_common_grid(FrameGrid& grid, const std::vector<DofSource>& sources, const AnimationChannels& channels) {
  std::vector<double> times;
  for (const DofSource& source : sources) {
    const Sampler& s = channels.samplers.at({source.node, source.path});
    times.insert(times.end(), s.times.begin(), s.times.end());
  }
  std::sort(times.begin(), times.end());
  const auto slack = [](double t) { return 8 * std::ldexp(std::max(std::abs(t), 1e-3), -24); };
  // The gaps between distinct key times; the grid's step is their greatest common divisor: the
  // smallest gap over the first m that puts every key time on the grid (up to the times' float32
  // rounding), m no larger than makes a grid a hundred times finer than the keys.
  std::vector<double> gaps;
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (times[k] - times[k - 1] > 2 * slack(times[k])) gaps.push_back(times[k] - times[k - 1]);
  }
  if (gaps.empty()) return false;
  const double smallest = *std::min_element(gaps.begin(), gaps.end());
  const double span = times.back() - times.front();
  const auto fits = [&](const FrameRate& r) {
    const double period = r.seconds_per_frame();
    for (const double t : times) {
      const double k = std::round((t - grid.start) / period);
      if (!(std::abs(grid.start + r.time(static_cast<std::size_t>(k)) - t) <= slack(t) + 1e-4 * period)) return false;
    }
    return true;
  };
  for (double m = 1.0; span / (smallest / m) <= 100.0 * static_cast<double>(gaps.size() + 1); m += 1.0) {
    const double candidate = smallest / m;
    if (!std::all_of(gaps.begin(), gaps.end(), [&](double gap) {
          return std::abs(gap / candidate - std::round(gap / candidate)) <= 0.01;
        })) {
      continue;
    }
    // Each gap is a whole number of steps: their sum over those numbers is a truer step than any
    // one gap (over thousands of steps the rounding of the times adds up).
    double sum = 0.0, steps = 0.0;
    for (const double gap : gaps) sum += gap, steps += std::round(gap / candidate);
    const double step = sum / steps;
    const FrameRate whole = FrameRate::per_second(std::max(1.0, std::round(1.0 / step)));
    if (fits(whole)) {
      grid.rate = whole;
      return true;
    }
    if (fits(FrameRate::period(step))) {
      grid.rate = FrameRate::period(step);
      return true;
    }
  }
  return false;
}

// How many frames: resampling must not make more than the data can justify (and the count must fit).
void count_frames(FrameGrid& grid, const std::vector<DofSource>& sources, const AnimationChannels& channels,
                  const GltfReadOptions& options, const std::string& path) {
  std::size_t keyframes = 0;
  for (const auto& [key, sampler] : channels.samplers) keyframes += sampler.times.size();
  // The bound is on the values resampling makes (frames × animated channels), against the
  // keyframes the file holds.
  const double limit = std::max(1e6, 100.0 * static_cast<double>(keyframes)) /
                       static_cast<double>(std::max<std::size_t>(sources.size(), 1));
  const double span = grid.end - grid.start;
  const double resampled_frames =
      options.sample_times ? static_cast<double>(options.sample_times->size()) : span * grid.rate.fps();
  if (!grid.uniform && grid.any && !(resampled_frames <= std::max(limit, 1.0))) {
    fail_at(path, channels.pointer, "resampling " + format_number(span) + " s at " + format_number(grid.rate.fps()) +
                                        " fps would make " + format_number(resampled_frames, 3) + " frames from " +
                                        std::to_string(keyframes) + " keyframes; resample at a lower rate");
  }
  if (options.sample_times) {
    grid.frames = options.sample_times->size();
  } else if (grid.any) {
    // The last frame is kept when it falls on the grid, up to the rounding of the times.
    grid.frames = grid.uniform ? grid.reference->size()
                               : static_cast<std::size_t>(std::floor(span * grid.rate.fps() + kOnTheGrid)) + 1;
    if (!grid.uniform && grid.reference == nullptr) grid.frames = 1;
  }
}

// Every quaternion DoF made unit, frame by frame; a zero one is refused at the sampler it came from.
void normalize_quaternions(const Skeleton& skeleton, const std::vector<DofSource>& sources,
                           const std::vector<const Sampler*>& source_samplers, const std::string& path, Clip& clip) {
  const std::size_t frames = clip.frame_count();
  for (std::uint32_t q : skeleton.quaternion_dofs()) {
    for (std::size_t f = 0; f < frames; ++f) {
      double* v = clip.values.data() + f * clip.dof_count + q;
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      if (!(n > 0)) {
        const std::string message = "a zero rotation quaternion in the animation at frame " + std::to_string(f);
        for (std::size_t k = 0; k < sources.size(); ++k) {
          if (sources[k].first_dof == q) fail_at(path, source_samplers[k]->pointer + "/output", message);
        }
        fail(path, message);
      }
      for (int i = 0; i < 4; ++i) v[i] /= n;
    }
  }
}

}  // namespace

void sample_clip(const Skeleton& skeleton, const std::vector<DofSource>& sources, const AnimationChannels& channels,
                 const GltfReadOptions& options, const std::string& path, const Warnings& warnings, Clip& clip) {
  clip.dof_count = skeleton.dof_count();
  FrameGrid grid = keyframe_span(sources, channels);
  choose_rate(grid);
  if (options.sample_times || options.resample) {
    grid.uniform = false;
    if (options.resample) grid.rate = *options.resample;
  } else if (!grid.uniform && grid.reference != nullptr && grid.reference->size() > 1 &&
             !on_common_grid(grid, sources, channels)) {
    warnings(path + ": the keyframes are not evenly spaced or differ between channels; resampled at 30 fps");
  }
  count_frames(grid, sources, channels, options, path);
  clip.rate = grid.rate;
  // Frame f's time in the animation's own clock.
  auto frame_time = [&](std::size_t f) {
    if (options.sample_times) return grid.start + (*options.sample_times)[f];
    return grid.uniform ? (*grid.reference)[f] : grid.start + grid.rate.time(f);
  };
  const std::vector<double> rest = skeleton.rest_pose();
  std::vector<const Sampler*> source_samplers;
  for (const DofSource& source : sources) source_samplers.push_back(&channels.samplers.at({source.node, source.path}));
  clip.values.reserve(grid.frames * clip.dof_count);
  for (std::size_t f = 0; f < grid.frames; ++f) {
    const double t = frame_time(f);
    std::span<double> phi = clip.append_frame(rest);
    for (std::size_t k = 0; k < sources.size(); ++k) source_samplers[k]->sample(t, phi.data() + sources[k].first_dof);
  }
  normalize_quaternions(skeleton, sources, source_samplers, path, clip);
}

}  // namespace posec::gltf_read
