// The product of two affine matrices, inline for the loops that compose many (forward kinematics'
// reference, the glTF reduction's playback), where a call per product was a fifth of the time.
#pragma once

#include "posec/model/fk.hpp"

namespace posec {

// r = a · b, the bottom rows (0 0 0 1) implied. r must not be a or b.
inline void multiply_affine(const Affine& a, const Affine& b, Affine& r) {
  for (int row = 0; row < 3; ++row) {
    const double a0 = a.m[row * 4 + 0];
    const double a1 = a.m[row * 4 + 1];
    const double a2 = a.m[row * 4 + 2];
    for (int c = 0; c < 4; ++c) {
      r.m[row * 4 + c] = a0 * b.m[c] + a1 * b.m[4 + c] + a2 * b.m[8 + c];
    }
    r.m[row * 4 + 3] += a.m[row * 4 + 3];
  }
}

}  // namespace posec
