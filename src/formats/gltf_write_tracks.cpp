// The glTF writer's animations (gltf_write_tracks.hpp). A track stores nothing while it stays at its
// node's rest value; the first frame that leaves it fills in the frames before. So memory goes to
// the channels that are written, and nothing else.
#include "formats/gltf_write_tracks.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <string>
#include <string_view>

#include "formats/gltf_reduce_tracks.hpp"
#include "posec/base/parallel.hpp"

namespace posec::gltf_write {

namespace {

void push(std::vector<float>& out, const double* v, int n) {
  for (int i = 0; i < n; ++i) out.push_back(static_cast<float>(v[i]));
}

// A track's values at its keys only, in place.
template <typename T>
void keep_keys(std::vector<T>& values, const std::vector<std::uint32_t>& keys, int width) {
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t k = 0; k < keys.size(); ++k) {
    for (std::size_t c = 0; c < w; ++c) values[k * w + c] = values[keys[k] * w + c];
  }
  values.resize(keys.size() * w);
}

// Runs work(w) for each worker w in [0, workers) on every block next_block() makes, the workers of
// the shared pool on one block at a time, then after_block(). The first exception stops the loop
// once the block's workers are done, and is rethrown.
template <typename NextBlock, typename Work, typename AfterBlock>
void run_blocks(unsigned workers, NextBlock&& next_block, Work&& work, AfterBlock&& after_block) {
  while (next_block()) {
    parallel_for(workers, workers, [&](std::size_t w) { work(static_cast<unsigned>(w)); });
    after_block();
  }
}

// One clip's sampling. Joints are independent of each other over a clip, so workers take joints;
// each joint's frames run in order, which continuity needs. The clip goes a block of frames at a
// time, all workers on each block while it is in cache (going joint by joint over the whole clip
// would read the whole motion array once per joint). The result does not depend on the number of
// workers.
class ClipSampler {
 public:
  static constexpr std::size_t kBlockFrames = 256;

  ClipSampler(const GltfClip& clip, const JointSpace& joints, const NodeTree& tree, const UndrivenTracks& undriven,
              bool keep_constant, unsigned workers, std::vector<NodeTracks>& tracks)
      : clip_(clip),
        joints_(joints),
        tree_(tree),
        undriven_(undriven),
        keep_constant_(keep_constant),
        workers_(workers),
        expected_(clip.clip != nullptr ? clip.clip->frame_count() : clip.feed->expected_frames()),
        dofs_(joints.skeleton.dof_count()),
        tracks_(tracks),
        previous_split_(tree.rest_split.begin(), tree.rest_split.end()),
        previous_(joints.skeleton.joints().size()),
        block_trs_(workers, std::vector<double>(kTrsComponents * kBlockFrames)) {
    for (std::size_t j = 0; j < previous_.size(); ++j) {
      previous_[j] = tree.rest[static_cast<std::size_t>(tree.joint_node[j])].rotation;
    }
  }

  // Samples every frame; returns how many there were.
  std::size_t run(const std::function<void(std::size_t, std::size_t)>& progress) {
    const std::size_t n = joints_.skeleton.joints().size();
    run_blocks(
        workers_, [&] { return next_block(); },
        [&](unsigned w) {
          for (std::size_t j = w; j < n; j += workers_) animate_joint(j, block_trs_[w]);
        },
        [&] {
          if (progress) progress(block_first_ + block_count_, std::max(expected_, block_first_ + block_count_));
        });
    return block_first_;
  }

 private:
  // Frames f0 … f0 + count − 1 of a track, component k of frame i at columns[k * stride + i],
  // compared with the rest value as the floats they become.
  template <int Width>
  void record(Track& track, std::size_t count, const double* rest_value, std::size_t f0, const double* columns,
              std::size_t stride) const {
    std::size_t i = 0;
    if (!track.varying) {
      for (; i < count && !keep_constant_; ++i) {
        bool same = true;
        for (int k = 0; k < Width; ++k) {
          same &= static_cast<float>(columns[k * stride + i]) == static_cast<float>(rest_value[k]);
        }
        if (!same) break;
      }
      if (i == count) return;
      track.varying = true;
      track.values.reserve(std::max(expected_, f0 + count) * static_cast<std::size_t>(Width));
      for (std::size_t k = 0; k < f0 + i; ++k) push(track.values, rest_value, Width);
    }
    const std::size_t filled = track.values.size();
    track.values.resize(filled + (count - i) * static_cast<std::size_t>(Width));
    float* out = track.values.data() + filled;
    for (; i < count; ++i) {
      for (int k = 0; k < Width; ++k) *out++ = static_cast<float>(columns[k * stride + i]);
    }
  }
  // One frame f, its components at v.
  template <int Width>
  void record_frame(Track& track, const double* v, const double* rest_value, std::size_t f) const {
    record<Width>(track, 1, rest_value, f, v, 1);
  }

