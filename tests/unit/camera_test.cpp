// The picture camera against README's formulas worked out here by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "posec/model/camera.hpp"

namespace posec {
namespace {

TEST(Camera, FrontViewFitsTheBoxWithItsMargin) {
  // A box 2 wide and 2 high in a 200 × 200 picture: margin 16, scale (200 − 32) / 2 = 84, the
  // box's centre (0, 1) at the picture's centre.
  const Bounds box{{-1.0, 0.0, 0.0}, {1.0, 2.0, 0.0}};
  const Camera camera = Camera::framing(box, ViewKind::Front, WorldUp::Y, 200, 200);
  const glm::dvec3 top_right = camera.project({1.0, 2.0, 0.0});
  EXPECT_DOUBLE_EQ(top_right.x, 184.0);
  EXPECT_DOUBLE_EQ(top_right.y, 16.0);
  const glm::dvec3 centre = camera.project({0.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(centre.x, 100.0);
  EXPECT_DOUBLE_EQ(centre.y, 100.0);
  // Nearer the camera (+z, in front of the box) is less deep.
  EXPECT_LT(camera.project({0.0, 1.0, 1.0}).z, centre.z);
}

TEST(Camera, EachViewsAxes) {
  const Bounds box{{-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0}};
  // Where +x, +y and +z land from the picture's centre, per view (right: +x pixels, up: −y pixels).
  struct Case {
    ViewKind view;
    glm::dvec3 right;  // the world direction that goes right in the picture
    glm::dvec3 up;     // … and up
  };
  const Case cases[] = {{ViewKind::Front, {1, 0, 0}, {0, 1, 0}}, {ViewKind::Back, {-1, 0, 0}, {0, 1, 0}},
                        {ViewKind::Left, {0, 0, -1}, {0, 1, 0}}, {ViewKind::Right, {0, 0, 1}, {0, 1, 0}},
                        {ViewKind::Top, {1, 0, 0}, {0, 0, -1}}};
  for (const Case& c : cases) {
    const Camera camera = Camera::framing(box, c.view, WorldUp::Y, 100, 100);
    const glm::dvec3 o = camera.project({0, 0, 0});
    const glm::dvec3 r = camera.project(c.right);
    const glm::dvec3 u = camera.project(c.up);
    EXPECT_GT(r.x - o.x, 1.0) << to_string(c.view);
    EXPECT_NEAR(r.y - o.y, 0.0, 1e-9) << to_string(c.view);
    EXPECT_LT(u.y - o.y, -1.0) << to_string(c.view);
    EXPECT_NEAR(u.x - o.x, 0.0, 1e-9) << to_string(c.view);
  }
}

TEST(Camera, ZUpTurnsZIntoThePicturesUp) {
  const Bounds box{{-1.0, -1.0, 0.0}, {1.0, 1.0, 2.0}};
  const Camera camera = Camera::framing(box, ViewKind::Front, WorldUp::Z, 200, 200);
  const glm::dvec3 low = camera.project({0, 0, 0});
  const glm::dvec3 high = camera.project({0, 0, 2});
  EXPECT_NEAR(high.x, low.x, 1e-9);
  EXPECT_LT(high.y, low.y);
  // Z-up's −y is the front (Y-up's +z): nearer the camera.
  EXPECT_LT(camera.project({0, -1, 1}).z, camera.project({0, 1, 1}).z);
}

TEST(Camera, PerspectiveAsReadmeWritesIt) {
  // Eye at the box's centre − D·f, D = R / sin(φ/2 · (1 − 2 · 0.08)), f towards the centre from
  // azimuth 35°, elevation 20°; x = W/2 + F·(r·v)/(f·v), F = (side / 2) / tan(φ/2), φ = 40°.
  const Bounds box{{-1.0, 0.0, -1.0}, {1.0, 2.0, 1.0}};
  const Camera camera = Camera::framing(box, ViewKind::Perspective, WorldUp::Y, 300, 200);
  const double deg = std::numbers::pi / 180.0;
  const glm::dvec3 towards_eye(std::sin(35 * deg) * std::cos(20 * deg), std::sin(20 * deg), std::cos(35 * deg) * std::cos(20 * deg));
  const glm::dvec3 f = -towards_eye;
  const glm::dvec3 r = glm::normalize(glm::cross(f, glm::dvec3(0, 1, 0)));
  const glm::dvec3 u = glm::cross(r, f);
  const double radius = 0.5 * std::sqrt(12.0);
  const double half = 20 * deg;
  const glm::dvec3 eye = glm::dvec3(0, 1, 0) - f * (radius / std::sin(half * (1.0 - 2.0 * 0.08)));
  const double focal = 100.0 / std::tan(half);
  for (const glm::dvec3 p : {glm::dvec3(1, 2, 1), glm::dvec3(-1, 0, 0.5), glm::dvec3(0.3, 1.1, -0.7)}) {
    const glm::dvec3 v = p - eye;
    const glm::dvec3 got = camera.project(p);
    EXPECT_NEAR(got.x, 150.0 + focal * glm::dot(r, v) / glm::dot(f, v), 1e-9);
    EXPECT_NEAR(got.y, 100.0 - focal * glm::dot(u, v) / glm::dot(f, v), 1e-9);
  }
}

TEST(Camera, ViewNames) {
  for (const char* name : {"front", "back", "left", "right", "top", "persp"}) {
    ASSERT_TRUE(parse_view(name)) << name;
    EXPECT_EQ(to_string(*parse_view(name)), name);
  }
  EXPECT_FALSE(parse_view("sideways"));
}

}  // namespace
}  // namespace posec
