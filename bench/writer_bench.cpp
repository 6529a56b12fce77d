// Writer throughput, in MB/s of output: the world-matrix CSV (positions and matrices layouts) and
// GLB, from a clip already in memory, through write_scene as `posec compile`/`convert` call it.
// Output goes to /dev/null (written in place, never renamed), so the disk is not what is timed.
//
//   *_Small: the small BVH generated in memory; always available (ctest bench.smoke).
//   *_File:  the file named by POSEC_BENCH_BVH; skipped with an error when the variable is unset.
//
// The output's size is measured once, by writing it to a temporary file before the timed loop.
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/base/error.hpp"

namespace {

struct Output {
  const char* format;     // write_scene's output_format
  posec::CsvLayout layout = posec::CsvLayout::Matrices;
};

posec::Scene scene_of(const posec::BvhDocument& document) {
  posec::Scene scene;
  scene.skeleton = document.skeleton;
  scene.clips.push_back(document.clip);
  scene.clip_names.push_back("clip");
  scene.clip_sources.push_back("clip.bvh");
  scene.euler_order = document.euler_order;
  return scene;
}

void write_benchmark(benchmark::State& state, const posec::BvhDocument& document, const Output& output) {
  const posec::Scene scene = scene_of(document);
  posec::WriteOptions options;
  options.output_format = output.format;
  options.csv.layout = output.layout;
  options.threads = static_cast<unsigned>(state.range(0));
  std::uintmax_t bytes = 0;
  try {
    const auto probe = std::filesystem::temp_directory_path() /
                       ("posec_writer_bench_" + std::to_string(::getpid()) + "." + output.format);
    options.output_path = probe.string();
    posec::write_scene(scene, options);
    bytes = std::filesystem::file_size(probe);
    std::filesystem::remove(probe);
    options.output_path = "/dev/null";
    for (auto _ : state) posec::write_scene(scene, options);
  } catch (const posec::InputError& e) {
    state.SkipWithError(e.diagnostics().front().to_string().c_str());
    return;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(bytes));
  state.counters["output_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["frames"] = static_cast<double>(document.clip.frame_count());
}

void small(benchmark::State& state, const Output& output) {
  static const posec::BvhDocument document = posec::bench::parse_bvh(posec::bench::small_bvh_text(), "small.bvh");
  write_benchmark(state, document, output);
}

void file(benchmark::State& state, const Output& output) {
  std::string error;
  const posec::BvhDocument* document = posec::bench::large_bvh_document(&error);
  if (document == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  write_benchmark(state, *document, output);
}

const Output kPositions{"csv", posec::CsvLayout::Positions};
const Output kMatrices{"csv", posec::CsvLayout::Matrices};
const Output kGlb{"glb"};

void BM_WritePositionsCsv_Small(benchmark::State& state) { small(state, kPositions); }
void BM_WriteMatricesCsv_Small(benchmark::State& state) { small(state, kMatrices); }
void BM_WriteGlb_Small(benchmark::State& state) { small(state, kGlb); }
void BM_WritePositionsCsv_File(benchmark::State& state) { file(state, kPositions); }
void BM_WriteMatricesCsv_File(benchmark::State& state) { file(state, kMatrices); }
void BM_WriteGlb_File(benchmark::State& state) { file(state, kGlb); }

}  // namespace

// The argument is the thread count (FK, CSV formatting, glTF workers).
BENCHMARK(BM_WritePositionsCsv_Small)->ArgName("threads")->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_WriteMatricesCsv_Small)->ArgName("threads")->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_WriteGlb_Small)->ArgName("threads")->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_WritePositionsCsv_File)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteMatricesCsv_File)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WriteGlb_File)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
