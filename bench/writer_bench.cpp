// Writer throughput, in MB/s of output: the world-matrix CSV (positions and matrices layouts) and
// GLB, from a clip already in memory, through the format's writer as `posec compile`/`convert` call
// it (pulling the clip block by block where the writer streams).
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
#include "posec/base/parallel.hpp"

namespace {

struct Output {
  const char* format;     // the output format's name
  posec::CsvLayout layout = posec::CsvLayout::Matrices;
};

// What write_clips does for one clip already in memory.
void write_clip(const posec::BvhDocument& document, const posec::WriteOptions& options) {
  const std::unique_ptr<posec::ClipWriter> writer = posec::make_writer(options);
  posec::ClipSource source(document.skeleton, document.clip);
  const bool whole = writer->needs_whole_clips(document.skeleton);
  const posec::WriterClip clip{"clip", &source, whole ? &document.clip : nullptr};
  writer->set_threads(posec::resolve_threads(options.threads));
  writer->write(document.skeleton, {&clip, 1});
}

void write_benchmark(benchmark::State& state, const posec::BvhDocument& document, const Output& output) {
  posec::WriteOptions options;
  options.output_format = output.format;
  options.csv.layout = output.layout;
  options.threads = static_cast<unsigned>(state.range(0));
  std::uintmax_t bytes = 0;
  try {
    const auto probe = std::filesystem::temp_directory_path() /
                       ("posec_writer_bench_" + std::to_string(::getpid()) + "." + output.format);
    options.output_path = probe.string();
    write_clip(document, options);
    bytes = std::filesystem::file_size(probe);
    std::filesystem::remove(probe);
    options.output_path = "/dev/null";
    for (auto _ : state) write_clip(document, options);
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
