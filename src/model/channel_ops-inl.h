// Each primitive channel op (ChannelOp) written once, for all four evaluators: the scalar matrix FK
// (fk.cpp), the SIMD matrix FK (fk_batch.cpp), the scalar TRS (trs.cpp) and the SIMD TRS
// (trs_batch.cpp). The ops are templates over a number type N (channel_numbers-inl.h):
// ScalarNumber, one frame in doubles, or VectorNumber<D>, one frame per lane of a Highway vector.
// N supplies the arithmetic; the ops say which entries combine how, and the two dispatches at the
// end (apply_channel for a matrix, accumulate_trs for a TRS) map a Channel onto them.
//
// Included once per target by Highway's foreach_target (from fk_batch.cpp and trs_batch.cpp), and
// once, for the static target, from the scalar files; hence the toggling guard, as in
// simd_sin_cos-inl.h.
#if defined(POSEC_MODEL_CHANNEL_OPS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef POSEC_MODEL_CHANNEL_OPS_INL_H_
#undef POSEC_MODEL_CHANNEL_OPS_INL_H_
#else
#define POSEC_MODEL_CHANNEL_OPS_INL_H_
#endif

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "hwy/highway.h"
#include "model/channel_numbers-inl.h"
#include "posec/model/skeleton.hpp"

