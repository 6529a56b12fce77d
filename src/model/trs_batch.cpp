// local_trs for a block of frames at once: one SIMD lane per frame, compiled per instruction set by
// Highway's foreach_target and chosen at run time, like the FK kernel (fk_batch.cpp). The steps
// are local_trs's (trs.cpp), lane by lane, the same TRS ops of channel_ops-inl.h on vectors: the
// offset plus the translations, the product of the rotations' unit quaternions from half-angle
// sines and cosines, the scales; then the rotation normalised. Only the sines and cosines differ from the scalar path (Highway's, within 3 ulp), as
// do fused multiply-adds where the target has them and the normalisation by one reciprocal. Lanes
// never interact, so a frame's TRS does not depend on where its block starts. The output is
// structure of arrays, one component's frames side by side, as the glTF writer's tracks read them.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "model/trs_batch.cpp"
#include "hwy/foreach_target.h"  // must precede highway.h

#include "hwy/highway.h"
#include "model/channel_ops-inl.h"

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
namespace ops = channel_ops;
using Lanes = ops::VectorNumber<D>;
constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

using DI = hn::RebindToSigned<D>;
using VI = hn::Vec<DI>;

// Where lane i's frame starts in a batch of `valid` rows: row min(i, valid - 1).
HWY_INLINE VI row_offsets(std::size_t stride, std::size_t valid) {
  const DI di;
  const VI last = hn::Set(di, static_cast<std::int64_t>(valid - 1));
  return hn::Mul(hn::Min(hn::Iota(di, 0), last), hn::Set(di, static_cast<std::int64_t>(stride)));
}

// Φ of one batch of frames as the channel ops read it: DoF k of every lane, gathered from the
// rows (a gather rather than scalar stores and a vector load, which would wait for the stores to
// reach the cache).
struct GatheredPhi {
  const double* rows;
  VI offsets;
  [[nodiscard]] HWY_INLINE V dof(std::int32_t k) const {
    return hn::GatherIndex(D(), rows + static_cast<std::size_t>(k), offsets);
  }
};

}  // namespace

void LocalTrsBatched(const Skeleton* skeleton, std::size_t joint_index, const double* values, std::size_t stride,
                     std::size_t count, double* out, std::size_t out_stride) {
  const D d;
  const std::size_t lanes = hn::Lanes(d);
  const Joint& joint = skeleton->joints()[joint_index];
  const V one = hn::Set(d, 1.0);
  for (std::size_t first = 0; first < count; first += lanes) {
    const std::size_t valid = std::min(lanes, count - first);
    const double* const rows = values + first * stride;
    const VI offsets = row_offsets(stride, valid);
    ops::TrsAccumulator<Lanes> acc(joint.offset);
    const GatheredPhi phi{rows, offsets};
    for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
      ops::accumulate_trs<Lanes>(acc, skeleton->channels()[joint.first_channel + c], phi);
    }
    const ops::QuatOf<V>& q = acc.q;
    const V norm = hn::Sqrt(hn::Add(hn::Add(hn::Add(hn::Mul(q.x, q.x), hn::Mul(q.y, q.y)), hn::Mul(q.z, q.z)),
                                    hn::Mul(q.w, q.w)));
    const V inverse = hn::Div(one, norm);  // one division, not four
    const V parts[kTrsComponents] = {acc.t[0],
                                     acc.t[1],
                                     acc.t[2],
                                     hn::Mul(q.x, inverse),
                                     hn::Mul(q.y, inverse),
                                     hn::Mul(q.z, inverse),
                                     hn::Mul(q.w, inverse),
                                     acc.s[0],
                                     acc.s[1],
                                     acc.s[2]};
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
