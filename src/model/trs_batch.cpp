// local_trs for a block of frames at once: one SIMD lane per frame, compiled per instruction set by
// Highway's foreach_target and chosen at run time, like the FK kernel (fk_batch.cpp). The steps
// are local_trs's (trs.cpp), lane by lane: the offset plus the translations, the product of the
// rotations' unit quaternions from half-angle sines and cosines, the scales; then the rotation
// normalised. Only the sines and cosines differ from the scalar path (Highway's, within 3 ulp), as
// do fused multiply-adds where the target has them and the normalisation by one reciprocal. Lanes
// never interact, so a frame's TRS does not depend on where its block starts. The output is
// structure of arrays, one component's frames side by side, as the glTF writer's tracks read them.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/trs_batch.cpp"
#include "hwy/foreach_target.h"  // must precede highway.h

#include "hwy/highway.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "model/simd_sin_cos-inl.h"
#include "model/trs.hpp"
#include "posec/model/skeleton.hpp"

HWY_BEFORE_NAMESPACE();
namespace posec {
namespace HWY_NAMESPACE {
namespace {

namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using V = hn::Vec<D>;
using M = hn::Mask<D>;
constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

struct QuatV {
  V x, y, z, w;
};

// a · b, as trs.cpp's multiply.
HWY_INLINE QuatV multiply(const QuatV& a, const QuatV& b) {
  return {hn::Sub(hn::Add(hn::Add(hn::Mul(a.w, b.x), hn::Mul(a.x, b.w)), hn::Mul(a.y, b.z)), hn::Mul(a.z, b.y)),
          hn::Add(hn::Add(hn::Sub(hn::Mul(a.w, b.y), hn::Mul(a.x, b.z)), hn::Mul(a.y, b.w)), hn::Mul(a.z, b.x)),
          hn::Add(hn::Sub(hn::Add(hn::Mul(a.w, b.z), hn::Mul(a.x, b.y)), hn::Mul(a.y, b.x)), hn::Mul(a.z, b.w)),
          hn::Sub(hn::Sub(hn::Sub(hn::Mul(a.w, b.w), hn::Mul(a.x, b.x)), hn::Mul(a.y, b.y)), hn::Mul(a.z, b.z))};
}

HWY_INLINE QuatV select(M mask, const QuatV& yes, const QuatV& no) {
  return {hn::IfThenElse(mask, yes.x, no.x), hn::IfThenElse(mask, yes.y, no.y), hn::IfThenElse(mask, yes.z, no.z),
          hn::IfThenElse(mask, yes.w, no.w)};
}

using DI = hn::RebindToSigned<D>;
using VI = hn::Vec<DI>;

// Where lane i's frame starts in a batch of `valid` rows: row min(i, valid - 1).
HWY_INLINE VI row_offsets(std::size_t stride, std::size_t valid) {
  const DI di;
  const VI last = hn::Set(di, static_cast<std::int64_t>(valid - 1));
  return hn::Mul(hn::Min(hn::Iota(di, 0), last), hn::Set(di, static_cast<std::int64_t>(stride)));
}

// The joint's DoF `dof` of one batch of frames, gathered (a gather rather than scalar stores and
// a vector load, which would wait for the stores to reach the cache).
HWY_INLINE V dof_lanes(D d, const double* values, const VI& rows, std::size_t dof) {
  return hn::GatherIndex(d, values + dof, rows);
}

}  // namespace

void LocalTrsBatched(const Skeleton* skeleton, std::size_t joint_index, const double* values, std::size_t stride,
                     std::size_t count, double* out, std::size_t out_stride) {
  const D d;
  const std::size_t lanes = hn::Lanes(d);
  const Joint& joint = skeleton->joints[joint_index];
  const V zero = hn::Zero(d);
  const V one = hn::Set(d, 1.0);
  for (std::size_t first = 0; first < count; first += lanes) {
    const std::size_t valid = std::min(lanes, count - first);
    const double* const rows = values + first * stride;
    const VI offsets = row_offsets(stride, valid);
    V t[3] = {hn::Set(d, joint.offset.x), hn::Set(d, joint.offset.y), hn::Set(d, joint.offset.z)};
    QuatV q{zero, zero, zero, one};
    V s[3] = {one, one, one};
    M rotated = hn::Lt(zero, zero);  // none yet
    bool any_rotated = false;        // whether any lane is: before that, no product is needed
    for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
      const Channel& ch = skeleton->channels[joint.first_channel + c];
      auto value = [&] {
        return ch.dof >= 0 ? hn::Mul(hn::Set(d, ch.coefficient),
                                     dof_lanes(d, rows, offsets, static_cast<std::size_t>(ch.dof)))
                           : hn::Set(d, ch.constant);
      };
      switch (ch.op) {
        case ChannelOp::Translate: {
          const V v = value();
          for (int i = 0; i < 3; ++i) t[i] = hn::Add(t[i], hn::Mul(hn::Set(d, ch.axis.direction[i]), v));
          break;
        }
        case ChannelOp::Rotate: {
          V sine;
          V cosine;
          simd::sin_cos(d, hn::Mul(hn::Set(d, 0.5), value()), sine, cosine);
          const QuatV r{hn::Mul(hn::Set(d, ch.axis.direction.x), sine), hn::Mul(hn::Set(d, ch.axis.direction.y), sine),
                        hn::Mul(hn::Set(d, ch.axis.direction.z), sine), cosine};
          q = any_rotated ? select(rotated, multiply(q, r), r) : r;
          rotated = hn::Eq(zero, zero);  // every lane
          any_rotated = true;
          break;
        }
        case ChannelOp::Quaternion: {
          QuatV r;
          if (ch.dof >= 0) {
            const auto k = static_cast<std::size_t>(ch.dof);
            r = {dof_lanes(d, rows, offsets, k), dof_lanes(d, rows, offsets, k + 1),
                 dof_lanes(d, rows, offsets, k + 2), dof_lanes(d, rows, offsets, k + 3)};
          } else {
            r = {hn::Set(d, ch.constant_quat[0]), hn::Set(d, ch.constant_quat[1]), hn::Set(d, ch.constant_quat[2]),
                 hn::Set(d, ch.constant_quat[3])};
          }
          const V norm = hn::Sqrt(hn::Add(hn::Add(hn::Add(hn::Mul(r.x, r.x), hn::Mul(r.y, r.y)), hn::Mul(r.z, r.z)),
                                          hn::Mul(r.w, r.w)));
          // As local_matrix: a zero (or NaN) quaternion leaves the rotation alone.
          const M usable = hn::Gt(norm, zero);
          q = select(usable, any_rotated ? select(rotated, multiply(q, r), r) : r, q);
          rotated = hn::Or(rotated, usable);
          any_rotated = true;
          break;
        }
        case ChannelOp::Scale: {
          const auto i = static_cast<std::size_t>(ch.axis.index);
          s[i] = hn::Mul(s[i], value());
          break;
        }
        case ChannelOp::Volume: {
          const V v = value();
          const V across = hn::Div(one, hn::Sqrt(v));
          for (int i = 0; i < 3; ++i) s[i] = hn::Mul(s[i], i == ch.axis.index ? v : across);
          break;
        }
        case ChannelOp::Shear:
          break;  // not T·R·S: trs_by_construction keeps such joints away
      }
    }
    const V norm = hn::Sqrt(hn::Add(hn::Add(hn::Add(hn::Mul(q.x, q.x), hn::Mul(q.y, q.y)), hn::Mul(q.z, q.z)),
                                    hn::Mul(q.w, q.w)));
    const V inverse = hn::Div(one, norm);  // one division, not four
    const V parts[kTrsComponents] = {t[0],
                                     t[1],
                                     t[2],
                                     hn::Mul(q.x, inverse),
                                     hn::Mul(q.y, inverse),
                                     hn::Mul(q.z, inverse),
                                     hn::Mul(q.w, inverse),
                                     s[0],
                                     s[1],
                                     s[2]};
    if (valid == lanes) {
      for (std::size_t k = 0; k < kTrsComponents; ++k) hn::StoreU(parts[k], d, out + k * out_stride + first);
    } else {
      HWY_ALIGN double stored[kMaxLanes];
      for (std::size_t k = 0; k < kTrsComponents; ++k) {
        hn::Store(parts[k], d, stored);
        std::copy(stored, stored + valid, out + k * out_stride + first);
      }
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace posec
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include "model/simd_targets.hpp"

namespace posec {

namespace {
const simd::Kernel<decltype(&HWY_STATIC_DISPATCH(LocalTrsBatched))> kLocalTrsBatched =
    POSEC_SIMD_KERNEL(LocalTrsBatched);
}  // namespace

void local_trs_batch(const Skeleton& skeleton, std::size_t joint, const double* values, std::size_t stride,
                     std::size_t count, double* out, std::size_t out_stride) {
  if (count == 0) return;
  kLocalTrsBatched.choose()(&skeleton, joint, values, stride, count, out, out_stride);
}

Trs local_trs_one(const Skeleton& skeleton, std::size_t joint, std::span<const double> phi) {
  double soa[kTrsComponents];
  local_trs_batch(skeleton, joint, phi.data(), phi.size(), 1, soa, 1);
  return trs_at(soa, 1, 0);
}

}  // namespace posec

#endif  // HWY_ONCE
