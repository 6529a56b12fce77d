// Linear blend skinning against a two-bone cylinder skinned by hand: weights and inverse bind
// matrices written here, the posed vertices computed here from Σ w·W·IBM·v with glm, for the SIMD
// kernel and the scalar reference alike.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "posec/model/skin.hpp"

namespace posec {
namespace {

Affine affine_of(const glm::dmat4& m) {
  Affine a;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) a(r, c) = m[c][r];
  }
  return a;
}

// A cylinder along +y from 0 to 2, radius 0.2: rings of 8 at y = 0, 0.25, …, 2. Bone 0 from the
// origin, bone 1 from (0, 1, 0); a vertex below y = 0.5 follows bone 0 alone, above 1.5 bone 1
// alone, and blends linearly between.
struct Cylinder {
  std::vector<float> positions;
  std::vector<std::uint32_t> joints;
  std::vector<float> weights;
};

Cylinder cylinder(std::size_t influences) {
  Cylinder c;
  for (int ring = 0; ring <= 8; ++ring) {
    const double y = 0.25 * ring;
    const double w1 = std::clamp(y - 0.5, 0.0, 1.0);
    for (int k = 0; k < 8; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 8.0;
      c.positions.insert(c.positions.end(), {static_cast<float>(0.2 * std::cos(a)), static_cast<float>(y),
                                             static_cast<float>(0.2 * std::sin(a))});
      // Bone 1 first here, so that the order of influences is not assumed; unused ones weigh 0.
      c.joints.push_back(1);
      c.weights.push_back(static_cast<float>(w1));
      c.joints.push_back(0);
      c.weights.push_back(static_cast<float>(1.0 - w1));
      for (std::size_t extra = 2; extra < influences; ++extra) {
        c.joints.push_back(0);
        c.weights.push_back(0.0f);
      }
    }
  }
  return c;
}

class Skinning : public ::testing::TestWithParam<std::size_t> {};

TEST_P(Skinning, TwoBoneCylinderByHand) {
  const std::size_t influences = GetParam();
  const Cylinder mesh = cylinder(influences);
  // The pose: bone 0 turned 30° about z at the origin, bone 1 a further 60° at its joint.
  const glm::dmat4 identity(1.0);
  const glm::dmat4 w0 = glm::rotate(identity, std::numbers::pi / 6, glm::dvec3(0, 0, 1));
  const glm::dmat4 w1 = w0 * glm::translate(identity, glm::dvec3(0, 1, 0)) * glm::rotate(identity, std::numbers::pi / 3, glm::dvec3(0, 0, 1));
  // Bound straight up: the inverse bind matrices undo the bones' bind-pose frames.
  const glm::dmat4 ibm0 = identity;
  const glm::dmat4 ibm1 = glm::translate(identity, glm::dvec3(0, -1, 0));
  const std::vector<Affine> world = {affine_of(w0), affine_of(w1)};
  const std::vector<std::uint32_t> skin_joints = {0, 1};
  const std::vector<Affine> inverse_bind = {affine_of(ibm0), affine_of(ibm1)};
  std::vector<SkinMatrix> matrices(2);
  skin_matrices(world, skin_joints, inverse_bind, matrices);
  const SkinnedVertices vertices{mesh.positions, mesh.joints, mesh.weights, influences};
  std::vector<float> simd(mesh.positions.size());
  std::vector<float> scalar(mesh.positions.size());
  skin_vertices(matrices, vertices, simd);
  skin_vertices_scalar(matrices, vertices, scalar);
  for (std::size_t v = 0; v < vertices.vertex_count(); ++v) {
    const glm::dvec4 rest(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2], 1.0);
    const double b = mesh.weights[influences * v];  // bone 1's weight, as written above
    const glm::dvec4 expected = b * (w1 * ibm1 * rest) + (1.0 - b) * (w0 * ibm0 * rest);
    for (int r = 0; r < 3; ++r) {
      EXPECT_NEAR(simd[3 * v + static_cast<std::size_t>(r)], expected[r], 2e-6) << v << " " << r;
      EXPECT_NEAR(scalar[3 * v + static_cast<std::size_t>(r)], expected[r], 2e-6) << v << " " << r;
    }
  }
  // The top ring follows bone 1 alone: its centre is bone 1's origin plus 1 along its turned axis.
  const glm::dvec4 top = w1 * glm::dvec4(0, 1, 0, 1);
  double cx = 0.0;
  for (std::size_t v = vertices.vertex_count() - 8; v < vertices.vertex_count(); ++v) cx += simd[3 * v] / 8.0;
  EXPECT_NEAR(cx, top.x, 2e-6);
}

INSTANTIATE_TEST_SUITE_P(Influences, Skinning, ::testing::Values(std::size_t{2}, std::size_t{4}, std::size_t{5}));

TEST(Skinning, RefusesWhatDoesNotAgree) {
  const Cylinder mesh = cylinder(4);
  std::vector<SkinMatrix> one(1);
  std::vector<float> out(mesh.positions.size());
  const SkinnedVertices vertices{mesh.positions, mesh.joints, mesh.weights, 4};
  EXPECT_THROW(skin_vertices(one, vertices, out), std::invalid_argument);  // joint 1 of 1 matrix
  std::vector<SkinMatrix> two(2);
  std::vector<float> short_out(3);
  EXPECT_THROW(skin_vertices(two, vertices, short_out), std::invalid_argument);
  const std::vector<Affine> world(1);
  std::vector<SkinMatrix> m(1);
  EXPECT_THROW(skin_matrices(world, std::vector<std::uint32_t>{3}, std::vector<Affine>(1), m), std::invalid_argument);
}

}  // namespace
}  // namespace posec
