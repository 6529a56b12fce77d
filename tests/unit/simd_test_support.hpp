// Running a test body on every SIMD instruction set posec's kernels are compiled for.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include <hwy/targets.h>

#include "model/simd_targets.hpp"
#include "posec/model/fk.hpp"

namespace posec::test {

// Runs body once per instruction set that is compiled in and that this processor supports, with
// posec's kernels forced to it.
template <class Body>
void for_each_simd_target(Body body) {
  const std::vector<std::int64_t> targets = simd::compiled_and_supported_targets();
  ASSERT_GE(targets.size(), 1u);
  for (const std::int64_t target : targets) {
    simd::set_targets_for_test(target);
    SCOPED_TRACE(::testing::Message() << "target " << hwy::TargetName(target));
    EXPECT_STREQ(fk_simd_target(), hwy::TargetName(target));
    body();
  }
  simd::set_targets_for_test(0);
}

}  // namespace posec::test
