// Euler decomposition for the six Tait–Bryan orders in one formula: with R = Ri·Rj·Rk and
// s = +1 for a cyclic order (xyz, yzx, zxy), −1 otherwise, sin θj = s·R[i][k].
#include "model/euler.hpp"

#include <cmath>
#include <numbers>

namespace posec {

std::array<double, 3> euler_from_matrix(const Affine& m, std::string_view order) {
  const int i = order[0] - 'x';
  const int j = order[1] - 'x';
  const int k = order[2] - 'x';
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  auto r = [&](int row, int column) { return m(row, column); };
  const double sin_b = s * r(i, k);
  const double cos_b = std::hypot(r(i, i), r(i, j));
  const double b = std::atan2(sin_b, cos_b);
  if (cos_b > 1e-12) {
    return {std::atan2(-s * r(j, k), r(k, k)), b, std::atan2(-s * r(i, j), r(i, i))};
  }
  // Gimbal lock: only θ0 ± θ2 is defined; put it all in θ0.
  return {std::atan2(s * r(k, j), r(j, j)), b, 0.0};
}

double nearest_turn(double angle, double previous) {
  const double turn = 2.0 * std::numbers::pi;
  return angle + turn * std::round((previous - angle) / turn);
}

double rotation_defect(const Affine& m) {
  double worst = 0.0;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      double dot = 0.0;
      for (int r = 0; r < 3; ++r) dot += m(r, a) * m(r, b);
      worst = std::max(worst, std::abs(dot - (a == b ? 1.0 : 0.0)));
    }
  }
  const double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                     m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                     m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
  return worst + std::abs(det - 1.0);
}

}  // namespace posec
