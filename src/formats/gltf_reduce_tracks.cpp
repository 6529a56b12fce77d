// Keyframe reduction (gltf_reduce_tracks.hpp).
#include "formats/gltf_reduce_tracks.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <optional>
#include <tuple>

#include "formats/gltf_cubic_fit.hpp"
#include "formats/gltf_meshopt.hpp"
#include "formats/gltf_shared_inputs.hpp"
#include "model/trs.hpp"
#include "posec/base/error.hpp"
#include "posec/base/number_format.hpp"
#include "posec/base/parallel.hpp"

namespace posec::gltf_write {

namespace {

constexpr int kWidth[3] = {3, 4, 3};
// Segments longer than this are split at their middle before the worst frame is looked for, so
// that choosing keys costs N log N however the track runs.
constexpr std::uint32_t kLongestSegment = 4096;
constexpr unsigned kRounds = 8;
// Verifications that give keys where joints are off, before shares are halved instead.
constexpr unsigned kInsertRounds = 16;
// Frames the levers are measured on, at most: they only share the tolerance out; the verification
// measures every frame.
constexpr std::size_t kLeverFrames = 20000;

const Track& track_of(const NodeTracks& t, int path) { return path == 0 ? t.translation : path == 1 ? t.rotation : t.scale; }

// The node's rest value of a path, what a player shows where no channel drives it.
void rest_value(const NodeTree& tree, std::size_t node, int path, double out[4]) {
  const Trs& rest = tree.rest[node];
  const double* v = path == 0 ? rest.translation.data() : path == 1 ? rest.rotation.data() : rest.scale.data();
  for (int k = 0; k < kWidth[path]; ++k) out[k] = v[k];
}

// One track's values and how its error becomes a world distance.
struct TrackView {
  const float* values = nullptr;  // the sampled values, what the keys must reproduce
  int path = 0;
  double lever = 0.0;             // metres per unit of the track's own error
  const float* stored = nullptr;  // what a player reads of the keys (quantised values), or null: values
};

// Per node and path (translation, rotation, scale): what a player decodes of a quantised track's
// values, every frame; empty for a track stored as sampled.
using StoredTracks = std::vector<std::array<std::vector<float>, 3>>;

const float* stored_of(const StoredTracks& stored, std::size_t node, int path) {
  const std::vector<float>& values = stored[node][static_cast<std::size_t>(path)];
  return values.empty() ? nullptr : values.data();
}

// Spherical interpolation as three.js's Quaternion.slerpFlat makes it: the result normalised only
// where the two are so close that it falls back to a linear blend. Quantised rotations are a little
// off unit length, and this is what a player then shows (a normalising player comes nearer the
// unquantised rotation, not farther).
void slerp_as_players(const float* a, const float* b, double t, double out[4]) {
  double s = 1.0 - t;
  const double cos = a[0] * static_cast<double>(b[0]) + a[1] * static_cast<double>(b[1]) +
                     a[2] * static_cast<double>(b[2]) + a[3] * static_cast<double>(b[3]);
  const double dir = cos >= 0.0 ? 1.0 : -1.0;
  const double sqr_sin = 1.0 - cos * cos;
  if (sqr_sin > 2.220446049250313e-16) {
    const double sin = std::sqrt(sqr_sin);
    const double len = std::atan2(sin, cos * dir);
    s = std::sin(s * len) / sin;
    t = std::sin(t * len) / sin;
  }
  const double t_dir = t * dir;
  for (int k = 0; k < 4; ++k) out[k] = a[k] * s + b[k] * t_dir;
  if (s == 1.0 - t) {
    const double f = 1.0 / std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
    for (int k = 0; k < 4; ++k) out[k] *= f;
  }
}

// The track's value at frame f, as a player interpolates between the keys at frames a ≤ f ≤ b.
void interpolate(const TrackView& v, const std::vector<float>& times, std::size_t a, std::size_t b, std::size_t f,
                 double out[4]) {
  const int w = kWidth[v.path];
  const float* stored = v.stored != nullptr ? v.stored : v.values;
  const float* p = stored + a * static_cast<std::size_t>(w);
  const float* q = stored + b * static_cast<std::size_t>(w);
  if (f == a || a == b) {
    for (int k = 0; k < w; ++k) out[k] = p[k];
    return;
  }
  if (f == b) {
    for (int k = 0; k < w; ++k) out[k] = q[k];
    return;
  }
  const double ta = times[a], tb = times[b];
  const double u = tb > ta ? (static_cast<double>(times[f]) - ta) / (tb - ta) : 0.0;
  if (v.path == 1) {
    slerp_as_players(p, q, u, out);
    return;
  }
  for (int k = 0; k < w; ++k) out[k] = p[k] + (static_cast<double>(q[k]) - p[k]) * u;
}

// interpolate for the frames between two keys in order, for the key choice and the verification:
// what depends only on the keys worked out once, and a rotation's angle stepped from frame to
// frame by the sine and cosine of one frame's step (the frames evenly spaced, as the source's are),
// where slerp_as_players takes two sines a frame. Within 1e-12 of it, far inside the millionth of
// the tolerance the verification keeps in hand (violations).
class Segment {
 public:
  Segment(const TrackView& v, const std::vector<float>& times, std::size_t a, std::size_t b)
      : v_(v), times_(times), a_(a), b_(b) {
    if (v.path != 1 || a == b) return;
    const float* stored = v.stored != nullptr ? v.stored : v.values;
    p_ = stored + 4 * a;
    q_ = stored + 4 * b;
    const double cos = p_[0] * static_cast<double>(q_[0]) + p_[1] * static_cast<double>(q_[1]) +
                       p_[2] * static_cast<double>(q_[2]) + p_[3] * static_cast<double>(q_[3]);
    dir_ = cos >= 0.0 ? 1.0 : -1.0;
    const double sqr_sin = 1.0 - cos * cos;
    spherical_ = sqr_sin > 2.220446049250313e-16;
    if (!spherical_) return;
    sin_ = std::sqrt(sqr_sin);
    len_ = std::atan2(sin_, cos * dir_);
    const double step = len_ / static_cast<double>(b - a);
    step_cos_ = std::cos(step), step_sin_ = std::sin(step);
    len_cos_ = std::cos(len_), len_sin_ = std::sin(len_);
  }

  [[nodiscard]] std::size_t first() const { return a_; }
  [[nodiscard]] std::size_t last() const { return b_; }

