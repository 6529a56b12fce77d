// Sine and cosine of one vector of doubles, for the batched kernels (fk_batch.cpp, trs_batch.cpp):
// Highway's contrib/math Sin and Cos (at most 3 ulp, valid for |x| ≤ 39000); lanes outside that
// range, and NaN or infinite angles, are recomputed with std::sin and std::cos, and an angle of
// exactly ±0 gives cos = 1 and sin = the angle, as std::cos and std::sin do.
// Included once per target by Highway's foreach_target, hence the toggling guard.
#if defined(POSEC_CORE_SIMD_SIN_COS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef POSEC_CORE_SIMD_SIN_COS_INL_H_
#undef POSEC_CORE_SIMD_SIN_COS_INL_H_
#else
#define POSEC_CORE_SIMD_SIN_COS_INL_H_
#endif

#include <cmath>
#include <cstddef>

#include "hwy/highway.h"
#include "hwy/contrib/math/math-inl.h"

HWY_BEFORE_NAMESPACE();
namespace posec {
namespace HWY_NAMESPACE {
namespace simd {

namespace hn = hwy::HWY_NAMESPACE;

// Highway documents Sin and Cos on doubles as valid (≤ 3 ulp) for |x| ≤ 39000.
constexpr double kSinCosLimit = 39000.0;

template <class D, class V>
HWY_INLINE void sin_cos(D d, V x, V& s, V& c) {
  // Le is false for NaN, so NaN and ±inf take the scalar path too. Out-of-range lanes are zeroed
  // before Sin and Cos: their range reduction converts to int32, which for NaN or huge values is
  // undefined in the portable (emulated) targets.
  const auto in_range = hn::Le(hn::Abs(x), hn::Set(d, kSinCosLimit));
  const V safe = hn::IfThenElseZero(in_range, x);
  s = hn::Sin(d, safe);
  c = hn::Cos(d, safe);
  if (HWY_UNLIKELY(!hn::AllTrue(d, in_range))) {
    HWY_ALIGN double xs[HWY_MAX_BYTES / sizeof(double)];
    HWY_ALIGN double ss[HWY_MAX_BYTES / sizeof(double)];
    HWY_ALIGN double cs[HWY_MAX_BYTES / sizeof(double)];
    hn::Store(x, d, xs);
    hn::Store(s, d, ss);
    hn::Store(c, d, cs);
    for (std::size_t i = 0; i < hn::Lanes(d); ++i) {
      if (!(std::fabs(xs[i]) <= kSinCosLimit)) {
        ss[i] = std::sin(xs[i]);
        cs[i] = std::cos(xs[i]);
      }
    }
    s = hn::Load(d, ss);
    c = hn::Load(d, cs);
  }
  const auto zero = hn::Eq(x, hn::Zero(d));
  s = hn::IfThenElse(zero, x, s);
  c = hn::IfThenElse(zero, hn::Set(d, 1.0), c);
}

}  // namespace simd
}  // namespace HWY_NAMESPACE
}  // namespace posec
HWY_AFTER_NAMESPACE();

#endif  // POSEC_CORE_SIMD_SIN_COS_INL_H_
