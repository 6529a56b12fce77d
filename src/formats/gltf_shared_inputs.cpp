// Inputs shared by tracks of like keys (gltf_shared_inputs.hpp).
#include "formats/gltf_shared_inputs.hpp"

#include <algorithm>
#include <bit>
#include <map>

namespace posec::gltf_write {

namespace {

// A set of tracks that will share one input: the union of their keys as a bitmap over the frames,
// so that the union of two groups is counted in frames / 64 steps whatever their keys.
struct Group {
  std::vector<std::uint64_t> frames;
  std::size_t count = 0;     // keys in the union
  double value_bytes = 0.0;  // the members' bytes at one key
  std::vector<std::size_t> members;
  bool merged = false;  // its union differs from its first member's keys
  bool alive = true;
};

double group_bytes(std::size_t keys, double value_bytes, const KeyCosts& costs) {
  return costs.input + (costs.time + value_bytes) * static_cast<double>(keys);
}

std::size_t union_count(const Group& a, const Group& b) {
  std::size_t n = 0;
  for (std::size_t w = 0; w < a.frames.size(); ++w) n += static_cast<std::size_t>(std::popcount(a.frames[w] | b.frames[w]));
  return n;
}

}  // namespace

void share_inputs(std::vector<KeyedTrack>& tracks, std::size_t frames, const KeyCosts& costs, std::size_t most_groups) {
  std::map<std::vector<std::uint32_t>, std::size_t> index;
  std::vector<Group> groups;
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    const std::vector<std::uint32_t>& keys = *tracks[t].keys;
    const auto [it, added] = index.emplace(keys, groups.size());
    if (added) {
      Group& g = groups.emplace_back();
      g.frames.assign((frames + 63) / 64, 0);
      for (const std::uint32_t f : keys) g.frames[f / 64] |= std::uint64_t{1} << (f % 64);
      g.count = keys.size();
    }
    Group& g = groups[it->second];
    g.members.push_back(t);
    g.value_bytes += tracks[t].value_bytes;
  }
  const std::size_t n = groups.size();
  if (n < 2 || n > most_groups) return;
  // saving[i·n + j], i < j: the bytes merging groups i and j saves (at most 0: none).
  std::vector<double> saving(n * n, 0.0);
  const auto measure = [&](std::size_t i, std::size_t j) {
    const Group& a = groups[i];
    const Group& b = groups[j];
    saving[i * n + j] = group_bytes(a.count, a.value_bytes, costs) + group_bytes(b.count, b.value_bytes, costs) -
                        group_bytes(union_count(a, b), a.value_bytes + b.value_bytes, costs);
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) measure(i, j);
  }
  while (true) {
    double best = 0.0;
    std::size_t bi = 0, bj = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!groups[i].alive) continue;
      for (std::size_t j = i + 1; j < n; ++j) {
        if (groups[j].alive && saving[i * n + j] > best) best = saving[i * n + j], bi = i, bj = j;
      }
    }
    if (best <= 0.0) break;
    Group& into = groups[bi];
    Group& from = groups[bj];
    for (std::size_t w = 0; w < into.frames.size(); ++w) into.frames[w] |= from.frames[w];
    into.count = 0;
    for (const std::uint64_t word : into.frames) into.count += static_cast<std::size_t>(std::popcount(word));
    into.value_bytes += from.value_bytes;
    into.members.insert(into.members.end(), from.members.begin(), from.members.end());
    into.merged = true;
    from.alive = false;
    from.frames = {};
    for (std::size_t k = 0; k < n; ++k) {
      if (k != bi && groups[k].alive) measure(std::min(k, bi), std::max(k, bi));
    }
  }
  for (const Group& g : groups) {
    if (!g.alive || !g.merged) continue;
    std::vector<std::uint32_t> keys;
    keys.reserve(g.count);
    for (std::size_t w = 0; w < g.frames.size(); ++w) {
      for (std::uint64_t word = g.frames[w]; word != 0; word &= word - 1) {
        keys.push_back(static_cast<std::uint32_t>(w * 64 + static_cast<std::size_t>(std::countr_zero(word))));
      }
    }
    for (const std::size_t t : g.members) *tracks[t].keys = keys;
  }
}

}  // namespace posec::gltf_write