  // Frame f's value; f one after the last asked for steps the angle, any other is worked out.
  void at(std::size_t f, double out[4]) {
    if (v_.path != 1 || f == a_ || f == b_ || a_ == b_) {
      interpolate(v_, times_, a_, b_, f, out);
      return;
    }
    const double ta = times_[a_], tb = times_[b_];
    double t = tb > ta ? (static_cast<double>(times_[f]) - ta) / (tb - ta) : 0.0;
    double s = 1.0 - t;
    if (spherical_) {
      if (f == last_ + 1) {
        // φ = (f − a) · step: its sine and cosine turned on by one step.
        const double c = phi_cos_ * step_cos_ - phi_sin_ * step_sin_;
        phi_sin_ = phi_sin_ * step_cos_ + phi_cos_ * step_sin_;
        phi_cos_ = c;
      } else {
        const double phi = static_cast<double>(f - a_) * len_ / static_cast<double>(b_ - a_);
        phi_cos_ = std::cos(phi), phi_sin_ = std::sin(phi);
      }
      last_ = f;
      s = (len_sin_ * phi_cos_ - len_cos_ * phi_sin_) / sin_;  // sin(len − φ) / sin len
      t = phi_sin_ / sin_;
    }
    const double t_dir = t * dir_;
    for (int k = 0; k < 4; ++k) out[k] = p_[k] * s + q_[k] * t_dir;
    if (!spherical_) {
      const double n = 1.0 / std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
      for (int k = 0; k < 4; ++k) out[k] *= n;
    }
  }

 private:
  const TrackView& v_;
  const std::vector<float>& times_;
  std::size_t a_, b_;
  const float* p_ = nullptr;
  const float* q_ = nullptr;
  double dir_ = 1.0, sin_ = 0.0, len_ = 0.0;
  double step_cos_ = 1.0, step_sin_ = 0.0, len_cos_ = 1.0, len_sin_ = 0.0;
  double phi_cos_ = 1.0, phi_sin_ = 0.0;
  std::size_t last_ = SIZE_MAX - 1;  // the frame asked for last
  bool spherical_ = false;
};

// How far (metres, at most) a scale track playing `got` instead of frame f's own value moves the
// points under it: the largest relative change of a component, times the lever.
inline double scale_error(const TrackView& v, std::size_t f, const double got[4]) {
  const float* want = v.values + f * 3;
  double e = 0.0;
  for (int k = 0; k < 3; ++k) {
    e = std::max(e, std::abs(got[k] - want[k]) / std::max(std::abs(static_cast<double>(want[k])), 1e-12));
  }
  return e * v.lever;
}

// For the key choice, where only comparisons with a budget count: a measure of the error that
// orders errors as track_error does without its arc sine and square root (|Δq|² of a rotation, the
// nearer of ±want; |Δ|² of a translation; a scale's own error), and the measure of a budget.
// Inline: the key choice calls it for every frame of every segment it tries.
inline double error_measure(const TrackView& v, std::size_t f, const double got[4]) {
  if (v.path == 2) return scale_error(v, f, got);
  const float* want = v.values + f * static_cast<std::size_t>(kWidth[v.path]);
  const double sign = v.path == 1 && got[0] * want[0] + got[1] * want[1] + got[2] * want[2] + got[3] * want[3] < 0.0 ? -1.0 : 1.0;
  double d2 = 0.0;
  for (int k = 0; k < kWidth[v.path]; ++k) d2 += (got[k] - sign * want[k]) * (got[k] - sign * want[k]);
  return d2;
}

// How far (metres, at most) the points under the track move when it plays `got` instead of frame
// f's own value.
double track_error(const TrackView& v, std::size_t f, const double got[4]) {
  if (v.path == 2) return scale_error(v, f, got);
  const double d2 = error_measure(v, f, got);
  // The rotation between them turns by 4·asin(|Δq| / 2), and a point at the lever moves at most
  // that angle times the lever.
  return (v.path == 1 ? 4.0 * std::asin(std::min(1.0, 0.5 * std::sqrt(d2))) : std::sqrt(d2)) * v.lever;
}

double budget_measure(const TrackView& v, double budget) {
  if (v.path == 1) {
    // 4·asin(|Δq| / 2)·lever ≤ budget ⟺ |Δq|² ≤ (2·sin(budget / (4·lever)))², while the angle is
    // below a quarter turn; beyond it every rotation is within the budget.
    const double a = budget / (4.0 * v.lever);
    if (!(a < 1.5707963267948966)) return INFINITY;
    return 4.0 * std::sin(a) * std::sin(a);
  }
  if (v.path == 0) return (budget / v.lever) * (budget / v.lever);
  return budget;
}

// The frames kept of one track: the first and the last, and each segment split at its worst frame
// until no frame of it is more than `budget` off.
// Empty once more than `most` keys would be needed: keys that cost more than the track's other
// choice are not worth finding (noisy tracks that keep most frames stop a good way short).
template <typename SegmentOf>
std::vector<std::uint32_t> choose_keys(const TrackView& v, const std::vector<float>& times, double budget,
                                       std::size_t most) {
  const auto n = static_cast<std::uint32_t>(times.size());
  std::vector<std::uint8_t> keep(n, 0);
  keep[0] = 1;
  keep[n - 1] = 1;
  std::size_t kept = 2;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> segments;
  const double limit = budget_measure(v, budget);
  for (std::uint32_t a = 0; a + 1 < n; a += kLongestSegment) {
    const std::uint32_t b = std::min(n - 1, a + kLongestSegment);
    kept += keep[b] == 0 ? 1 : 0;
    keep[b] = 1;
    segments.emplace_back(a, b);
  }
  double got[4];
  while (!segments.empty()) {
    const auto [a, b] = segments.back();
    segments.pop_back();
    std::uint32_t worst = 0;
    double worst_error = limit;
    SegmentOf segment(v, times, a, b);
    for (std::uint32_t f = a + 1; f < b; ++f) {
      segment.at(f, got);
      const double e = error_measure(v, f, got);
      if (e > worst_error) worst_error = e, worst = f;
    }
    if (worst == 0) continue;
    if (++kept > most) return {};
    keep[worst] = 1;
    segments.emplace_back(a, worst);
    segments.emplace_back(worst, b);
  }
  std::vector<std::uint32_t> keys;
  for (std::uint32_t f = 0; f < n; ++f) {
    if (keep[f] != 0) keys.push_back(f);
  }
  return keys;
}

// A CUBICSPLINE segment between frames a and b for the key choice: its tangents fitted to the
// frames between, the frames evaluated as players do. It blends quaternion components, which the
// sampled rotations allow: each is on the side of the one before (track_clip).
class CubicSegment {
 public:
  CubicSegment(const TrackView& v, const std::vector<float>& times, std::size_t a, std::size_t b)
      : v_(v), times_(times), a_(a), b_(b) {
    fit_tangents(v.values, kWidth[v.path], times, a, b, leaving_, arriving_);
  }
  void at(std::size_t f, double out[4]) const {
    const int w = kWidth[v_.path];
    hermite_as_players(v_.values + a_ * static_cast<std::size_t>(w), leaving_, arriving_,
                       v_.values + b_ * static_cast<std::size_t>(w), w, times_[a_], times_[b_], times_[f], v_.path == 1, out);
  }