HWY_BEFORE_NAMESPACE();
namespace posec {
namespace HWY_NAMESPACE {
namespace channel_ops {

// ---------------------------------------------------------------------------------------------
// Matrix ops: M ← M · C for a 3×4 affine M, m[r * 4 + c] (row r, column c; the fourth row is
// [0, 0, 0, 1]). Each right-multiplies in place, as the channels follow the joint's offset.

// M ← M · R3 for a row-major 3×3 R3; the translation column is unchanged.
template <class N, class T>
HWY_INLINE void multiply_linear(T (&m)[12], const T (&r)[9]) {
  for (int row = 0; row < 3; ++row) {
    const T a0 = m[row * 4 + 0];
    const T a1 = m[row * 4 + 1];
    const T a2 = m[row * 4 + 2];
    for (int col = 0; col < 3; ++col) {
      m[row * 4 + col] = N::add_mul(N::add_mul(N::mul(a0, r[col]), a1, r[3 + col]), a2, r[6 + col]);
    }
  }
}

// M ← M · T(v): the translation moves by M's linear part applied to v.
template <class N, class T>
HWY_INLINE void translate(T (&m)[12], T vx, T vy, T vz) {
  for (int row = 0; row < 3; ++row) {
    m[row * 4 + 3] = N::add_products(m[row * 4 + 3], m[row * 4 + 0], vx, m[row * 4 + 1], vy, m[row * 4 + 2], vz);
  }
}

// M ← M · T(distance along coordinate axis K): one column of M, scaled, moves the translation.
template <int K, class N, class T>
HWY_INLINE void translate_along(T (&m)[12], T distance) {
  for (int row = 0; row < 3; ++row) m[row * 4 + 3] = N::add_mul(m[row * 4 + 3], m[row * 4 + K], distance);
}

// The same about axis k known at run time, by a switch: a column index unknown to the compiler
// would keep the SIMD path's matrix in memory rather than in registers.
template <class N, class T>
HWY_INLINE void translate_coordinate(T (&m)[12], int k, T distance) {
  switch (k) {
    case 0: translate_along<0, N>(m, distance); break;
    case 1: translate_along<1, N>(m, distance); break;
    default: translate_along<2, N>(m, distance); break;
  }
}

// M ← M · R about coordinate axis k, with p = (k + 1) % 3 and q = (k + 2) % 3: only columns p and
// q mix, R[p][p] = c, R[p][q] = −s, R[q][p] = s, R[q][q] = c.
template <int P, int Q, class N, class T>
HWY_INLINE void rotate_plane(T (&m)[12], T c, T s) {
  for (int row = 0; row < 3; ++row) {
    const T mp = m[row * 4 + P];
    const T mq = m[row * 4 + Q];
    m[row * 4 + P] = N::add_mul(N::mul(mp, c), mq, s);
    m[row * 4 + Q] = N::neg_mul_add(mp, s, N::mul(mq, c));
  }
}

template <class N, class T>
HWY_INLINE void rotate_coordinate(T (&m)[12], int k, T c, T s) {
  switch (k) {
    case 0: rotate_plane<1, 2, N>(m, c, s); break;
    case 1: rotate_plane<2, 0, N>(m, c, s); break;
    default: rotate_plane<0, 1, N>(m, c, s); break;
  }
}

// M ← M · R(axis, angle) for a unit axis, Rodrigues' formula: R = c·I + s·[a]× + (1 − c)·a·aᵀ.
template <class N, class T>
HWY_INLINE void rotate_axis(T (&m)[12], const glm::dvec3& axis, T c, T s) {
  const T t = N::sub(N::set(1.0), c);
  const T xs = N::mul(N::set(axis.x), s);
  const T ys = N::mul(N::set(axis.y), s);
  const T zs = N::mul(N::set(axis.z), s);
  const T xyt = N::mul(N::set(axis.x * axis.y), t);
  const T xzt = N::mul(N::set(axis.x * axis.z), t);
  const T yzt = N::mul(N::set(axis.y * axis.z), t);
  const T r[9] = {N::mul_add(N::set(axis.x * axis.x), t, c), N::sub(xyt, zs), N::add(xzt, ys),
                  N::add(xyt, zs), N::mul_add(N::set(axis.y * axis.y), t, c), N::sub(yzt, xs),
                  N::sub(xzt, ys), N::add(yzt, xs), N::mul_add(N::set(axis.z * axis.z), t, c)};
  multiply_linear<N>(m, r);
}

// M ← M · (k·I + (s − k)·a·aᵀ): `along` along the axis, `across` across it. across_is_one says
// that across is exactly 1 (a scale channel), so the columns across need no multiply.
template <class N, class T>
HWY_INLINE void axial_scale(T (&m)[12], const Axis& axis, T along, T across, bool across_is_one) {
  if (axis.index >= 0) {
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) {
        if (col == axis.index) {
          m[row * 4 + col] = N::mul(m[row * 4 + col], along);
        } else if (!across_is_one) {
          m[row * 4 + col] = N::mul(m[row * 4 + col], across);
        }
      }
    }
    return;
  }
  const glm::dvec3& u = axis.direction;
  const T difference = N::sub(along, across);
  T r[9];
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      const T term = N::times_product(difference, u[row], u[col]);
      r[row * 3 + col] = row == col ? N::add(across, term) : term;
    }
  }
  multiply_linear<N>(m, r);
}

// |q| as both quaternion ops test it. Its sign test (> 0, false for NaN) does not depend on the
// order of the sum: a sum of squares is positive exactly when one rounded square is.
template <class N, class T>
HWY_INLINE T quaternion_norm(T x, T y, T z, T w) {
  return N::sqrt(N::add_mul(N::add_mul(N::add_mul(N::mul(x, x), y, y), z, z), w, w));
}

