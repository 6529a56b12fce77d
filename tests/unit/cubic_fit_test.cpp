// CUBICSPLINE segments of the glTF writer's --optimize --cubic: the curve as glTF 2.0's appendix
// defines it, and fitted tangents that find a cubic's own derivative again.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "formats/gltf_cubic_fit.hpp"

namespace {

using posec::gltf_write::fit_tangents;
using posec::gltf_write::hermite_as_players;

// A cubic in time per component, and its derivative.
double cubic(int c, double t) { return 0.3 * c - 0.7 * t + (0.2 + 0.1 * c) * t * t - 0.4 * t * t * t; }
double slope(int c, double t) { return -0.7 + 2.0 * (0.2 + 0.1 * c) * t - 1.2 * t * t; }

TEST(CubicFit, CurveIsTheSpecsHermiteSpline) {
  // glTF 2.0, Appendix C: p(t) = (2t³ − 3t² + 1)·v_k + t_d·(t³ − 2t² + t)·b_k + (−2t³ + 3t²)·v_k+1
  // + t_d·(t³ − t²)·a_k+1, with t the fraction of the segment and t_d its length in seconds.
  const float p0[3] = {1.0F, -2.0F, 0.5F}, b0[3] = {0.25F, 3.0F, -1.0F};
  const float a1[3] = {-0.5F, 0.0F, 2.0F}, p1[3] = {2.0F, 1.0F, -0.5F};
  const double t0 = 1.5, t1 = 2.3, td = t1 - t0;
  for (const double t : {1.5, 1.7, 1.9, 2.25, 2.3}) {
    double out[3];
    hermite_as_players(p0, b0, a1, p1, 3, t0, t1, t, false, out);
    const double u = (t - t0) / td;
    for (int c = 0; c < 3; ++c) {
      const double want = (2 * u * u * u - 3 * u * u + 1) * p0[c] + td * (u * u * u - 2 * u * u + u) * b0[c] +
                          (-2 * u * u * u + 3 * u * u) * p1[c] + td * (u * u * u - u * u) * a1[c];
      EXPECT_NEAR(out[c], want, 1e-12) << t;
    }
  }
}

TEST(CubicFit, RotationsAreNormalised) {
  const float p0[4] = {0, 0, 0, 1}, p1[4] = {0, 0.6F, 0, 0.8F}, zero[4] = {0, 0, 0, 0};
  double out[4];
  hermite_as_players(p0, zero, zero, p1, 4, 0.0, 1.0, 0.5, true, out);
  EXPECT_NEAR(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3], 1.0, 1e-12);
  EXPECT_NEAR(out[1] / out[3], 0.6F / (1.0 + 0.8F), 1e-12);  // the components' blend, then normalised
}

TEST(CubicFit, FitFindsACubicsOwnTangents) {
  // Frames of a cubic at 30 fps: the least-squares tangents are its derivative at the keys (float
  // times and values aside), and the curve then passes through every frame between.
  std::vector<float> times, values;
  for (int f = 0; f <= 12; ++f) {
    times.push_back(static_cast<float>(f / 30.0));
    for (int c = 0; c < 3; ++c) values.push_back(static_cast<float>(cubic(c, times.back())));
  }
  float leaving[3], arriving[3];
  fit_tangents(values.data(), 3, times, 2, 11, leaving, arriving);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(leaving[c], slope(c, times[2]), 2e-3) << c;
    EXPECT_NEAR(arriving[c], slope(c, times[11]), 2e-3) << c;
  }
  for (std::size_t f = 2; f <= 11; ++f) {
    double out[3];
    hermite_as_players(&values[6], leaving, arriving, &values[33], 3, times[2], times[11], times[f], false, out);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c], values[3 * f + c], 2e-6) << f;
  }
}

TEST(CubicFit, FewFramesBetweenKeepTheChord) {
  // With one frame between the keys (at the middle, where tangents hardly move the curve) or none,
  // the tangents are the chord's: a straight line from key to key.
  const std::vector<float> times = {0.0F, 0.5F, 1.0F};
  const std::vector<float> values = {0.0F, 3.0F, 1.0F};
  float leaving = 0, arriving = 0;
  fit_tangents(values.data(), 1, times, 0, 2, &leaving, &arriving);
  EXPECT_FLOAT_EQ(leaving, 1.0F);
  EXPECT_FLOAT_EQ(arriving, 1.0F);
  fit_tangents(values.data(), 1, times, 0, 1, &leaving, &arriving);
  EXPECT_FLOAT_EQ(leaving, 6.0F);
  EXPECT_FLOAT_EQ(arriving, 6.0F);
}

}  // namespace