 private:
  const TrackView& v_;
  const std::vector<float>& times_;
  std::size_t a_, b_;
  float leaving_[4] = {0, 0, 0, 0}, arriving_[4] = {0, 0, 0, 0};
};

// A cubic track's tangents for its keys: per key its in-tangent, then its out-tangent (w floats
// each; the first key's in-tangent and the last's out-tangent, which no segment uses, zero).
std::vector<float> cubic_tangents(const TrackView& v, const std::vector<float>& times, const std::vector<std::uint32_t>& keys) {
  const auto w = static_cast<std::size_t>(kWidth[v.path]);
  std::vector<float> tangents(2 * w * keys.size(), 0.0F);
  for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
    fit_tangents(v.values, kWidth[v.path], times, keys[k], keys[k + 1], &tangents[(2 * k + 1) * w], &tangents[(2 * k + 2) * w]);
  }
  return tangents;
}

// The track's value at frame f, in the segment that starts at its s-th key (the last key: on it),
// LINEAR or, with tangents, CUBICSPLINE.
void play_keys(const TrackView& v, const std::vector<float>& times, const std::vector<std::uint32_t>& keys,
               const std::vector<float>& tangents, std::size_t s, std::size_t f, double out[4]) {
  const std::size_t a = keys[s], b = s + 1 < keys.size() ? keys[s + 1] : keys[s];
  if (tangents.empty() || a == b || f == a || f == b) {
    interpolate(v, times, a, b, f, out);
    return;
  }
  const auto w = static_cast<std::size_t>(kWidth[v.path]);
  hermite_as_players(v.values + a * w, &tangents[(2 * s + 1) * w], &tangents[(2 * s + 2) * w], v.values + b * w,
                     kWidth[v.path], times[a], times[b], times[f], v.path == 1, out);
}

// Every node's local matrix at one frame, from the tracks as sampled or as played from their keys.
class Playback {
 public:
  // `stored`: per node and path, a quantised track's decoded values (or empty), played instead of
  // the sampled ones when keys are given.
  Playback(const NodeTree& tree, const ClipTracks& tracks, const StoredTracks* stored = nullptr)
      : tree_(tree), tracks_(tracks), stored_(stored), world_(tree.size()), views_(3 * tree.size()),
        segments_(3 * tree.size()) {
    for (std::size_t node = 0; node < tree.size(); ++node) {
      for (int path = 0; path < 3; ++path) {
        TrackView& view = views_[3 * node + static_cast<std::size_t>(path)];
        view = {track_of(tracks.nodes[node], path).values.data(), path, 0.0, nullptr};
        if (stored_ != nullptr) view.stored = stored_of(*stored_, node, path);
      }
    }
  }

  // World matrices at frame f; `keys` null: the sampled values. A LINEAR rotation between two
  // keys is stepped from frame to frame (Segment) while f goes up one at a time.
  const std::vector<Affine>& at(std::size_t f, const ReducedClip* keys, std::vector<std::array<std::size_t, 3>>* cursor) {
    for (std::size_t node = 0; node < tree_.size(); ++node) {
      Trs trs = tree_.rest[node];
      for (int path = 0; path < 3; ++path) {
        const std::size_t t = 3 * node + static_cast<std::size_t>(path);
        if (!track_of(tracks_.nodes[node], path).varying) continue;
        double v[4];
        if (keys == nullptr) {
          const TrackView sampled{views_[t].values, path, 0.0, nullptr};
          interpolate(sampled, tracks_.times, f, f, f, v);
        } else {
          const std::vector<std::uint32_t>& k = keys->keys[node][static_cast<std::size_t>(path)];
          if (k.empty()) continue;  // dropped: the rest value
          std::size_t& s = (*cursor)[node][static_cast<std::size_t>(path)];
          while (s + 2 < k.size() && k[s + 1] < f) ++s;
          const std::vector<float>& tangents = keys->tangents[node][static_cast<std::size_t>(path)];
          if (path == 1 && tangents.empty() && k.size() > 1) {
            std::optional<Segment>& segment = segments_[t];
            if (!segment || segment->first() != k[s] || segment->last() != k[s + 1]) {
              segment.emplace(views_[t], tracks_.times, k[s], k[s + 1]);
            }
            segment->at(f, v);
          } else {
            play_keys(views_[t], tracks_.times, k, tangents, s, f, v);
          }
        }
        if (path == 0) trs.translation = {v[0], v[1], v[2]};
        if (path == 1) trs.rotation = {v[0], v[1], v[2], v[3]};
        if (path == 2) trs.scale = {v[0], v[1], v[2]};
      }
      const int parent = tree_.parent[node];
      compose_trs(parent < 0 ? nullptr : &world_[static_cast<std::size_t>(parent)], trs, world_[node]);
    }
    return world_;
  }