// M ← M · R(q / |q|). Readers reject zero quaternions; a frame whose q is zero (or NaN) keeps M
// as it is rather than divide by zero.
template <class N, class T>
HWY_INLINE void rotate_quaternion(T (&m)[12], T x, T y, T z, T w) {
  const T norm = quaternion_norm<N>(x, y, z, w);
  const typename N::Mask usable = N::greater(norm, N::set(0.0));
  if (N::none(usable)) return;
  const T safe = N::select(usable, norm, N::set(1.0));
  x = N::div(x, safe);
  y = N::div(y, safe);
  z = N::div(z, safe);
  w = N::div(w, safe);
  const T one = N::set(1.0);
  const T two = N::set(2.0);
  const T x2 = N::mul(two, x);
  const T y2 = N::mul(two, y);
  const T z2 = N::mul(two, z);
  const T r[9] = {
      N::sub(N::sub(one, N::mul(y2, y)), N::mul(z2, z)), N::sub(N::mul(x2, y), N::mul(N::mul(two, w), z)),
      N::add(N::mul(x2, z), N::mul(N::mul(two, w), y)),  N::add(N::mul(x2, y), N::mul(N::mul(two, w), z)),
      N::sub(N::sub(one, N::mul(x2, x)), N::mul(z2, z)), N::sub(N::mul(y2, z), N::mul(N::mul(two, w), x)),
      N::sub(N::mul(x2, z), N::mul(N::mul(two, w), y)),  N::add(N::mul(y2, z), N::mul(N::mul(two, w), x)),
      N::sub(N::sub(one, N::mul(x2, x)), N::mul(y2, y))};
  T rotated[12];
  for (int i = 0; i < 12; ++i) rotated[i] = m[i];
  multiply_linear<N>(rotated, r);
  for (int i = 0; i < 12; ++i) m[i] = N::select(usable, rotated[i], m[i]);
}

// M ← M · H, H = I + Σ k_t·E(row_t, column_t): column column_t gains k_t times column row_t, all
// terms reading M as it was before the channel.
template <class N, class T>
HWY_INLINE void shear(T (&m)[12], const Channel& ch, const T* ks) {
  T before[12];
  for (int i = 0; i < 12; ++i) before[i] = m[i];
  for (int t = 0; t < ch.shear_term_count; ++t) {
    const int row = ch.shear_terms[static_cast<std::size_t>(t)] / 3;
    const int column = ch.shear_terms[static_cast<std::size_t>(t)] % 3;
    for (int r = 0; r < 3; ++r) m[r * 4 + column] = N::add_mul(m[r * 4 + column], ks[t], before[r * 4 + row]);
  }
}

// ---------------------------------------------------------------------------------------------
// Channel values and the matrix dispatch. `phi` is the evaluator's view of Φ: phi.dof(k) gives
// DoF k as an N::T (one value, or one frame per lane).

// A channel's value: coefficient · Φ[dof] when it drives a DoF, else its constant (radians for
// rotations, the skeleton's length unit for translations).
template <class N, class Phi>
HWY_INLINE typename N::T channel_value(const Channel& ch, const Phi& phi) {
  return ch.dof >= 0 ? N::mul(N::set(ch.coefficient), phi.dof(ch.dof)) : N::set(ch.constant);
}

// M ← M · C for one channel.
template <class N, class Phi>
HWY_INLINE void apply_channel(typename N::T (&m)[12], const Channel& ch, const Phi& phi) {
  using T = typename N::T;
  switch (ch.op) {
    case ChannelOp::Translate: {
      const T value = channel_value<N>(ch, phi);
      if (N::kCoordinateTranslations && ch.axis.index >= 0) {
        translate_coordinate<N>(m, ch.axis.index, value);
      } else {
        const glm::dvec3& u = ch.axis.direction;
        translate<N>(m, N::mul(N::set(u.x), value), N::mul(N::set(u.y), value), N::mul(N::set(u.z), value));
      }
      break;
    }
    case ChannelOp::Rotate: {
      T s;
      T c;
      if (ch.dof >= 0) {
        N::sin_cos(channel_value<N>(ch, phi), s, c);
      } else {  // once per call, not per lane
        s = N::set(std::sin(ch.constant));
        c = N::set(std::cos(ch.constant));
      }
      if (ch.axis.index >= 0) {
        rotate_coordinate<N>(m, ch.axis.index, c, s);
      } else {
        rotate_axis<N>(m, ch.axis.direction, c, s);
      }
      break;
    }
    case ChannelOp::Scale:
      axial_scale<N>(m, ch.axis, channel_value<N>(ch, phi), N::set(1.0), true);
      break;
    case ChannelOp::Volume: {
      const T value = channel_value<N>(ch, phi);
      axial_scale<N>(m, ch.axis, value, N::div(N::set(1.0), N::sqrt(value)), false);
      break;
    }
    case ChannelOp::Shear: {
      T ks[6];  // shear factors read Φ as it is: no coefficient
      for (int t = 0; t < ch.shear_term_count; ++t) {
        ks[t] = ch.dof >= 0 ? phi.dof(ch.dof + t) : N::set(ch.constant);
      }
      shear<N>(m, ch, ks);
      break;
    }
    case ChannelOp::Quaternion:
      if (ch.dof >= 0) {
        rotate_quaternion<N>(m, phi.dof(ch.dof), phi.dof(ch.dof + 1), phi.dof(ch.dof + 2), phi.dof(ch.dof + 3));
      } else {
        const auto& q = ch.constant_quat;
        rotate_quaternion<N>(m, N::set(q[0]), N::set(q[1]), N::set(q[2]), N::set(q[3]));
      }
      break;
  }
}

