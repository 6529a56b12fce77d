// One vertex of linear blend skinning, one scalar sum at a time: the reference, and the kernel on
// a target with one lane.
#pragma once

#include <cstddef>
#include <cstdint>

#include "posec/model/skin.hpp"

namespace posec::detail {

inline void skin_vertex_scalar(const SkinMatrix* matrices, const float* position, const std::uint32_t* joints,
                               const float* weights, std::size_t influences, float* out) {
  float sum[3] = {0.0f, 0.0f, 0.0f};
  for (std::size_t k = 0; k < influences; ++k) {
    const SkinMatrix& m = matrices[joints[k]];
    for (int r = 0; r < 3; ++r) {
      sum[r] += weights[k] * (m.column[0][r] * position[0] + m.column[1][r] * position[1] + m.column[2][r] * position[2] +
                              m.column[3][r]);
    }
  }
  for (int r = 0; r < 3; ++r) out[r] = sum[r];
}

}  // namespace posec::detail