 private:
  const NodeTree& tree_;
  const ClipTracks& tracks_;
  const StoredTracks* stored_;
  std::vector<Affine> world_;
  std::vector<TrackView> views_;                // per node and path: what a player reads of it
  std::vector<std::optional<Segment>> segments_;  // per node and path: the rotation's last segment
};

// A unit quaternion as normalised integers of `bits` (8 or 16): of the roundings up and down of
// each component, the one nearest unit length (glTF wants unit rotations; players do not
// normalise), then nearest the value. Writes the integers and what a player decodes of them.
void quantize(const float* q, int bits, std::int16_t* out, float* decoded) {
  const double levels = bits == 8 ? 127.0 : 32767.0;
  double best = INFINITY;
  for (int pick = 0; pick < 16; ++pick) {
    double c[4], length = 0.0, off = 0.0;
    for (int k = 0; k < 4; ++k) {
      const double x = static_cast<double>(q[k]) * levels;
      c[k] = (pick >> k & 1) != 0 ? std::ceil(x) : std::floor(x);
      length += (c[k] / levels) * (c[k] / levels);
      off += (c[k] - x) * (c[k] - x);
    }
    const double score = std::abs(std::sqrt(length) - 1.0) * levels * 4.0 + std::sqrt(off);
    if (score < best) {
      best = score;
      for (int k = 0; k < 4; ++k) {
        out[k] = static_cast<std::int16_t>(c[k]);
        decoded[k] = static_cast<float>(c[k] * (1.0 / levels));
      }
    }
  }
}

// The quantised values alone put a joint too far: with every frame kept, nothing else is left.
// Thrown for each level of quantisation reduce_clip tries; past the last one (rotations as floats),
// only meshopt's rounding of the translations is left to blame.
class QuantisationTooCoarse : public InputError {
 public:
  using InputError::InputError;
};

[[noreturn]] void quantisation_too_coarse(const NodeTree& tree, std::size_t joint, double error,
                                         const ReductionOptions& options) {
  throw QuantisationTooCoarse(in_options(option_ref("compress") + " meshopt: the rounded translations alone put joint \"" +
                                         tree.names[joint] + "\" up to " + format_number(error, 3) +
                                         " m from the animation, more than " + option_ref("optimize") + " " +
                                         format_number(options.tolerance, 6) + " m allows; compress without " +
                                         option_ref("optimize") + " or allow more"));
}

// The bytes of a value's component: a quantised rotation's are bytes at 8 bits, else shorts (the
// QUATERNION filter's too); all else floats.
std::size_t value_bytes(const Track& track) {
  return track.bits == 8 && track.filter == nullptr ? 1 : track.bits != 0 ? 2 : 4;
}

// The bytes the keys take: values (4 a float, 2 or 1 a quantised rotation component) and inputs (4
// a time, and the JSON of an accessor and its buffer view for each input but the first). `all`:
// as if every track kept every frame.
std::size_t key_bytes(const ClipTracks& tracks, const ReducedClip& reduced, bool all) {
  constexpr std::size_t kInputJsonBytes = 160;
  const std::size_t frames = tracks.times.size();
  std::map<std::vector<std::uint32_t>, bool> inputs;
  std::size_t bytes = all ? 4 * frames : 0;
  for (std::size_t node = 0; node < tracks.nodes.size(); ++node) {
    for (int path = 0; path < 3; ++path) {
      const Track& track = track_of(tracks.nodes[node], path);
      if (!track.varying) continue;
      const std::size_t value = static_cast<std::size_t>(kWidth[path]) * value_bytes(track);
      if (all) {
        bytes += frames * value;
        continue;
      }
      const auto& keys = reduced.keys[node][static_cast<std::size_t>(path)];
      if (keys.empty()) continue;  // dropped
      bytes += keys.size() * value * (reduced.tangents[node][static_cast<std::size_t>(path)].empty() ? 1 : 3);
      if (inputs.emplace(keys, true).second) bytes += 4 * keys.size() + (inputs.size() > 1 ? kInputJsonBytes : 0);
    }
  }
  return bytes;
}

double column_norm(const Affine& w, int c) { return std::sqrt(w(0, c) * w(0, c) + w(1, c) * w(1, c) + w(2, c) * w(2, c)); }
double largest_scale(const Affine& w) { return std::max({column_norm(w, 0), column_norm(w, 1), column_norm(w, 2)}); }

// Per node: the farthest a joint point below it (its shell included) gets from its origin, and its
// parent's largest scale, over (a sample of) the sampled frames.
void measure_levers(const NodeTree& tree, const ClipTracks& tracks, double shell, std::vector<double>& lever,
                    std::vector<double>& parent_scale) {
  const std::size_t nodes = tree.size();
  lever.assign(nodes, 0.0);
  parent_scale.assign(nodes, 1.0);
  Playback playback(tree, tracks);
  const std::size_t frames = tracks.times.size();
  const std::size_t step = std::max<std::size_t>(1, frames / kLeverFrames);
  for (std::size_t f = 0; f < frames; f += step) {
    const std::vector<Affine>& w = playback.at(f, nullptr, nullptr);
    for (std::size_t node = 0; node < nodes; ++node) {
      if (tree.parent[node] >= 0) {
        parent_scale[node] = std::max(parent_scale[node], largest_scale(w[static_cast<std::size_t>(tree.parent[node])]));
      }
    }
    for (const int joint : tree.joint_node) {
      const auto j = static_cast<std::size_t>(joint);
      const double reach = shell * largest_scale(w[j]);
      for (int a = joint; a >= 0; a = tree.parent[static_cast<std::size_t>(a)]) {
        const Affine& wa = w[static_cast<std::size_t>(a)];
        const double d = std::hypot(w[j](0, 3) - wa(0, 3), w[j](1, 3) - wa(1, 3), w[j](2, 3) - wa(2, 3));
        lever[static_cast<std::size_t>(a)] = std::max(lever[static_cast<std::size_t>(a)], d + reach);
      }
    }
  }
}

// Per node: the most varying tracks on a path from a root through it down to a leaf.
std::vector<std::size_t> tracks_on_paths(const NodeTree& tree, const ClipTracks& tracks) {
  const std::size_t nodes = tree.size();
  std::vector<std::size_t> down(nodes, 0), most(nodes, 0);
  for (std::size_t node = 0; node < nodes; ++node) {
    std::size_t own = 0;
    for (int path = 0; path < 3; ++path) own += track_of(tracks.nodes[node], path).varying ? 1 : 0;
    down[node] = own + (tree.parent[node] < 0 ? 0 : down[static_cast<std::size_t>(tree.parent[node])]);
    most[node] = down[node];
  }
  for (std::size_t node = nodes; node-- > 0;) {
    if (tree.parent[node] >= 0) {
      auto& up = most[static_cast<std::size_t>(tree.parent[node])];
      up = std::max(up, most[node]);
    }
  }
  return most;
}

// The verification's record, per frame: the largest distance of a joint point from where the
// track-per-frame animation puts it, and the joint's node.
struct FrameErrors {
  std::vector<double> error;
  std::vector<std::uint32_t> joint;
};

// Frames [first, end) of some ranges, in order, apart.
using FrameRanges = std::vector<std::pair<std::size_t, std::size_t>>;

// A joint off by more than the tolerance: the worst frame of a run of frames where it is the
// frame's worst joint.
struct Violation {
  std::size_t node;
  std::size_t frame;
  double error;
};

// Each varying track's segment holding frame f, for Playback::at from f on.
void seek(const ReducedClip& reduced, std::size_t f, std::vector<std::array<std::size_t, 3>>& cursor) {
  for (std::size_t node = 0; node < cursor.size(); ++node) {
    for (std::size_t path = 0; path < 3; ++path) {
      const std::vector<std::uint32_t>& k = reduced.keys[node][path];
      const auto after = std::upper_bound(k.begin(), k.end(), static_cast<std::uint32_t>(f));
      const std::size_t s = after == k.begin() ? 0 : static_cast<std::size_t>(after - k.begin()) - 1;
      cursor[node][path] = k.size() < 2 ? 0 : std::min(s, k.size() - 2);
    }
  }
}

// Plays frames [first, end) of the reduced clip against the sampled one into `out`.
void verify_frames(const NodeTree& tree, const ClipTracks& tracks, const StoredTracks& stored,
                   const ReducedClip& reduced, double shell, std::size_t first, std::size_t end, FrameErrors& out) {
  Playback sampled(tree, tracks), played(tree, tracks, &stored);
  std::vector<std::array<std::size_t, 3>> cursor(tree.size(), {0, 0, 0});
  seek(reduced, first, cursor);
  for (std::size_t f = first; f < end; ++f) {
    const std::vector<Affine>& want = sampled.at(f, nullptr, nullptr);
    const std::vector<Affine>& got = played.at(f, &reduced, &cursor);
    double worst = 0.0;
    std::uint32_t worst_joint = 0;
    for (const int joint : tree.joint_node) {
      const Affine& a = want[static_cast<std::size_t>(joint)];
      const Affine& b = got[static_cast<std::size_t>(joint)];
      double e = 0.0;
      // The origin, and the shell's points o + R·column_c.
      for (int c = -1; c < 3; ++c) {
        double d2 = 0.0;
        for (int r = 0; r < 3; ++r) {
          const double d = b(r, 3) - a(r, 3) + (c < 0 ? 0.0 : shell * (b(r, c) - a(r, c)));
          d2 += d * d;
        }
        e = std::max(e, std::sqrt(d2));
      }
      if (e > worst) worst = e, worst_joint = static_cast<std::uint32_t>(joint);
    }
    out.error[f] = worst;
    out.joint[f] = worst_joint;
  }
}

// Plays the frames of `ranges` of the reduced clip against the sampled one, in blocks on `threads`
// threads, into `out` (sized to the clip's frames); its other frames keep what they held. The same
// result for any number of threads.
void verify(const NodeTree& tree, const ClipTracks& tracks, const StoredTracks& stored, const ReducedClip& reduced,
            double shell, unsigned threads, const FrameRanges& ranges, FrameErrors& out) {
  constexpr std::size_t kBlock = 4096;
  FrameRanges blocks;
  for (const auto& [first, end] : ranges) {
    for (std::size_t f = first; f < end; f += kBlock) blocks.emplace_back(f, std::min(end, f + kBlock));
  }
  parallel_for(blocks.size(), threads, [&](std::size_t k) {
    verify_frames(tree, tracks, stored, reduced, shell, blocks[k].first, blocks[k].second, out);
  });
}

// The frames beyond the tolerance: per run of frames with one worst joint, its worst frame. A
// millionth of the tolerance short of it, so that an error of just the tolerance (a track held at
// that offset from its rest value) cannot pass it in a reader's own arithmetic.
std::vector<Violation> violations(const FrameErrors& errors, double tolerance) {
  tolerance *= 1.0 - 1e-6;
  std::vector<Violation> found;
  for (std::size_t f = 0; f < errors.error.size(); ++f) {
    const double e = errors.error[f];
    if (!(e <= tolerance)) {
      const std::size_t node = errors.joint[f];
      const bool same_run = f > 0 && !found.empty() && found.back().node == node && !(errors.error[f - 1] <= tolerance) &&
                            errors.joint[f - 1] == node;
      if (!same_run) {
        found.push_back({node, f, e});
      } else if (e > found.back().error) {
        found.back().frame = f, found.back().error = e;
      }
    }
  }
  return found;
}

// Ranges in order, the overlapping and touching ones joined.
FrameRanges joined(FrameRanges ranges) {
  std::sort(ranges.begin(), ranges.end());
  FrameRanges out;
  for (const auto& r : ranges) {
    if (!out.empty() && r.first <= out.back().second) {
      out.back().second = std::max(out.back().second, r.second);
    } else {
      out.push_back(r);
    }
  }
  return out;
}

// Chooses and verifies keys for one scale of the tracks' shares.
class Reducer {
 public:
  Reducer(const NodeTree& tree, const ClipTracks& tracks, const ReductionOptions& options,
          const StoredTracks& stored)
      : tree_(tree), tracks_(tracks), options_(options), stored_(stored), frames_(tracks.times.size()) {
    measure_levers(tree, tracks, options.shell_radius, lever_, parent_scale_);
    paths_ = tracks_on_paths(tree, tracks);
  }

