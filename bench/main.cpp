// posec_bench's main: Google Benchmark's, plus the input file in the report's context.
#include <sys/stat.h>

#include <benchmark/benchmark.h>

#include "bench_support.hpp"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const std::string path = posec::bench::large_bvh_path();
  if (!path.empty()) {
    benchmark::AddCustomContext("posec_bench_bvh", path);
    struct stat info {};
    if (::stat(path.c_str(), &info) == 0) {
      benchmark::AddCustomContext("posec_bench_bvh_bytes", std::to_string(info.st_size));
    }
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