  void animate_joint(std::size_t j, std::vector<double>& direct_trs) {
    if (undriven_.still[j]) return;
    if (joints_.direct[j]) {
      animate_from_channels(j, direct_trs);
    } else {
      animate_from_matrices(j);
    }
  }

  // A T·R·S joint: the block's T·R·S straight from its channels, in local_trs_batch's layout.
  void animate_from_channels(std::size_t j, std::vector<double>& direct_trs) {
    const std::size_t node = static_cast<std::size_t>(tree_.joint_node[j]);
    NodeTracks& own = tracks_[node];
    const std::size_t stride = direct_trs.size() / kTrsComponents;
    double* const trs = direct_trs.data();
    local_trs_batch(joints_.skeleton, j, block_values_, dofs_, block_count_, trs, stride);
    joints_.space.apply(trs, stride, block_count_, joints_.root(j));
    double* const q = trs + 3 * stride;
    Quat last = previous_[j];
    for (std::size_t i = 0; i < block_count_; ++i) {
      Quat r = {q[i], q[stride + i], q[2 * stride + i], q[3 * stride + i]};
      r = continuous(r, last);
      for (std::size_t k = 0; k < 4; ++k) q[k * stride + i] = r[k];
      last = r;
    }
    previous_[j] = last;
    const Trs& node_rest = tree_.rest[node];
    if (!undriven_.fixed_translation[j]) {
      record<3>(own.translation, block_count_, node_rest.translation.data(), block_first_, trs, stride);
    }
    record<4>(own.rotation, block_count_, node_rest.rotation.data(), block_first_, q, stride);
    if (!undriven_.fixed_scale[j]) {
      record<3>(own.scale, block_count_, node_rest.scale.data(), block_first_, trs + 7 * stride, stride);
    }
  }

  // Any other joint, frame by frame from its local matrix: decomposed, or split over its helper
  // node (T·R·S) and its own node (a rotation).
  void animate_from_matrices(std::size_t j) {
    static const double zero[3] = {0, 0, 0};
    static const double one[3] = {1, 1, 1};
    const std::size_t node = static_cast<std::size_t>(tree_.joint_node[j]);
    NodeTracks& own = tracks_[node];
    const Trs& rest = tree_.rest[node];
    for (std::size_t i = 0; i < block_count_; ++i) {
      const std::size_t f = block_first_ + i;
      const std::span<const double> phi(block_values_ + i * dofs_, dofs_);
      if (tree_.split[j]) {
        const Split s = split_matrix(joints_.local(j, phi), &previous_split_[j]);
        previous_split_[j] = s;
        const Trs& outer_rest = tree_.rest[static_cast<std::size_t>(tree_.outer_node[j])];
        NodeTracks& outer = tracks_[static_cast<std::size_t>(tree_.outer_node[j])];
        record_frame<3>(outer.translation, s.outer.translation.data(), outer_rest.translation.data(), f);
        record_frame<4>(outer.rotation, s.outer.rotation.data(), outer_rest.rotation.data(), f);
        record_frame<3>(outer.scale, s.outer.scale.data(), outer_rest.scale.data(), f);
        record_frame<3>(own.translation, zero, zero, f);
        record_frame<4>(own.rotation, s.inner.data(), rest.rotation.data(), f);
        record_frame<3>(own.scale, one, one, f);
        continue;
      }
      Trs trs = joints_.local_trs(j, phi);
      trs.rotation = continuous(trs.rotation, previous_[j]);
      previous_[j] = trs.rotation;
      record_frame<3>(own.translation, trs.translation.data(), rest.translation.data(), f);
      record_frame<4>(own.rotation, trs.rotation.data(), rest.rotation.data(), f);
      record_frame<3>(own.scale, trs.scale.data(), rest.scale.data(), f);
    }
  }

  // The next block: of a whole clip, a cache-sized block; of a feed, the frames it gives next.
  bool next_block() {
    block_first_ += block_count_;
    if (clip_.clip != nullptr) {
      block_count_ = std::min(kBlockFrames, clip_.clip->frame_count() - block_first_);
      block_values_ = clip_.clip->values.data() + block_first_ * dofs_;
    } else {
      // A feed's piece is taken a cache-sized block at a time too: a reader's piece of a megabyte
      // of text holds more Φ rows than a core's cache, which every joint would read again.
      if (fed_used_ == fed_count_) {
        fed_count_ = clip_.feed->next(fed_);
        fed_used_ = 0;
      }
      block_count_ = std::min(kBlockFrames, fed_count_ - fed_used_);
      block_values_ = fed_.data() + fed_used_ * dofs_;
      fed_used_ += block_count_;
    }
    for (auto& buffer : block_trs_) buffer.resize(std::max(buffer.size(), kTrsComponents * block_count_));
    return block_count_ > 0;
  }

