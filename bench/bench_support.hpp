// Shared inputs for posec's benchmarks: a small BVH generated in memory, and the large file named
// by POSEC_BENCH_BVH, read (and parsed) once per process, outside every timed loop.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <benchmark/benchmark.h>

#include "posec/formats/bvh.hpp"

namespace posec::bench {

// A deterministic BVH: a root with 6 channels, `joints - 1` more joints with 3 rotation channels
// (zxy), an End Site on every chain tip, and `frames` motion lines of varied numbers. LF endings.
[[nodiscard]] std::string make_small_bvh(std::size_t joints = 8, std::size_t frames = 300);

// The small BVH above, made once.
[[nodiscard]] const std::string& small_bvh_text();

// The text of the file named by POSEC_BENCH_BVH, read once. nullptr (and *error set) when the
// variable is unset or empty or the file cannot be read.
[[nodiscard]] const std::string* large_bvh_text(std::string* error);
[[nodiscard]] std::string large_bvh_path();  // the variable's value ("" when unset)

// The large file parsed once with default options; nullptr (and *error set) as above or when it
// does not parse.
[[nodiscard]] const BvhDocument* large_bvh_document(std::string* error);

// read_bvh with default options and no warning sink.
// The motion on `threads` threads (BvhReadOptions::threads).
[[nodiscard]] BvhDocument parse_bvh(const std::string& text, const std::string& source, unsigned threads = 1);

// Wall time of a benchmark's whole timed loop, for counters in plain nanoseconds per unit (per
// joint-frame, per value): Google Benchmark's inverted rate counters print seconds ("112s" for
// 112 ns in 1.7), so these are computed here and reported as plain numbers. Start it just before
// `for (auto _ : state)` and read it just after.
class LoopClock {
 public:
  LoopClock();
  // Nanoseconds per unit over the loop so far; `units` per iteration. 0 when nothing ran.
  [[nodiscard]] double ns_per(const benchmark::State& state, double units) const;

 private:
  std::int64_t start_ns_;
};

}  // namespace posec::bench
