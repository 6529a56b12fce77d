// Forward kinematics on issue 7's reference case: a 30-joint humanoid whose joints are all 3-DoF
// Euler rotations about coordinate axes (the root a free joint: translation plus Euler rotation),
// with a deterministic clip in memory.
//
//   BM_FkPose_Small                   evaluate_pose, the scalar reference, one frame per call
//   BM_FkClip_Small/threads:1         evaluate_clip (the batched path) over 2048-frame chunks, 1 thread
//   BM_FkClip_Small/threads:2         the same on 2 threads
//   BM_FkWholeClip_Small/threads:N    evaluate_clip over the whole 8192-frame clip in one call, where
//                                     starting the second thread is paid once, not once a chunk
//   BM_FkClipPlan_Small/threads:N     BM_FkClip_Small with an FkPlan and an FkWorkspace made once, as
//                                     a caller that streams chunk after chunk keeps them
//   BM_FkChunks_Small/frames:N        evaluate_clip over N-frame chunks on 1 thread, where the
//                                     preparation each call on a Skeleton does weighs more
//   BM_FkChunksPlan_Small/frames:N    the same with a plan and a workspace made once
//
// Counter ns_per_joint_frame is wall time per joint per frame (issue 7's target: ≤ 20 ns on one
// core); compare the threads:1 and threads:2 rows of one run for the speed-up:
//
//   build/release/bench/posec_bench --benchmark_filter='BM_Fk' --benchmark_repetitions=5
//
// The threads:N rows are labelled with the instruction set the batched path chose ("AVX3" is
// AVX-512). "Small" because they need no input file (ctest bench.smoke runs them).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "posec/model/fk.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace {

using posec::bench::LoopClock;

constexpr std::size_t kJoints = 30;
constexpr std::size_t kClipFrames = 8192;
constexpr std::size_t kChunkFrames = 2048;  // as posec's compile pipeline evaluates a clip

// Hips (free) → spine chain with neck and head; two arms (clavicle, shoulder, elbow, wrist, two
// finger joints) off the chest; two legs (hip, knee, ankle, toe); padded with spine joints to 30.
// Euler orders vary as in real rigs.
std::string humanoid_json() {
  struct Spec {
    const char* name;
    const char* parent;
    const char* rotation;
    double x, y, z;
  };
  const std::vector<Spec> specs = {
      {"hips", "", "zxy", 0, 0.95, 0},        {"spine", "hips", "xyz", 0, 0.1, 0},
      {"spine1", "spine", "xyz", 0, 0.1, 0},  {"spine2", "spine1", "xyz", 0, 0.1, 0},
      {"chest", "spine2", "xyz", 0, 0.12, 0}, {"neck", "chest", "yxz", 0, 0.2, 0},
      {"neck1", "neck", "yxz", 0, 0.05, 0},   {"head", "neck1", "yxz", 0, 0.1, 0},
      {"head_end", "head", "xyz", 0, 0.1, 0}, {"l_clavicle", "chest", "zyx", 0.05, 0.15, 0},
      {"l_shoulder", "l_clavicle", "zyx", 0.12, 0, 0}, {"l_elbow", "l_shoulder", "zxy", 0.28, 0, 0},
      {"l_wrist", "l_elbow", "zxy", 0.25, 0, 0},       {"l_finger", "l_wrist", "xyz", 0.08, 0, 0},
      {"l_finger1", "l_finger", "xyz", 0.03, 0, 0},    {"r_clavicle", "chest", "zyx", -0.05, 0.15, 0},
      {"r_shoulder", "r_clavicle", "zyx", -0.12, 0, 0}, {"r_elbow", "r_shoulder", "zxy", -0.28, 0, 0},
      {"r_wrist", "r_elbow", "zxy", -0.25, 0, 0},       {"r_finger", "r_wrist", "xyz", -0.08, 0, 0},
      {"r_finger1", "r_finger", "xyz", -0.03, 0, 0},    {"l_hip", "hips", "zxy", 0.1, -0.05, 0},
      {"l_knee", "l_hip", "zxy", 0, -0.42, 0},          {"l_ankle", "l_knee", "zxy", 0, -0.4, 0},
      {"l_toe", "l_ankle", "xyz", 0, -0.05, 0.12},      {"r_hip", "hips", "zxy", -0.1, -0.05, 0},
      {"r_knee", "r_hip", "zxy", 0, -0.42, 0},          {"r_ankle", "r_knee", "zxy", 0, -0.4, 0},
      {"r_toe", "r_ankle", "xyz", 0, -0.05, 0.12},      {"spine_pad", "spine2", "xyz", 0, 0.02, 0},
  };
  std::string text =
      R"({"format": "posec-skeleton", "version": 1, "name": "bench_humanoid30", )"
      R"("units": {"length": "m", "angle": "rad"}, "joints": [)";
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const Spec& s = specs[i];
    if (i > 0) text += ", ";
    text += std::string(R"({"name": ")") + s.name + R"(", "type": ")" + (i == 0 ? "free" : "ball") +
            R"(", "rotation": ")" + s.rotation + R"(", "offset": [)" + std::to_string(s.x) + ", " +
            std::to_string(s.y) + ", " + std::to_string(s.z) + "]";
    if (*s.parent != '\0') text += std::string(R"(, "parent": ")") + s.parent + "\"";
    text += "}";
  }
  return text + "]}";
}