  const GltfClip& clip_;
  const JointSpace& joints_;
  const NodeTree& tree_;
  const UndrivenTracks& undriven_;
  const bool keep_constant_;
  const unsigned workers_;
  const std::size_t expected_;  // frames the clip says it has (a feed's guess)
  const std::size_t dofs_;
  std::vector<NodeTracks>& tracks_;
  std::vector<Split> previous_split_;  // per joint: the last frame's split, for continuity
  std::vector<Quat> previous_;         // per joint: the last frame's rotation, for continuity
  // The block in hand: frames [block_first_, block_first_ + block_count_), Φ rows from block_values_.
  const double* block_values_ = nullptr;
  std::size_t block_first_ = 0;
  std::size_t block_count_ = 0;
  FrameValues fed_;  // a feed's piece: fed_count_ frames, the first fed_used_ of them sampled
  std::size_t fed_count_ = 0;
  std::size_t fed_used_ = 0;
  // Per worker, the block's TRS of the joint in hand, for joints that get it from their channels.
  std::vector<std::vector<double>> block_trs_;
};

}  // namespace

UndrivenTracks undriven_tracks(const Skeleton& skeleton, bool keep_constant) {
  const std::size_t n = skeleton.joints().size();
  UndrivenTracks out{std::vector<bool>(n), std::vector<bool>(n), std::vector<bool>(n)};
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints()[j];
    const auto first = skeleton.channels().begin() + joint.first_channel;
    const auto last = first + joint.channel_count;
    const auto driven = [&](auto op_matches) {
      return std::any_of(first, last, [&](const Channel& ch) { return ch.dof >= 0 && op_matches(ch.op); });
    };
    out.still[j] = !keep_constant && !driven([](ChannelOp) { return true; });
    out.fixed_translation[j] = !keep_constant && !driven([](ChannelOp op) { return op == ChannelOp::Translate; });
    out.fixed_scale[j] =
        !keep_constant && !driven([](ChannelOp op) { return op == ChannelOp::Scale || op == ChannelOp::Volume; });
  }
  return out;
}

unsigned track_workers(unsigned threads, std::size_t joints) {
  const unsigned workers = resolve_threads(threads);
  return static_cast<unsigned>(std::min<std::size_t>(workers, joints));
}

void track_clip(const GltfClip& clip, const JointSpace& joints, const NodeTree& tree, const UndrivenTracks& undriven,
                const GltfWriteOptions& options, unsigned workers, ClipTracks& out) {
  out.nodes.resize(tree.size());
  ClipSampler sampler(clip, joints, tree, undriven, options.keep_constant, workers, out.nodes);
  const std::size_t frames = sampler.run(options.progress);
  const FrameRate rate = clip.clip != nullptr ? clip.clip->rate : clip.feed->rate();
  out.times.resize(frames);
  for (std::size_t f = 0; f < frames; ++f) out.times[f] = static_cast<float>(rate.time(f));
}