  [[nodiscard]] double parent_scale(std::size_t node) const { return parent_scale_[node]; }
  // The farthest a joint point below the node gets from it (its shell included).
  [[nodiscard]] double lever(std::size_t node) const { return lever_[node]; }
  // A track's share of the tolerance before any tightening.
  [[nodiscard]] double first_share(std::size_t node) const {
    return options_.tolerance / std::sqrt(static_cast<double>(std::max<std::size_t>(paths_[node], 1)));
  }
  // The farthest the points below the rotation track move when it plays `decoded` at every frame.
  [[nodiscard]] double rotation_error(std::size_t node, const std::vector<float>& decoded) const {
    const TrackView view{tracks_.nodes[node].rotation.values.data(), 1, lever_[node], nullptr};
    double worst = 0.0;
    for (std::size_t f = 0; f < frames_; ++f) {
      const double got[4] = {decoded[4 * f], decoded[4 * f + 1], decoded[4 * f + 2], decoded[4 * f + 3]};
      worst = std::max(worst, track_error(view, f, got));
    }
    return worst;
  }

  // Every track starts with its share of the tolerance (see the header) times `scale`. Where the
  // verification finds a joint off by too much, the tracks above it that move it most at its worst
  // frames get a key there, and only the frames between their keys around it are played again;
  // after kInsertRounds of that, the shares of such tracks are halved and their keys chosen again
  // (every frame after kRounds more, which then holds exactly, quantisation aside).
  ReducedClip attempt(double scale) {
    const std::size_t nodes = tree_.size();
    ReducedClip out;
    out.keys.resize(nodes);
    out.tangents.resize(nodes);
    std::vector<std::array<double, 3>> share(nodes);
    for (std::size_t node = 0; node < nodes; ++node) {
      share[node].fill(scale * first_share(node));
    }
    every_frame_ = false;
    std::vector<std::array<std::uint8_t, 3>> redo(nodes, {1, 1, 1});
    choose_tracks(out, share, redo);
    share_keys(out);
    FrameErrors errors{std::vector<double>(frames_, 0.0), std::vector<std::uint32_t>(frames_, 0)};
    FrameRanges dirty = {{0, frames_}};
    unsigned inserted = 0, halved = 0;
    while (true) {
      ++out.rounds;
      verify(tree_, tracks_, stored_, out, options_.shell_radius, options_.threads, dirty, errors);
      const std::vector<Violation> found = violations(errors, options_.tolerance);
      out.max_error = frames_ == 0 ? 0.0 : *std::max_element(errors.error.begin(), errors.error.end());
      if (found.empty()) return out;
      if (inserted < kInsertRounds) {
        ++inserted;
        dirty = insert_keys(out, found);
        if (!dirty.empty()) continue;
      }
      // Every frame kept, and still off: the quantised rotations alone are.
      if (halved > kRounds) quantisation_too_coarse(tree_, found.front().node, out.max_error, options_);
      ++halved;
      every_frame_ = halved >= kRounds;
      // At each joint off by too much, the tracks above it that move it most at its worst frame
      // (at least half as much as the one that moves it most) get half their share.
      redo.assign(nodes, {0, 0, 0});
      std::vector<std::size_t> worst_frame(nodes, SIZE_MAX);
      std::vector<double> worst(nodes, 0.0);
      for (const Violation& v : found) {
        if (v.error > worst[v.node] || worst_frame[v.node] == SIZE_MAX) worst[v.node] = v.error, worst_frame[v.node] = v.frame;
      }
      for (std::size_t node = 0; node < nodes; ++node) {
        if (worst_frame[node] == SIZE_MAX) continue;
        const std::vector<Move> moves = moves_at(out, node, worst_frame[node]);
        const double most = std::max_element(moves.begin(), moves.end(), by_error)->error;
        for (const Move& m : moves) {
          if (m.error >= 0.5 * most) redo[m.node][static_cast<std::size_t>(m.path)] = 1;
        }
      }
      for (std::size_t node = 0; node < nodes; ++node) {
        for (std::size_t path = 0; path < 3; ++path) share[node][path] *= redo[node][path] != 0 ? 0.5 : 1.0;
      }
      choose_tracks(out, share, redo);
      dirty = {{0, frames_}};
    }
  }

