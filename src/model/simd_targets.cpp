// Which Highway targets this processor runs (see simd_targets.hpp for why posec asks itself).
#include "model/simd_targets.hpp"

#include <cpuid.h>

#include <atomic>
#include <initializer_list>

namespace posec::simd {

namespace {

// The baseline: what HWY_CHOOSE_FALLBACK gives, which any x86-64 runs.
#if HWY_TARGETS & HWY_EMU128
constexpr std::int64_t kBaseline = HWY_EMU128;
#elif HWY_TARGETS & HWY_SCALAR
constexpr std::int64_t kBaseline = HWY_SCALAR;
#else
constexpr std::int64_t kBaseline = HWY_STATIC_TARGET;
#endif

struct Cpuid {
  std::uint32_t eax = 0, ebx = 0, ecx = 0, edx = 0;
};

Cpuid cpuid(std::uint32_t leaf, std::uint32_t subleaf) {
  Cpuid r;
  if (static_cast<std::uint32_t>(__get_cpuid_max(0, nullptr)) >= leaf) {
    __cpuid_count(leaf, subleaf, r.eax, r.ebx, r.ecx, r.edx);
  }
  return r;
}

bool all_bits(std::uint32_t word, std::initializer_list<int> bits) {
  for (const int bit : bits) {
    if ((word >> bit & 1u) == 0) return false;
  }
  return true;
}

// Each target needs every feature of the one below it and those Highway compiles it with
// (HWY_TARGET_STR_SSSE3, _SSE4, _AVX2, _AVX3 and AVX3_DL's list in hwy/ops/set_macros-inl.h), read
// from CPUID (leaf 1, leaf 7 subleaves 0 and 1), and for AVX and AVX-512 the OS's promise (XCR0) to
// save their registers. (__builtin_cpu_supports would do, but clang 14 knows neither f16c, vaes
// nor avxvnni.)
std::int64_t detect() {
  std::int64_t targets = HWY_SCALAR | HWY_EMU128;
  const Cpuid one = cpuid(1, 0);
  const Cpuid seven = cpuid(7, 0);
  const Cpuid seven_one = seven.eax >= 1 ? cpuid(7, 1) : Cpuid{};  // EAX: the last subleaf
  if (!(all_bits(one.edx, {26}) && all_bits(one.ecx, {9}))) return targets;  // sse2, ssse3
  targets |= HWY_SSSE3;
  if (!all_bits(one.ecx, {19, 20, 1, 25})) return targets;  // sse4.1, sse4.2, pclmul, aes
  targets |= HWY_SSE4;
  std::uint64_t xcr0 = 0;
  if (all_bits(one.ecx, {27})) {  // OSXSAVE: XGETBV is there
    std::uint32_t lo = 0, hi = 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    xcr0 = (std::uint64_t{hi} << 32) | lo;
  }
  const bool os_avx = (xcr0 & 0x6) == 0x6;       // XMM and YMM state
  const bool os_avx512 = (xcr0 & 0xE6) == 0xE6;  // and opmask, ZMM_Hi256, Hi16_ZMM
  // avx, fma, f16c; avx2, bmi, bmi2
  if (!(os_avx && all_bits(one.ecx, {28, 12, 29}) && all_bits(seven.ebx, {5, 3, 8}))) return targets;
  targets |= HWY_AVX2;
  if (!(os_avx512 && all_bits(seven.ebx, {16, 31, 17, 30}))) return targets;  // avx512f, vl, dq, bw
  targets |= HWY_AVX3;
  // vpclmulqdq, avx512vbmi, avx512vbmi2, vaes, avx512bitalg, avx512vpopcntdq; avxvnni
  if (!(all_bits(seven.ecx, {10, 1, 6, 9, 12, 14}) && all_bits(seven_one.eax, {4}))) return targets;
  return targets | HWY_AVX3_DL;
}

std::atomic<std::int64_t> test_targets{0};

}  // namespace

std::int64_t supported_targets() {
  static const std::int64_t processor = detect();
  const std::int64_t forced = test_targets.load(std::memory_order_relaxed);
  return forced != 0 ? forced : processor;
}

void set_targets_for_test(std::int64_t targets) { test_targets.store(targets, std::memory_order_relaxed); }

std::vector<std::int64_t> compiled_and_supported_targets() {
  std::vector<std::int64_t> result;
  const std::int64_t supported = supported_targets();
  for (const std::int64_t target : kTargetsBestFirst) {
    if ((HWY_TARGETS & target) != 0 && (supported & target) != 0) result.push_back(target);
  }
  if (result.empty() || result.back() != kBaseline) result.push_back(kBaseline);
  return result;
}

}  // namespace posec::simd
