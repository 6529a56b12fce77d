// posec::read_bvh throughput (MB/s of BVH text) and forward kinematics over a BVH clip.
//
//   *_Small: a BVH generated in memory (8 joints, 300 frames); always available (ctest bench.smoke).
//   *_File:  the file named by POSEC_BENCH_BVH (bench/make_large_bvh.sh makes a ≥ 100 MB one from a
//            real clip); skipped with an error when the variable is unset. ReadBvh_File/threads:N
//            parses its motion on N threads.
//
// The file is read into memory once, outside the timed loops; ReadBvh times only the parse of the
// in-memory text (including the allocation of the frames × channels array), which is what
// bench/bvh_reader.sh sets beside `cat FILE > /dev/null`.
#include <algorithm>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fast_float/fast_float.h>

#include "bench_support.hpp"
#include "posec/base/error.hpp"
#include "posec/model/fk.hpp"

namespace {

using posec::bench::LoopClock;

// Frames per evaluate_clip call, as posec's compile pipeline does (memory that does not grow with
// the clip).
constexpr std::size_t kFkChunkFrames = 2048;

void read_bvh_benchmark(benchmark::State& state, const std::string& text, const std::string& source,
                        unsigned threads = 1) {
  std::size_t frames = 0;
  std::size_t channels = 0;
  std::size_t joints = 0;
  const LoopClock clock;
  try {
    for (auto _ : state) {
      posec::BvhDocument document = posec::bench::parse_bvh(text, source, threads);
      benchmark::DoNotOptimize(document.clip.values.data());
      benchmark::ClobberMemory();
      frames = document.clip.frame_count();
      channels = document.clip.dof_count;
      joints = document.skeleton.joint_count();
    }
  } catch (const posec::InputError& e) {
    state.SkipWithError(e.diagnostics().front().to_string().c_str());
    return;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["channels"] = static_cast<double>(channels);
  state.counters["joints"] = static_cast<double>(joints);
  state.counters["file_MB"] = static_cast<double>(text.size()) / 1e6;
  state.counters["ns_per_value"] = clock.ns_per(state, static_cast<double>(frames * channels));
}

void BM_ReadBvh_Small(benchmark::State& state) {
  read_bvh_benchmark(state, posec::bench::small_bvh_text(), "small.bvh");
}

void BM_ReadBvh_File(benchmark::State& state) {
  std::string error;
  const std::string* text = posec::bench::large_bvh_text(&error);
  if (text == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  read_bvh_benchmark(state, *text, posec::bench::large_bvh_path(), static_cast<unsigned>(state.range(0)));
}

// The ceiling for the reader's motion pass: fast_float over every number after the "Frame Time:"
// line into a preallocated array, with no line structure, checks or channel mapping. What
// read_bvh adds on top of this is its own cost.
void fast_float_only_benchmark(benchmark::State& state, const std::string& text) {
  const std::size_t time = text.find("Frame Time:");
  const std::size_t start = time == std::string::npos ? text.size() : text.find('\n', time);
  const char* const begin = text.data() + (start == std::string::npos ? text.size() : start);
  const char* const end = text.data() + text.size();
  std::vector<double> values(static_cast<std::size_t>(end - begin) / 2 + 1);
  std::size_t count = 0;
  const LoopClock clock;
  for (auto _ : state) {
    double* out = values.data();
    for (const char* p = begin; p < end;) {
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')) ++p;
      if (p == end) break;
      const auto result = fast_float::from_chars(p, end, *out);
      if (result.ec != std::errc()) {
        state.SkipWithError("not a number in the motion section");
        return;
      }
      p = result.ptr;
      ++out;
    }
    count = static_cast<std::size_t>(out - values.data());
    benchmark::DoNotOptimize(values.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(text.size()));
  state.counters["values"] = static_cast<double>(count);
  state.counters["ns_per_value"] = clock.ns_per(state, static_cast<double>(count));
}

void BM_FastFloatOnly_Small(benchmark::State& state) {
  fast_float_only_benchmark(state, posec::bench::small_bvh_text());
}

void BM_FastFloatOnly_File(benchmark::State& state) {
  std::string error;
  const std::string* text = posec::bench::large_bvh_text(&error);
  if (text == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  fast_float_only_benchmark(state, *text);
}

// FK over the whole clip on one thread, chunk by chunk into one reused buffer.
void evaluate_clip_benchmark(benchmark::State& state, const posec::BvhDocument& document) {
  const posec::Skeleton& skeleton = document.skeleton;
  const posec::Clip& clip = document.clip;
  const std::size_t joints = skeleton.joint_count();
  const std::size_t frames = clip.frame_count();
  std::vector<posec::Affine> world(std::min(frames, kFkChunkFrames) * joints);
  const LoopClock clock;
  for (auto _ : state) {
    for (std::size_t first = 0; first < frames; first += kFkChunkFrames) {
      const std::size_t count = std::min(kFkChunkFrames, frames - first);
      posec::evaluate_clip(skeleton, clip, first, count, std::span(world.data(), count * joints),
                           /*threads=*/1);
      benchmark::DoNotOptimize(world.data());
      benchmark::ClobberMemory();
    }
  }
  std::size_t moving = 0;  // joints with at least one channel (End Sites and fixed joints have none)
  for (const auto& joint : skeleton.joints()) moving += joint.channel_count > 0 ? 1 : 0;
  state.counters["frames"] = static_cast<double>(frames);
  state.counters["joints"] = static_cast<double>(joints);
  state.counters["moving_joints"] = static_cast<double>(moving);
  state.counters["channels"] = static_cast<double>(clip.dof_count);
  // Per joint of the skeleton (End Sites included) and frame; issue 7's target is ≤ 20 ns.
  state.counters["ns_per_joint_frame"] = clock.ns_per(state, static_cast<double>(frames * joints));
  state.counters["ns_per_frame"] = clock.ns_per(state, static_cast<double>(frames));
}

void BM_EvaluateClip_Small(benchmark::State& state) {
  static const posec::BvhDocument document =
      posec::bench::parse_bvh(posec::bench::small_bvh_text(), "small.bvh");
  evaluate_clip_benchmark(state, document);
}

void BM_EvaluateClip_File(benchmark::State& state) {
  std::string error;
  const posec::BvhDocument* document = posec::bench::large_bvh_document(&error);
  if (document == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  evaluate_clip_benchmark(state, *document);
}

}  // namespace

// Wall time throughout: the reader is set beside `cat`'s wall time, and the ns counters above are
// wall time too.
BENCHMARK(BM_ReadBvh_Small)->Unit(benchmark::kMicrosecond)->UseRealTime();
// The argument: the threads that parse the motion (BvhReadOptions::threads).
BENCHMARK(BM_ReadBvh_File)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FastFloatOnly_Small)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_FastFloatOnly_File)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EvaluateClip_Small)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_EvaluateClip_File)->Unit(benchmark::kMillisecond)->UseRealTime();