// ---------------------------------------------------------------------------------------------
// TRS ops: a joint whose channels are translations, then rotations, then axis scales
// (trs_by_construction) has L = T·R·S, accumulated component by component without a matrix.

template <class T>
struct QuatOf {
  T x, y, z, w;
};

// a ⊗ b, the rotation a·b (Hamilton product).
template <class N, class T>
HWY_INLINE QuatOf<T> quaternion_product(const QuatOf<T>& a, const QuatOf<T>& b) {
  return {N::sub(N::add(N::add(N::mul(a.w, b.x), N::mul(a.x, b.w)), N::mul(a.y, b.z)), N::mul(a.z, b.y)),
          N::add(N::add(N::sub(N::mul(a.w, b.y), N::mul(a.x, b.z)), N::mul(a.y, b.w)), N::mul(a.z, b.x)),
          N::add(N::sub(N::add(N::mul(a.w, b.z), N::mul(a.x, b.y)), N::mul(a.y, b.x)), N::mul(a.z, b.w)),
          N::sub(N::sub(N::sub(N::mul(a.w, b.w), N::mul(a.x, b.x)), N::mul(a.y, b.y)), N::mul(a.z, b.z))};
}

template <class N, class T>
HWY_INLINE QuatOf<T> select(typename N::Mask mask, const QuatOf<T>& yes, const QuatOf<T>& no) {
  return {N::select(mask, yes.x, no.x), N::select(mask, yes.y, no.y), N::select(mask, yes.z, no.z),
          N::select(mask, yes.w, no.w)};
}

// A local transform being accumulated: the translation starts at the joint's offset, the rotation
// at the first rotation channel (until then the product is not formed), the scale at 1. The
// rotation is left unnormalised: the evaluator normalises it once, at the end.
template <class N>
struct TrsAccumulator {
  using T = typename N::T;
  T t[3];
  QuatOf<T> q;
  T s[3];
  typename N::Mask rotated;  // the frames (lanes) that have met a rotation
  bool any_rotated = false;  // whether any has: before that, no product is needed

  explicit TrsAccumulator(const glm::dvec3& offset)
      : t{N::set(offset.x), N::set(offset.y), N::set(offset.z)},
        q{N::set(0.0), N::set(0.0), N::set(0.0), N::set(1.0)},
        s{N::set(1.0), N::set(1.0), N::set(1.0)},
        rotated(N::no_lanes()) {}

  // q ← q · r in the frames that have met a rotation, r in the others.
  HWY_INLINE QuatOf<T> rotated_by(const QuatOf<T>& r) const {
    return any_rotated ? select<N>(rotated, quaternion_product<N>(q, r), r) : r;
  }
  HWY_INLINE void rotate(const QuatOf<T>& r) {
    q = rotated_by(r);
    rotated = N::all_lanes();
    any_rotated = true;
  }
  // The same only in the frames `usable`.
  HWY_INLINE void rotate(const QuatOf<T>& r, typename N::Mask usable) {
    q = select<N>(usable, rotated_by(r), q);
    rotated = N::either(rotated, usable);
    any_rotated = true;
  }
};

