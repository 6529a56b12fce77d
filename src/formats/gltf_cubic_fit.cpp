// CUBICSPLINE segments (gltf_cubic_fit.hpp).
#include "formats/gltf_cubic_fit.hpp"

#include <cmath>

namespace posec::gltf_write {

namespace {

// The Hermite basis at u ∈ [0, 1], in three.js's terms: s0·p0 + s1·m0 + s2·p1 + s3·m1.
struct Basis {
  double s0, s1, s2, s3;
  explicit Basis(double u) {
    const double uu = u * u, uuu = uu * u;
    s2 = -2.0 * uuu + 3.0 * uu;
    s3 = uuu - uu;
    s0 = 1.0 - s2;
    s1 = s3 - uu + u;
  }
};

}  // namespace

void hermite_as_players(const float* p0, const float* leaving, const float* arriving, const float* p1, int width,
                        double t0, double t1, double t, bool rotation, double* out) {
  const double td = t1 - t0;
  const Basis h(td > 0.0 ? (t - t0) / td : 0.0);
  for (int i = 0; i < width; ++i) {
    const double m0 = leaving[i] * td, m1 = arriving[i] * td;
    out[i] = h.s0 * p0[i] + h.s1 * m0 + h.s2 * p1[i] + h.s3 * m1;
  }
  if (!rotation) return;
  const double length = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
  if (length == 0.0) {
    out[0] = out[1] = out[2] = 0.0;
    out[3] = 1.0;
    return;
  }
  const double f = 1.0 / length;
  for (int i = 0; i < 4; ++i) out[i] *= f;
}

void fit_tangents(const float* values, int width, const std::vector<float>& times, std::size_t a, std::size_t b,
                  float* leaving, float* arriving) {
  const auto w = static_cast<std::size_t>(width);
  const float* p0 = values + a * w;
  const float* p1 = values + b * w;
  const double t0 = times[a], td = static_cast<double>(times[b]) - t0;
  // Normal equations of min Σ |s1·m0 + s3·m1 − (y − s0·p0 − s2·p1)|² over the frames between.
  double a11 = 0.0, a12 = 0.0, a22 = 0.0;
  double r1[4] = {0, 0, 0, 0}, r2[4] = {0, 0, 0, 0};
  for (std::size_t f = a + 1; f < b; ++f) {
    const Basis h((times[f] - t0) / td);
    a11 += h.s1 * h.s1, a12 += h.s1 * h.s3, a22 += h.s3 * h.s3;
    for (std::size_t i = 0; i < w; ++i) {
      const double r = values[f * w + i] - h.s0 * p0[i] - h.s2 * p1[i];
      r1[i] += h.s1 * r, r2[i] += h.s3 * r;
    }
  }
  // Two unknowns where two or more frames between tell them apart well; else the chord. One frame
  // between sits at the middle, where the tangents hardly move the curve: a fit there gives
  // tangents so large that a player sampling a hair off the key times (float32 key times, double
  // clock) lands far from the keys.
  const double det = a11 * a22 - a12 * a12;
  for (std::size_t i = 0; i < w; ++i) {
    double m0 = static_cast<double>(p1[i]) - p0[i], m1 = m0;
    if (b - a >= 3 && det > 1e-3 * a11 * a22) {
      m0 = (a22 * r1[i] - a12 * r2[i]) / det;
      m1 = (a11 * r2[i] - a12 * r1[i]) / det;
    }
    leaving[i] = static_cast<float>(m0 / td);
    arriving[i] = static_cast<float>(m1 / td);
  }
}

}  // namespace posec::gltf_write