 private:
  // A track on a path down to a joint, and how far it moves the joint's points at some frame.
  struct Move {
    double error;
    std::size_t node;
    int path;
  };
  static bool by_error(const Move& a, const Move& b) { return a.error < b.error; }

  // The varying tracks from a root down to `node`, its own included, each with how far it moves
  // the points below it at frame f.
  [[nodiscard]] std::vector<Move> moves_at(const ReducedClip& out, std::size_t node, std::size_t f) const {
    std::vector<Move> moves;
    for (int a = static_cast<int>(node); a >= 0; a = tree_.parent[static_cast<std::size_t>(a)]) {
      for (int path = 0; path < 3; ++path) {
        if (track_of(tracks_.nodes[static_cast<std::size_t>(a)], path).varying) {
          moves.push_back({error_at(out, static_cast<std::size_t>(a), path, f), static_cast<std::size_t>(a), path});
        }
      }
    }
    if (moves.empty()) moves.push_back({0.0, node, 1});
    return moves;
  }

  // At each violation, a key at its frame for the tracks above its joint that move it most there
  // (at least half as much as the one that moves it most) and have none there; where all of those
  // have one, any that moves it at all and has none. A dropped track comes back with keys at its
  // first and last frames and there. Returns the frames whose playback changed: of each track
  // given a key, those between the keys around it; empty where no track could take one (the
  // quantised values alone are off).
  FrameRanges insert_keys(ReducedClip& out, const std::vector<Violation>& found) const {
    std::vector<std::vector<std::uint32_t>> added(tree_.size() * 3);
    const auto has_key = [&](const Move& m, std::size_t f) {
      const auto& keys = out.keys[m.node][static_cast<std::size_t>(m.path)];
      return std::binary_search(keys.begin(), keys.end(), static_cast<std::uint32_t>(f));
    };
    for (const Violation& v : found) {
      const std::vector<Move> moves = moves_at(out, v.node, v.frame);
      const double most = std::max_element(moves.begin(), moves.end(), by_error)->error;
      bool any = false;
      for (const double least : {0.5 * most, 0.0}) {
        for (const Move& m : moves) {
          if (m.error > 0.0 && m.error >= least && !has_key(m, v.frame)) {
            added[m.node * 3 + static_cast<std::size_t>(m.path)].push_back(static_cast<std::uint32_t>(v.frame));
            any = true;
          }
        }
        if (any) break;
      }
    }
    FrameRanges changed;
    for (std::size_t t = 0; t < added.size(); ++t) {
      if (added[t].empty()) continue;
      const std::size_t node = t / 3;
      const int path = static_cast<int>(t % 3);
      auto& keys = out.keys[node][static_cast<std::size_t>(path)];
      std::vector<std::uint32_t>& more = added[t];
      if (keys.empty()) {
        more.push_back(0);
        more.push_back(static_cast<std::uint32_t>(frames_ - 1));
        changed.emplace_back(0, frames_);
      } else {
        for (const std::uint32_t f : more) {
          const auto after = std::upper_bound(keys.begin(), keys.end(), f);
          changed.emplace_back(static_cast<std::size_t>(*(after - 1)) + 1, static_cast<std::size_t>(*after));
        }
      }
      std::sort(more.begin(), more.end());
      more.erase(std::unique(more.begin(), more.end()), more.end());
      std::vector<std::uint32_t> merged;
      merged.reserve(keys.size() + more.size());
      std::set_union(keys.begin(), keys.end(), more.begin(), more.end(), std::back_inserter(merged));
      keys = std::move(merged);
      auto& tangents = out.tangents[node][static_cast<std::size_t>(path)];
      if (!tangents.empty()) tangents = cubic_tangents(view_of(node, path), tracks_.times, keys);
    }
    return joined(std::move(changed));
  }

  [[nodiscard]] TrackView view_of(std::size_t node, int path) const {
    const Track& track = track_of(tracks_.nodes[node], path);
    return {track.values.data(), path, path == 0 ? parent_scale_[node] : lever_[node], stored_of(stored_, node, path)};
  }

  // How far (at most) the track's keys put the points below it at frame f; 0 for a still track.
  [[nodiscard]] double error_at(const ReducedClip& out, std::size_t node, int path, std::size_t f) const {
    if (!track_of(tracks_.nodes[node], path).varying) return 0.0;
    const auto& keys = out.keys[node][static_cast<std::size_t>(path)];
    double got[4];
    const TrackView view = view_of(node, path);
    if (keys.empty()) {
      rest_value(tree_, node, path, got);
      return track_error(view, f, got);
    }
    // The segment holding f: from the last key at or before it.
    const auto after = std::upper_bound(keys.begin(), keys.end(), static_cast<std::uint32_t>(f));
    const std::size_t s = after == keys.begin() ? 0 : static_cast<std::size_t>(after - keys.begin()) - 1;
    play_keys(view, tracks_.times, keys, out.tangents[node][static_cast<std::size_t>(path)], s, f, got);
    return track_error(view, f, got);
  }

  // The track's rest value is within `share` of every frame (noise about a joint's offset, as a
  // BVH with six channels a joint has): no channel at all, where one of two keys costs its
  // sampler, accessors and their JSON.
  [[nodiscard]] bool rest_holds(const TrackView& view, std::size_t node, double share) const {
    double rest[4];
    rest_value(tree_, node, view.path, rest);
    // A track held at a constant offset from its rest value would be off by just that at every
    // frame: short of the share, so that a player's float rounding cannot take it past.
    const double limit = budget_measure(view, 0.99 * share);
    for (std::size_t f = 0; f < frames_; ++f) {
      if (error_measure(view, f, rest) > limit) return false;
    }
    return true;
  }

  // Tracks of much the same keys given their union, to share one input (gltf_shared_inputs), at
  // the bytes a key takes in the file. With meshopt's codec a time takes about 0.68 of its bytes
  // on the shared files at 1 mm, and a rotation's shorts 0.35 where they are the track's own keys;
  // the keys a union adds lie between others and change little from them, so a value is taken at
  // 0.15 of its bytes (0.1 to 0.5 tried, one run, --quantize-rotations 16 --compress meshopt:
  // 953 to 979 KB against 1008 KB unshared; 0.15: 954 KB). Once, after the first choice: a track
  // the verification then finds off gets keys of its own again.
  void share_keys(ReducedClip& out) const {
    const double value_factor = options_.meshopt_filters ? 0.15 : 1.0;
    const KeyCosts costs{options_.meshopt_filters ? 0.68 * 4.0 : 4.0, 160.0};
    std::vector<KeyedTrack> keyed;
    for (std::size_t node = 0; node < tree_.size(); ++node) {
      for (int path = 0; path < 3; ++path) {
        const Track& track = track_of(tracks_.nodes[node], path);
        auto& keys = out.keys[node][static_cast<std::size_t>(path)];
        if (!track.varying || keys.empty() || !out.tangents[node][static_cast<std::size_t>(path)].empty()) continue;
        keyed.push_back({&keys, value_factor * static_cast<double>(kWidth[path] * value_bytes(track))});
      }
    }
    share_inputs(keyed, frames_, costs);
  }