template <class N>
HWY_INLINE void trs_translate(TrsAccumulator<N>& trs, const glm::dvec3& direction, typename N::T value) {
  for (int i = 0; i < 3; ++i) trs.t[i] = N::add(trs.t[i], N::mul(N::set(direction[i]), value));
}

// A rotation by `angle` about a unit axis: the unit quaternion (a·sin(angle/2), cos(angle/2)).
template <class N>
HWY_INLINE void trs_rotate(TrsAccumulator<N>& trs, const glm::dvec3& axis, typename N::T angle) {
  typename N::T sine;
  typename N::T cosine;
  N::sin_cos(N::mul(N::set(0.5), angle), sine, cosine);
  trs.rotate({N::mul(N::set(axis.x), sine), N::mul(N::set(axis.y), sine), N::mul(N::set(axis.z), sine), cosine});
}

// A quaternion channel, as it is (normalised with the whole rotation at the end); as in
// rotate_quaternion, a zero (or NaN) quaternion leaves the rotation alone.
template <class N>
HWY_INLINE void trs_quaternion(TrsAccumulator<N>& trs, const QuatOf<typename N::T>& r) {
  trs.rotate(r, N::greater(quaternion_norm<N>(r.x, r.y, r.z, r.w), N::set(0.0)));
}

// Scale along coordinate axis k; a volume's along and across factors.
template <class N>
HWY_INLINE void trs_scale(TrsAccumulator<N>& trs, int k, typename N::T value) {
  trs.s[k] = N::mul(trs.s[k], value);
}
template <class N>
HWY_INLINE void trs_volume(TrsAccumulator<N>& trs, int k, typename N::T value) {
  const typename N::T across = N::div(N::set(1.0), N::sqrt(value));
  for (int i = 0; i < 3; ++i) trs.s[i] = N::mul(trs.s[i], i == k ? value : across);
}

// One channel into the TRS. Constant rotations go through N::sin_cos like driven ones (the SIMD
// TRS path has always done so; apply_channel takes std::sin for them).
template <class N, class Phi>
HWY_INLINE void accumulate_trs(TrsAccumulator<N>& trs, const Channel& ch, const Phi& phi) {
  switch (ch.op) {
    case ChannelOp::Translate:
      trs_translate<N>(trs, ch.axis.direction, channel_value<N>(ch, phi));
      break;
    case ChannelOp::Rotate:
      trs_rotate<N>(trs, ch.axis.direction, channel_value<N>(ch, phi));
      break;
    case ChannelOp::Quaternion:
      if (ch.dof >= 0) {
        trs_quaternion<N>(trs, {phi.dof(ch.dof), phi.dof(ch.dof + 1), phi.dof(ch.dof + 2), phi.dof(ch.dof + 3)});
      } else {
        const auto& q = ch.constant_quat;
        trs_quaternion<N>(trs, {N::set(q[0]), N::set(q[1]), N::set(q[2]), N::set(q[3])});
      }
      break;
    case ChannelOp::Scale:
      trs_scale<N>(trs, ch.axis.index, channel_value<N>(ch, phi));
      break;
    case ChannelOp::Volume:
      trs_volume<N>(trs, ch.axis.index, channel_value<N>(ch, phi));
      break;
    case ChannelOp::Shear:
      break;  // not T·R·S: trs_by_construction keeps such joints away
  }
}

}  // namespace channel_ops
}  // namespace HWY_NAMESPACE
}  // namespace posec
HWY_AFTER_NAMESPACE();

#endif  // POSEC_MODEL_CHANNEL_OPS_INL_H_