ordered_json animation_json(const GltfClip& clip, const NodeTree& tree, ClipTracks& tracks, BinaryData& data,
                            const ReducedClip* reduced) {
  const std::size_t frames = tracks.times.size();
  std::vector<float> tmin = {tracks.times.front()}, tmax = {tracks.times.back()};
  // A reduced clip's inputs share one view, and its outputs one a format (and filter); a clip of
  // every frame keeps a view an accessor, as it always has.
  std::map<std::string, SharedView> shared;
  const auto add = [&](const void* bytes, std::size_t size, const AccessorFormat& format, std::size_t count,
                       const char* filter, const std::vector<float>* lo = nullptr, const std::vector<float>* hi = nullptr) {
    if (reduced == nullptr) return data.add_accessor(bytes, size, 0, format.component, count, format.type, lo, hi, format.normalized);
    const std::string group = std::to_string(format.component) + format.type + (filter != nullptr ? filter : "");
    auto it = shared.try_emplace(group, filter).first;
    return it->second.add(data, bytes, size, format, count, lo, hi);
  };
  // Every frame's times, added when a channel first needs them (a reduced clip may not).
  int every_frame = -1;
  const auto input = [&] {
    if (every_frame < 0) every_frame = add(tracks.times.data(), frames * 4, {kFloat, "SCALAR"}, frames, nullptr, &tmin, &tmax);
    return every_frame;
  };
  ordered_json samplers = ordered_json::array();
  ordered_json channels = ordered_json::array();
  auto add_channel = [&](std::size_t node, const char* target, Track& track, const char* type, int times,
                         std::size_t count) {
    int output = -1;
    const char* interpolation = "LINEAR";
    if (!track.cubic.empty()) {
      output = add(track.cubic.data(), track.cubic.size() * 4, {kFloat, type}, 3 * count, nullptr);
      interpolation = "CUBICSPLINE";
    } else if (track.bits == 8 && track.filter == nullptr) {
      track.narrow.assign(track.quantized.begin(), track.quantized.end());
      output = add(track.narrow.data(), track.narrow.size(), {kByte, type, true}, count, nullptr);
    } else if (track.bits != 0) {
      output = add(track.quantized.data(), track.quantized.size() * 2, {kShort, type, true}, count, track.filter);
    } else if (!track.encoded.empty()) {
      output = add(track.encoded.data(), track.encoded.size() * 4, {kFloat, type}, count, track.filter);
    } else {
      output = add(track.values.data(), track.values.size() * 4, {kFloat, type}, count, nullptr);
    }
    // A reduced clip leaves out LINEAR, glTF's default, as its other bytes are spared too; a clip
    // of every frame keeps the bytes it always had.
    ordered_json sampler = {{"input", times}};
    if (reduced == nullptr || interpolation != std::string_view("LINEAR")) sampler["interpolation"] = interpolation;
    sampler["output"] = output;
    samplers.push_back(std::move(sampler));
    channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", target}}}});
  };
  // A reduced track's keys, and one input per distinct set of keys.
  std::map<std::vector<std::uint32_t>, int> inputs;
  auto add_reduced = [&](std::size_t node, int path, Track& track, const char* target, const char* type, int width) {
    const std::vector<std::uint32_t>& keys = reduced->keys[node][static_cast<std::size_t>(path)];
    if (keys.empty()) return;  // its rest value holds: no channel
    if (keys.size() == frames) {
      add_channel(node, target, track, type, input(), frames);
      return;
    }
    auto [it, added] = inputs.emplace(keys, -1);
    if (added) {
      std::vector<float>& times = tracks.key_times.emplace_back();
      for (const std::uint32_t f : keys) times.push_back(tracks.times[f]);
      std::vector<float> lo = {times.front()}, hi = {times.back()};
      it->second = add(times.data(), times.size() * 4, {kFloat, "SCALAR"}, times.size(), nullptr, &lo, &hi);
    }
    keep_keys(track.values, keys, width);
    const std::vector<float>& tangents = reduced->tangents[node][static_cast<std::size_t>(path)];
    if (!tangents.empty()) {
      const auto w = static_cast<std::size_t>(width);
      for (std::size_t k = 0; k < keys.size(); ++k) {
        track.cubic.insert(track.cubic.end(), tangents.begin() + static_cast<std::ptrdiff_t>(2 * k * w),
                           tangents.begin() + static_cast<std::ptrdiff_t>((2 * k + 1) * w));
        track.cubic.insert(track.cubic.end(), track.values.begin() + static_cast<std::ptrdiff_t>(k * w),
                           track.values.begin() + static_cast<std::ptrdiff_t>((k + 1) * w));
        track.cubic.insert(track.cubic.end(), tangents.begin() + static_cast<std::ptrdiff_t>((2 * k + 1) * w),
                           tangents.begin() + static_cast<std::ptrdiff_t>((2 * k + 2) * w));
      }
    }
    if (!track.quantized.empty()) keep_keys(track.quantized, keys, width);
    if (!track.encoded.empty()) keep_keys(track.encoded, keys, width);
    add_channel(node, target, track, type, it->second, keys.size());
  };
  for (std::size_t node = 0; node < tree.size(); ++node) {
    if (static_cast<int>(node) == tree.common_root) continue;
    NodeTracks& t = tracks.nodes[node];
    if (reduced != nullptr) {
      if (t.translation.varying) add_reduced(node, 0, t.translation, "translation", "VEC3", 3);
      if (t.rotation.varying) add_reduced(node, 1, t.rotation, "rotation", "VEC4", 4);
      if (t.scale.varying) add_reduced(node, 2, t.scale, "scale", "VEC3", 3);
      continue;
    }
    if (t.translation.varying) add_channel(node, "translation", t.translation, "VEC3", input(), frames);
    if (t.rotation.varying) add_channel(node, "rotation", t.rotation, "VEC4", input(), frames);
    if (t.scale.varying) add_channel(node, "scale", t.scale, "VEC3", input(), frames);
  }
  if (channels.empty()) {
    // A glTF animation needs a channel: keep the first joint's rotation, constant as it is.
    const std::size_t node = static_cast<std::size_t>(tree.joint_node[0]);
    Track& track = tracks.nodes[node].rotation;
    track = Track{};  // a reduced clip's may have varied a little, and been dropped
    for (std::size_t f = 0; f < frames; ++f) push(track.values, tree.rest[node].rotation.data(), 4);
    add_channel(node, "rotation", track, "VEC4", input(), frames);
  }
  for (auto& [group, view] : shared) view.close(data);
  return {{"name", clip.name}, {"channels", channels}, {"samplers", samplers}};
}

}  // namespace posec::gltf_write