  // choose for every varying track marked in `redo`, at its share: the threads take tracks as they
  // finish one (they are independent, and a root's may take many times a finger's).
  void choose_tracks(ReducedClip& out, const std::vector<std::array<double, 3>>& share,
                     const std::vector<std::array<std::uint8_t, 3>>& redo) const {
    std::vector<std::pair<std::size_t, int>> jobs;
    for (std::size_t node = 0; node < tree_.size(); ++node) {
      for (int path = 0; path < 3; ++path) {
        if (redo[node][static_cast<std::size_t>(path)] != 0) jobs.emplace_back(node, path);
      }
    }
    parallel_for(jobs.size(), options_.threads, [&](std::size_t k) {
      const auto [node, path] = jobs[k];
      choose(out, node, path, share[node][static_cast<std::size_t>(path)]);
    });
  }

  // A track's keys within `share`: none (rest_holds), the fewest that split its frames at their
  // worst (cubic where they take fewer bytes), or every frame where those would cost more.
  void choose(ReducedClip& out, std::size_t node, int path, double share) const {
    auto& keys = out.keys[node][static_cast<std::size_t>(path)];
    auto& tangents = out.tangents[node][static_cast<std::size_t>(path)];
    keys.clear();
    tangents.clear();
    if (!track_of(tracks_.nodes[node], path).varying) return;
    const TrackView view = view_of(node, path);
    if (!every_frame_ && rest_holds(view, node, share)) return;
    if (every_frame_ || frames_ <= 2) {
      for (std::size_t f = 0; f < frames_; ++f) keys.push_back(static_cast<std::uint32_t>(f));
      return;
    }
    // Keys with an input of their own cost more than every frame on the clip's shared input once
    // they are v / (v + 4) of the frames (v bytes a value, 4 a time); a CUBICSPLINE key holds
    // three values.
    const std::size_t value = static_cast<std::size_t>(kWidth[path]) * value_bytes(track_of(tracks_.nodes[node], path));
    const std::size_t every_frame = frames_ * value;
    keys = choose_keys<Segment>(view, tracks_.times, share, (every_frame - 1) / (value + 4));
    const std::size_t bytes = keys.empty() ? every_frame : keys.size() * (value + 4);
    if (options_.cubic && view.stored == nullptr && bytes > 2 * (3 * value + 4)) {
      std::vector<std::uint32_t> cubic = choose_keys<CubicSegment>(view, tracks_.times, share, (bytes - 1) / (3 * value + 4));
      if (!cubic.empty()) {
        keys = std::move(cubic);
        tangents = cubic_tangents(view, tracks_.times, keys);
      }
    }
    if (keys.empty()) {
      keys.resize(frames_);
      for (std::size_t f = 0; f < frames_; ++f) keys[f] = static_cast<std::uint32_t>(f);
    }
  }

  const NodeTree& tree_;
  const ClipTracks& tracks_;
  const ReductionOptions& options_;
  const StoredTracks& stored_;
  const std::size_t frames_;
  std::vector<double> lever_, parent_scale_;
  std::vector<std::size_t> paths_;
  bool every_frame_ = false;  // choose keeps every frame: the halving rounds are spent

};

// A rotation track through meshopt's QUATERNION filter at `bits`; with `fewest`, at the fewest bits
// from 4 to `bits` (a binary search: the error grows as the bits fall) whose rounding alone stays
// within the track's share, since fewer bits change less from key to key and compress smaller.
// The keys are then chosen within the same share around the rounded values, and where the two
// add up past the tolerance the verification tightens the share (or reduce_clip quantises finer).
// Over ../shared/data/bvh at 1 mm, --quantize-rotations 16 --compress meshopt, one run: 1.070 MB
// within half the share, 1.026 MB within three quarters, 1.008 MB within all of it, 1.219 MB
// within 1.5 times it (more tracks fall back to finer forms).
void filter_rotation(std::size_t node, Track& rotation, int bits, bool fewest, const Reducer& levers,
                     std::vector<float>& decoded) {
  rotation.filter = "QUATERNION";
  const std::size_t frames = rotation.values.size() / 4;
  quaternion_filter(rotation.values.data(), frames, bits, rotation.quantized.data(), decoded.data());
  const double limit = levers.first_share(node);
  if (!fewest || levers.rotation_error(node, decoded) > limit) return;
  std::vector<std::int16_t> encoded(rotation.quantized.size());
  std::vector<float> played(decoded.size());
  int lo = 4, hi = bits;  // hi holds
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    quaternion_filter(rotation.values.data(), frames, mid, encoded.data(), played.data());
    if (levers.rotation_error(node, played) <= limit) {
      hi = mid;
      rotation.quantized.swap(encoded);
      decoded.swap(played);
    } else {
      lo = mid + 1;
    }
  }
}

// A rotation track as floats rounded by meshopt's EXPONENTIAL filter: to the coarsest power of two
// (from the one whose rounding turns the rotation by `allowed` at the track's lever, halved) whose
// rounding alone moves the points below by at most `allowed`; as sampled where none above a float's
// own precision does.
void exponential_rotation(std::size_t node, Track& rotation, double allowed, const Reducer& levers,
                          std::vector<float>& decoded) {
  const std::size_t frames = rotation.values.size() / 4;
  rotation.encoded.resize(rotation.values.size());
  // Four components off by half a quantum each turn the rotation by at most 2 quanta (4·asin(|Δq|/2)).
  for (double quantum = allowed / (2.0 * levers.lever(node)); quantum >= 0x1p-22; quantum *= 0.5) {
    exponential_filter(rotation.values.data(), frames, 4, quantum, rotation.encoded.data(), decoded.data());
    if (levers.rotation_error(node, decoded) <= allowed) {
      rotation.filter = "EXPONENTIAL";
      return;
    }
  }
  rotation.encoded.clear();
  decoded.clear();
}

