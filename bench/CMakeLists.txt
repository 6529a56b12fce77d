# Benchmarks (Google Benchmark, Debian libbenchmark-dev). Speed is measured here and reported by
# the scripts in this directory, never asserted by a timed test: the only ctest test below is a
# smoke run that exercises the benchmark code on tiny in-memory inputs.
#
#   cmake --preset release-tests && cmake --build --preset release-tests --target posec_bench
#   POSEC_BENCH_BVH=big.bvh build/release/bench/posec_bench     # all benchmarks
#   bench/bvh_reader.sh                                          # reader MB/s vs cat, peak RSS
#
# New benchmark files go into POSEC_BENCH_SOURCES; shared helpers
# (inputs from POSEC_BENCH_BVH, generated clips) live in bench_support.{hpp,cpp}.
find_package(benchmark REQUIRED)

set(POSEC_BENCH_SOURCES
  main.cpp
  bench_support.cpp
  bvh_reader_bench.cpp
  fk_bench.cpp
  writer_bench.cpp
  jacobian_bench.cpp
  skin_bench.cpp
)
add_executable(posec_bench ${POSEC_BENCH_SOURCES})
# fast_float (found by the top level) for the reader's baseline: number parsing alone.
target_link_libraries(posec_bench PRIVATE posec::posec benchmark::benchmark FastFloat::fast_float)

if(POSEC_BUILD_TESTS)
  # Not a timing: runs every "Small" benchmark for a few milliseconds so the code is exercised in CI.
  # The large-file benchmarks need POSEC_BENCH_BVH and are not run here.
  add_test(NAME bench.smoke
    COMMAND posec_bench --benchmark_min_time=0.01 --benchmark_filter=Small)
  set_tests_properties(bench.smoke PROPERTIES
    LABELS bench
    TIMEOUT 120
    ENVIRONMENT "POSEC_BENCH_BVH="
    FAIL_REGULAR_EXPRESSION "ERROR OCCURRED")
endif()

# IK against ikpy and Pinocchio (bench/ik_vs_peers.sh): a plain executable, its timings per solve
# and per clip pass, not Google Benchmark's loops; the peers read the files it writes.
add_executable(posec_ik_bench ik_random_targets.cpp)
target_link_libraries(posec_ik_bench PRIVATE posec::posec)
