// The number types the channel ops (channel_ops-inl.h) compute with: ScalarNumber, one frame in
// plain doubles (the scalar reference: local_matrix, evaluate_pose, local_trs), and
// VectorNumber<D>, one frame per lane of a Highway vector (the batched kernels). Each supplies
// set, add, sub, mul, div, sqrt, the multiply-adds, masks and select, and sin_cos.
//
// They differ in a few places on purpose, each because the scalar and the SIMD path have always
// rounded that way and posec's outputs are bit-for-bit stable (a byte manifest of them exists):
// add_mul against mul_add, add_products, times_product and kCoordinateTranslations.
//
// Per target, like channel_ops-inl.h; for the scalar files the static target is the baseline
// (SCALAR with GCC, EMU128 with clang), whose HWY_BEFORE_NAMESPACE adds no target attributes, so
// their code is built with the flags it always had.
#if defined(POSEC_MODEL_CHANNEL_NUMBERS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef POSEC_MODEL_CHANNEL_NUMBERS_INL_H_
#undef POSEC_MODEL_CHANNEL_NUMBERS_INL_H_
#else
#define POSEC_MODEL_CHANNEL_NUMBERS_INL_H_
#endif

#include <cmath>

#include "hwy/highway.h"
#include "model/simd_sin_cos-inl.h"

HWY_BEFORE_NAMESPACE();
namespace posec {
namespace HWY_NAMESPACE {
namespace channel_ops {

namespace hn = hwy::HWY_NAMESPACE;

// One frame in plain doubles: the scalar reference (local_matrix, evaluate_pose, local_trs).
struct ScalarNumber {
  using T = double;
  using Mask = bool;

  // The scalar reference multiplies a translation's whole direction vector, zero components
  // included, where the SIMD path adds one column times the distance: 0·d terms change the sign of
  // a zero result (a −0 offset) and turn an infinite distance into NaN, so each keeps its form.
  static constexpr bool kCoordinateTranslations = false;

  static T set(double x) { return x; }
  static T add(T a, T b) { return a + b; }
  static T sub(T a, T b) { return a - b; }
  static T mul(T a, T b) { return a * b; }
  static T div(T a, T b) { return a / b; }
  static T sqrt(T a) { return std::sqrt(a); }
  // a·b + c, c + a·b and c − a·b, two roundings each. mul_add and add_mul differ only in which
  // operand an x86 addition sees first, which decides which of two NaNs it returns (and so the
  // sign of a NaN entry); each op uses the order the reference always had, NaN bits included.
  static T mul_add(T a, T b, T c) { return a * b + c; }
  static T add_mul(T c, T a, T b) { return c + a * b; }
  static T neg_mul_add(T a, T b, T c) { return c - a * b; }
  // acc + (a0·b0 + a1·b1 + a2·b2): the products summed, then added to acc.
  static T add_products(T acc, T a0, T b0, T a1, T b1, T a2, T b2) {
    return acc + (a0 * b0 + a1 * b1 + a2 * b2);
  }
  // x·p·q for constants p and q, left to right.
  static T times_product(T x, double p, double q) { return x * p * q; }

  static Mask greater(T a, T b) { return a > b; }
  static Mask all_lanes() { return true; }
  static Mask no_lanes() { return false; }
  static Mask either(Mask a, Mask b) { return a || b; }
  static bool none(Mask m) { return !m; }
  static T select(Mask m, T yes, T no) { return m ? yes : no; }

  static void sin_cos(T x, T& s, T& c) {
    s = std::sin(x);
    c = std::cos(x);
  }
};

// One frame per lane of a Highway vector (fk_batch.cpp, trs_batch.cpp).
template <class D>
struct VectorNumber {
  using T = hn::Vec<D>;
  using Mask = hn::Mask<D>;

  static constexpr bool kCoordinateTranslations = true;

  static HWY_INLINE T set(double x) { return hn::Set(D(), x); }
  static HWY_INLINE T add(T a, T b) { return hn::Add(a, b); }
  static HWY_INLINE T sub(T a, T b) { return hn::Sub(a, b); }
  static HWY_INLINE T mul(T a, T b) { return hn::Mul(a, b); }
  static HWY_INLINE T div(T a, T b) { return hn::Div(a, b); }
  static HWY_INLINE T sqrt(T a) { return hn::Sqrt(a); }
  // Fused (one rounding) where the target has FMA.
  static HWY_INLINE T mul_add(T a, T b, T c) { return hn::MulAdd(a, b, c); }
  static HWY_INLINE T add_mul(T c, T a, T b) { return hn::MulAdd(a, b, c); }
  static HWY_INLINE T neg_mul_add(T a, T b, T c) { return hn::NegMulAdd(a, b, c); }
  // The products accumulated into acc one multiply-add at a time: three FMAs where the target has
  // them, and no temporaries to keep alive beside the matrix.
  static HWY_INLINE T add_products(T acc, T a0, T b0, T a1, T b1, T a2, T b2) {
    return hn::MulAdd(a2, b2, hn::MulAdd(a1, b1, hn::MulAdd(a0, b0, acc)));
  }
  // x·(p·q): the constants' product formed once, as a scalar, instead of two vector multiplies.
  static HWY_INLINE T times_product(T x, double p, double q) { return hn::Mul(x, hn::Set(D(), p * q)); }

  static HWY_INLINE Mask greater(T a, T b) { return hn::Gt(a, b); }
  static HWY_INLINE Mask all_lanes() { return hn::Eq(hn::Zero(D()), hn::Zero(D())); }
  static HWY_INLINE Mask no_lanes() { return hn::Lt(hn::Zero(D()), hn::Zero(D())); }
  static HWY_INLINE Mask either(Mask a, Mask b) { return hn::Or(a, b); }
  static HWY_INLINE bool none(Mask m) { return hn::AllFalse(D(), m); }
  static HWY_INLINE T select(Mask m, T yes, T no) { return hn::IfThenElse(m, yes, no); }

  static HWY_INLINE void sin_cos(T x, T& s, T& c) { simd::sin_cos(D(), x, s, c); }
};

}  // namespace channel_ops
}  // namespace HWY_NAMESPACE
}  // namespace posec
HWY_AFTER_NAMESPACE();

#endif  // POSEC_MODEL_CHANNEL_NUMBERS_INL_H_