// A rotation track quantised (--quantize-rotations): each form taken where the one before it moves
// the points below farther than `allowed` on its own: meshopt's QUATERNION filter (with
// --compress meshopt), normalised integers of the nearest unit length (without meshopt the bits
// asked for, then 16), floats (with meshopt, rounded by its EXPONENTIAL filter within
// half of `allowed`; `allowed` 0: as sampled). Fills `quantized` (or `encoded`) and what a player
// decodes of it, every frame; `decoded` empty for floats as sampled.
void quantize_rotation(std::size_t node, Track& rotation, const ReductionOptions& options, bool fewest_bits,
                       double allowed, const Reducer& levers, std::vector<float>& decoded) {
  const std::size_t frames = rotation.values.size() / 4;
  rotation.bits = options.rotation_bits;
  rotation.filter = nullptr;
  rotation.encoded.clear();
  rotation.quantized.resize(rotation.values.size());
  decoded.resize(rotation.values.size());
  if (options.meshopt_filters) {
    filter_rotation(node, rotation, options.rotation_bits, fewest_bits, levers, decoded);
    if (levers.rotation_error(node, decoded) <= allowed) return;
    // The filter's rotations are a little off unit length, which players show as a scale:
    // normalised shorts of the nearest unit length instead (where its rounding took only a quarter
    // of the share, more tracks fell back, and the shared files took 1.3 % more bytes at 1 mm:
    // plain shorts compress worse).
    rotation.filter = nullptr;
    rotation.bits = 16;
  }
  for (int bits = rotation.bits;; bits = 16) {
    rotation.bits = bits;
    for (std::size_t f = 0; f < frames; ++f) {
      quantize(&rotation.values[4 * f], bits, &rotation.quantized[4 * f], &decoded[4 * f]);
    }
    if (levers.rotation_error(node, decoded) <= allowed) return;
    if (bits == 16) break;
  }
  rotation.bits = 0;
  rotation.quantized.clear();
  if (options.meshopt_filters && allowed > 0.0) {
    exponential_rotation(node, rotation, 0.5 * allowed, levers, decoded);
  } else {
    decoded.clear();
  }
}

// Quantised tracks: the values written, and the floats a player decodes from them, every frame.
// Rotations as quantize_rotation stores them, each allowed `fraction` of its share of the tolerance
// on its own. Translations through meshopt's EXPONENTIAL filter are rounded to a multiple of a
// power of two that moves the points below by at most a sixteenth of the tolerance.
void quantize_tracks(ClipTracks& tracks, const ReductionOptions& options, const Reducer& levers, bool fewest_bits,
                     double fraction, StoredTracks& stored) {
  const std::size_t frames = tracks.times.size();
  // Nodes are independent: the threads take them as they finish one.
  parallel_for(tracks.nodes.size(), options.threads, [&](std::size_t node) {
    Track& rotation = tracks.nodes[node].rotation;
    if (rotation.varying && options.rotation_bits != 0) {
      quantize_rotation(node, rotation, options, fewest_bits, fraction * levers.first_share(node), levers, stored[node][1]);
    }
    Track& translation = tracks.nodes[node].translation;
    if (translation.varying && options.meshopt_filters) {
      translation.filter = "EXPONENTIAL";
      translation.encoded.resize(translation.values.size());
      stored[node][0].resize(translation.values.size());
      // A vector's rounding is at most √3/2 quanta, times the parent's scale in the world.
      const double quantum = options.tolerance / (16.0 * 0.5 * std::sqrt(3.0) * levers.parent_scale(node));
      exponential_filter(translation.values.data(), frames, 3, quantum, translation.encoded.data(), stored[node][0].data());
    }
  });
}

}  // namespace

double default_shell_radius(const NodeTree& tree) {
  if (tree.bind_world.empty()) return 0.01;
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const Affine& w : tree.bind_world) {
    for (int r = 0; r < 3; ++r) lo[r] = std::min(lo[r], w(r, 3)), hi[r] = std::max(hi[r], w(r, 3));
  }
  const double height = hi[1] - lo[1];
  const double extent = std::max({hi[0] - lo[0], height, hi[2] - lo[2]});
  return height > 0.1 * extent && height > 0.0 ? 0.1 * height : extent > 0.0 ? 0.1 * extent : 0.01;
}

ReducedClip reduce_clip(const NodeTree& tree, ClipTracks& tracks, const ReductionOptions& options) {
  const std::size_t nodes = tree.size();
  const std::size_t frames = tracks.times.size();
  StoredTracks stored(nodes);
  Reducer reducer(tree, tracks, options, stored);
  // Larger shares tried again where the verification found the tolerance unspent saved 0.4 % of
  // the bytes over ../shared/data/bvh at 1 mm, for two to four times the time: not done.
  // Where the quantised values add up past the tolerance, finer ones: with meshopt, every track at
  // the bits asked for rather than the fewest that hold; then rotations as floats wherever their
  // quantisation alone takes more than a quarter of their share; then wherever it takes any, which
  // leaves only the translations' rounding (with meshopt), a sixteenth of the tolerance each.
  struct Level {
    bool fewest_bits;
    double fraction;
  };
  std::vector<Level> levels;
  if (options.meshopt_filters && options.rotation_bits != 0) levels.push_back({true, 1.0});
  levels.push_back({false, 1.0});
  if (options.rotation_bits != 0) {
    levels.push_back({false, 0.25});
    levels.push_back({false, 0.0});
  }
  // The shares start at twice the header's where rotations are floats: the verification gives keys
  // where errors then line up, which costs less than the shares' margin everywhere. At 1 mm over
  // ../shared/data/bvh, one run: 3.43 MB at the header's shares, 3.16 MB at twice them, 3.13 MB
  // at three times; the 100 MB clip 26.3, 16.9 and 15.8 MB, in 1.6, 1.75 and 2.2 s. With
  // quantised rotations, whose rounding is given the whole share already, at 1.5 times: 932 KB
  // against 935 KB, but the 100 MB clip took 4.56 MB against 4.49 MB: not done.
  const double first_scale = options.rotation_bits == 0 ? 2.0 : 1.0;
  ReducedClip out;
  for (std::size_t level = 0;; ++level) {
    try {
      quantize_tracks(tracks, options, reducer, levels[level].fewest_bits, levels[level].fraction, stored);
      out = reducer.attempt(first_scale);
      break;
    } catch (const QuantisationTooCoarse&) {
      if (level + 1 == levels.size()) throw;
    }
  }
  if (key_bytes(tracks, out, false) >= key_bytes(tracks, out, true)) {
    for (std::size_t node = 0; node < nodes; ++node) {
      for (int path = 0; path < 3; ++path) {
        if (!track_of(tracks.nodes[node], path).varying) continue;
        auto& keys = out.keys[node][static_cast<std::size_t>(path)];
        keys.resize(frames);
        for (std::size_t f = 0; f < frames; ++f) keys[f] = static_cast<std::uint32_t>(f);
        out.tangents[node][static_cast<std::size_t>(path)].clear();
      }
    }
    // Every frame: exact, but for quantised values, which are measured again.
    out.max_error = 0.0;
    if (options.rotation_bits != 0 || options.meshopt_filters) {
      FrameErrors errors{std::vector<double>(frames, 0.0), std::vector<std::uint32_t>(frames, 0)};
      verify(tree, tracks, stored, out, options.shell_radius, options.threads, {{0, frames}}, errors);
      out.max_error = frames == 0 ? 0.0 : *std::max_element(errors.error.begin(), errors.error.end());
      const std::vector<Violation> found = violations(errors, options.tolerance);
      if (!found.empty()) quantisation_too_coarse(tree, found.front().node, out.max_error, options);
    }
  }
  for (std::size_t node = 0; node < nodes; ++node) {
    for (int path = 0; path < 3; ++path) {
      if (!track_of(tracks.nodes[node], path).varying) continue;
      out.kept += out.keys[node][static_cast<std::size_t>(path)].size();
      out.sampled += frames;
    }
  }
  return out;
}

}  // namespace posec::gltf_write
