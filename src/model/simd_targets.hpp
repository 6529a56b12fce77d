// Run-time choice of the instruction set for posec's Highway kernels (fk_batch.cpp, trs_batch.cpp).
//
// The kernels are compiled once per target by Highway's foreach_target, as Highway intends; only
// the choice among them is posec's own. Highway's HWY_DYNAMIC_DISPATCH needs libhwy.so, and
// loading that library costs about 8 ms per process (its static initializer measures the timer),
// more than posec takes to convert a typical clip. Each target here is taken exactly when the
// processor and the OS support every feature Highway compiles that target with (HWY_TARGET_STR in
// hwy/ops/set_macros-inl.h), so no kernel can meet an instruction it was not allowed; a unit test
// checks the choice against libhwy's own detection.
#pragma once

#include <cstdint>
#include <iterator>
#include <vector>

#include "hwy/highway.h"

namespace posec::simd {

// The Highway target bits (HWY_SSSE3 … HWY_AVX3_DL, and the baseline every x86-64 runs) of this
// processor, or of the override set by set_targets_for_test.
[[nodiscard]] std::int64_t supported_targets();

// For tests: choose as if the processor had only `targets` (0: back to the processor's own).
void set_targets_for_test(std::int64_t targets);

// The targets compiled in that this processor runs, best first, the baseline last.
[[nodiscard]] std::vector<std::int64_t> compiled_and_supported_targets();

// The targets a Kernel may hold besides the baseline, best first (POSEC_SIMD_KERNEL's order).
inline constexpr std::int64_t kTargetsBestFirst[] = {HWY_AVX3_DL, HWY_AVX3, HWY_AVX2, HWY_SSE4, HWY_SSSE3};

// One kernel compiled for each target, best first; fallback is the baseline's.
template <class Fn>
struct Kernel {
  struct Entry {
    std::int64_t target;
    Fn fn;  // null where the target is not compiled in
  };
  Entry entries[std::size(kTargetsBestFirst)];
  Fn fallback;

  [[nodiscard]] Fn choose() const {
    const std::int64_t supported = supported_targets();
    for (const Entry& entry : entries) {
      if (entry.fn != nullptr && (supported & entry.target) != 0) return entry.fn;
    }
    return fallback;
  }
};

}  // namespace posec::simd

// The Kernel of a function defined in each target's namespace (after foreach_target), in the
// order of kTargetsBestFirst. HWY_CHOOSE_* give null for targets that are not compiled in.
#define POSEC_SIMD_KERNEL(FUNC)                                                              \
  {                                                                                          \
    {{HWY_AVX3_DL, HWY_CHOOSE_AVX3_DL(FUNC)}, {HWY_AVX3, HWY_CHOOSE_AVX3(FUNC)},             \
     {HWY_AVX2, HWY_CHOOSE_AVX2(FUNC)},       {HWY_SSE4, HWY_CHOOSE_SSE4(FUNC)},             \
     {HWY_SSSE3, HWY_CHOOSE_SSSE3(FUNC)}},                                                   \
        HWY_CHOOSE_FALLBACK(FUNC)                                                            \
  }
