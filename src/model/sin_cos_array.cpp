// sin_cos_array, compiled per instruction set by Highway's foreach_target (see simd_sin_cos-inl.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/sin_cos_array.cpp"
#include "hwy/foreach_target.h"  // must precede highway.h

#include "hwy/highway.h"

#include <cmath>
#include <cstddef>

#include "model/simd_sin_cos-inl.h"

HWY_BEFORE_NAMESPACE();
namespace posec {
namespace HWY_NAMESPACE {

namespace hn = hwy::HWY_NAMESPACE;

void SinCosArray(const double* x, std::size_t n, double* s, double* c) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) {
    hn::Vec<decltype(d)> vs;
    hn::Vec<decltype(d)> vc;
    simd::sin_cos(d, hn::LoadU(d, x + i), vs, vc);
    hn::StoreU(vs, d, s + i);
    hn::StoreU(vc, d, c + i);
  }
  for (; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace posec
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include "model/simd_targets.hpp"
#include "model/sin_cos_array.hpp"

namespace posec {

namespace {
const simd::Kernel<decltype(&HWY_STATIC_DISPATCH(SinCosArray))> kSinCosArray = POSEC_SIMD_KERNEL(SinCosArray);
}  // namespace

void sin_cos_array(const double* x, std::size_t n, double* s, double* c) {
  if (n != 0) kSinCosArray.choose()(x, n, s, c);
}

}  // namespace posec

#endif  // HWY_ONCE