struct Humanoid {
  posec::Skeleton skeleton;
  posec::Clip clip;
};

const Humanoid& humanoid() {
  static const Humanoid h = [] {
    Humanoid out;
    out.skeleton = posec::read_skeleton_json(humanoid_json(), "bench_humanoid30.skeleton.json");
    out.clip.dof_count = out.skeleton.dof_count();
    std::vector<double> frame(out.clip.dof_count);
    for (std::size_t f = 0; f < kClipFrames; ++f) {
      const double t = static_cast<double>(f) / 30.0;
      for (std::size_t d = 0; d < frame.size(); ++d) {
        const double k = static_cast<double>(d);
        frame[d] = (out.skeleton.dofs()[d].kind == posec::DofKind::Length ? 0.5 : 1.2) *
                   std::sin(t * (1.0 + 0.07 * k) + k);
      }
      out.clip.append_frame(frame);
    }
    return out;
  }();
  if (h.skeleton.joint_count() != kJoints) std::abort();
  return h;
}

void add_shape_counters(benchmark::State& state, const posec::Skeleton& skeleton) {
  state.counters["joints"] = static_cast<double>(skeleton.joint_count());
  state.counters["dofs"] = static_cast<double>(skeleton.dof_count());
  state.counters["channels"] = static_cast<double>(skeleton.channels().size());
}

void BM_FkPose_Small(benchmark::State& state) {
  const Humanoid& h = humanoid();
  const std::size_t joints = h.skeleton.joint_count();
  std::vector<posec::Affine> world(joints);
  std::size_t f = 0;
  const LoopClock clock;
  for (auto _ : state) {
    posec::evaluate_pose(h.skeleton, h.clip.frame(f), world);
    benchmark::DoNotOptimize(world.data());
    benchmark::ClobberMemory();
    f = f + 1 == h.clip.frame_count() ? 0 : f + 1;
  }
  add_shape_counters(state, h.skeleton);
  state.counters["ns_per_joint_frame"] = clock.ns_per(state, static_cast<double>(joints));
}

// The clip in chunks of chunk_frames, each evaluated by one evaluate_clip call on `threads`: on the
// skeleton (which prepares it every call), or with_plan on an FkPlan and FkWorkspace made once.
void fk_clip_benchmark(benchmark::State& state, std::size_t chunk_frames, unsigned threads, bool with_plan) {
  const Humanoid& h = humanoid();
  const std::size_t joints = h.skeleton.joint_count();
  const std::size_t frames = h.clip.frame_count();
  std::vector<posec::Affine> world(chunk_frames * joints);
  const posec::FkPlan plan(h.skeleton);
  posec::FkWorkspace workspace;
  const LoopClock clock;
  for (auto _ : state) {
    for (std::size_t first = 0; first < frames; first += chunk_frames) {
      const std::size_t count = std::min(chunk_frames, frames - first);
      const std::span<posec::Affine> chunk(world.data(), count * joints);
      if (with_plan) {
        posec::evaluate_clip(plan, h.clip, first, count, chunk, workspace, threads);
      } else {
        posec::evaluate_clip(h.skeleton, h.clip, first, count, chunk, threads);
      }
      benchmark::DoNotOptimize(world.data());
      benchmark::ClobberMemory();
    }
  }
  add_shape_counters(state, h.skeleton);
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["threads"] = static_cast<double>(threads);
  state.counters["ns_per_joint_frame"] = clock.ns_per(state, static_cast<double>(frames * joints));
  state.SetLabel(posec::fk_simd_target());  // the instruction set the batched path dispatched to
}

unsigned threads_arg(const benchmark::State& state) { return static_cast<unsigned>(state.range(0)); }

void BM_FkClip_Small(benchmark::State& state) { fk_clip_benchmark(state, kChunkFrames, threads_arg(state), false); }
void BM_FkWholeClip_Small(benchmark::State& state) {
  fk_clip_benchmark(state, kClipFrames, threads_arg(state), false);
}
void BM_FkClipPlan_Small(benchmark::State& state) {
  fk_clip_benchmark(state, kChunkFrames, threads_arg(state), true);
}
void BM_FkChunks_Small(benchmark::State& state) {
  fk_clip_benchmark(state, static_cast<std::size_t>(state.range(0)), 1, false);
}
void BM_FkChunksPlan_Small(benchmark::State& state) {
  fk_clip_benchmark(state, static_cast<std::size_t>(state.range(0)), 1, true);
}

}  // namespace

BENCHMARK(BM_FkPose_Small)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_FkClip_Small)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FkWholeClip_Small)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FkClipPlan_Small)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
// Small chunks, as a caller streaming a clip piece by piece may use.
BENCHMARK(BM_FkChunks_Small)->ArgName("frames")->Arg(16)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FkChunksPlan_Small)->ArgName("frames")->Arg(16)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();
