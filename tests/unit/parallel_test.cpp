// The shared pool behind parallel_for: every index once, loops from several threads at once, loops
// inside loops, and errors.
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "posec/base/parallel.hpp"

namespace posec {
namespace {

TEST(ParallelFor, RunsEveryIndexOnceForAnyThreadCount) {
  for (unsigned threads : {1u, 2u, 3u, 8u}) {
    for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{7}, std::size_t{1000}}) {
      std::vector<std::atomic<int>> runs(count);
      parallel_for(count, threads, [&](std::size_t i) { ++runs[i]; });
      for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << threads << " threads, index " << i;
    }
  }
}

TEST(ParallelFor, LoopsStartedOnSeveralThreadsAtOnceShareThePool) {
  // Four callers, each a few hundred short loops: each must finish whether or not the pool's
  // workers are busy with another caller's loop.
  std::atomic<std::size_t> total{0};
  {
    std::vector<std::jthread> callers;
    for (int c = 0; c < 4; ++c) {
      callers.emplace_back([&] {
        for (int round = 0; round < 300; ++round) {
          parallel_for(16, 3, [&](std::size_t) { total.fetch_add(1, std::memory_order_relaxed); });
        }
      });
    }
  }
  EXPECT_EQ(total.load(), std::size_t{4 * 300 * 16});
}

TEST(ParallelFor, ALoopInsideALoopFinishes) {
  std::atomic<std::size_t> total{0};
  parallel_for(8, 4, [&](std::size_t) {
    parallel_for(8, 4, [&](std::size_t) { total.fetch_add(1, std::memory_order_relaxed); });
  });
  EXPECT_EQ(total.load(), std::size_t{64});
}

TEST(ParallelFor, RethrowsTheFirstErrorAfterTheOtherIndicesFinish) {
  std::atomic<std::size_t> done{0};
  EXPECT_THROW(parallel_for(100, 4,
                            [&](std::size_t i) {
                              if (i == 10) throw std::runtime_error("index 10");
                              done.fetch_add(1, std::memory_order_relaxed);
                            }),
               std::runtime_error);
  // The loop goes on past the error: every other index ran, and none is running now.
  EXPECT_EQ(done.load(), std::size_t{99});
  // The pool is still usable after an error.
  std::atomic<std::size_t> after{0};
  parallel_for(10, 4, [&](std::size_t) { ++after; });
  EXPECT_EQ(after.load(), std::size_t{10});
}

}  // namespace
}  // namespace posec
