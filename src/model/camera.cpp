// The picture camera (camera.hpp), as README's "Pictures" writes its formulas.
#include "posec/model/camera.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

namespace posec {

namespace {

constexpr double kMargin = 0.08;              // of the picture's smaller side, on every side
constexpr double kFieldOfView = 40.0;         // degrees, across the smaller side (perspective)
constexpr double kAzimuth = 35.0;             // degrees from +z towards +x (perspective)
constexpr double kElevation = 20.0;           // degrees above the ground (perspective)

struct ViewName {
  ViewKind view;
  std::string_view name;
};
constexpr std::array<ViewName, 6> kViews = {{{ViewKind::Front, "front"}, {ViewKind::Back, "back"}, {ViewKind::Left, "left"},
                                             {ViewKind::Right, "right"}, {ViewKind::Top, "top"}, {ViewKind::Perspective, "persp"}}};

}  // namespace

std::optional<ViewKind> parse_view(std::string_view text) {
  for (const ViewName& v : kViews) {
    if (v.name == text) return v.view;
  }
  return std::nullopt;
}

std::string_view to_string(ViewKind view) {
  for (const ViewName& v : kViews) {
    if (v.view == view) return v.name;
  }
  return "?";
}

void Bounds::add(const glm::dvec3& p) {
  low = glm::min(low, p);
  high = glm::max(high, p);
}

glm::dvec3 Camera::to_y_up(const glm::dvec3& p) const {
  return up_ == WorldUp::Y ? p : glm::dvec3(p.x, p.z, -p.y);
}

glm::dvec3 Camera::world_up() const { return up_ == WorldUp::Y ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(0.0, 0.0, 1.0); }

Camera Camera::framing(const Bounds& bounds, ViewKind view, WorldUp up, double width, double height) {
  Camera c;
  c.up_ = up;
  c.width_ = width;
  c.height_ = height;
  switch (view) {
    case ViewKind::Front: c.right_ = {1, 0, 0}, c.upward_ = {0, 1, 0}, c.forward_ = {0, 0, -1}; break;
    case ViewKind::Back: c.right_ = {-1, 0, 0}, c.upward_ = {0, 1, 0}, c.forward_ = {0, 0, 1}; break;
    case ViewKind::Left: c.right_ = {0, 0, -1}, c.upward_ = {0, 1, 0}, c.forward_ = {-1, 0, 0}; break;
    case ViewKind::Right: c.right_ = {0, 0, 1}, c.upward_ = {0, 1, 0}, c.forward_ = {1, 0, 0}; break;
    case ViewKind::Top: c.right_ = {1, 0, 0}, c.upward_ = {0, 0, -1}, c.forward_ = {0, -1, 0}; break;
    case ViewKind::Perspective: {
      const double a = kAzimuth * std::numbers::pi / 180.0;
      const double e = kElevation * std::numbers::pi / 180.0;
      const glm::dvec3 towards_eye(std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e));
      c.forward_ = -towards_eye;
      c.right_ = glm::normalize(glm::cross(c.forward_, glm::dvec3(0, 1, 0)));
      c.upward_ = glm::cross(c.right_, c.forward_);
      c.perspective_ = true;
      break;
    }
  }
  const glm::dvec3 low = c.to_y_up(bounds.low);
  const glm::dvec3 high = c.to_y_up(bounds.high);
  const glm::dvec3 middle = 0.5 * (low + high);
  const double side = std::min(width, height);
  const double margin = kMargin * side;
  if (c.perspective_) {
    // The bounding sphere fits the field of view across the smaller side, less the margins.
    const double radius = std::max(0.5 * glm::length(glm::max(high, low) - glm::min(high, low)), 1e-9);
    const double half = 0.5 * kFieldOfView * std::numbers::pi / 180.0;
    const double usable = (side - 2.0 * margin) / side;
    c.centre_ = middle - c.forward_ * (radius / std::sin(half * usable));
    c.scale_ = 0.5 * side / std::tan(half);
    return c;
  }
  // The box's eight corners seen along the view: their extent fits the picture less the margins.
  double a_low = INFINITY, a_high = -INFINITY, b_low = INFINITY, b_high = -INFINITY;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::dvec3 q((corner & 1) != 0 ? high.x : low.x, (corner & 2) != 0 ? high.y : low.y, (corner & 4) != 0 ? high.z : low.z);
    a_low = std::min(a_low, glm::dot(c.right_, q));
    a_high = std::max(a_high, glm::dot(c.right_, q));
    b_low = std::min(b_low, glm::dot(c.upward_, q));
    b_high = std::max(b_high, glm::dot(c.upward_, q));
  }
  const double a_extent = a_high - a_low;
  const double b_extent = b_high - b_low;
  const double sx = a_extent > 0.0 ? (width - 2.0 * margin) / a_extent : INFINITY;
  const double sy = b_extent > 0.0 ? (height - 2.0 * margin) / b_extent : INFINITY;
  c.scale_ = std::isfinite(std::min(sx, sy)) ? std::min(sx, sy) : 1.0;
  c.centre_ = glm::dvec3(0.5 * (a_low + a_high), 0.5 * (b_low + b_high), 0.0);
  return c;
}

glm::dvec3 Camera::project(const glm::dvec3& world) const {
  const glm::dvec3 q = to_y_up(world);
  if (perspective_) {
    const glm::dvec3 v = q - centre_;
    const double depth = glm::dot(forward_, v);
    const double z = std::max(depth, 1e-12);
    return {0.5 * width_ + scale_ * glm::dot(right_, v) / z, 0.5 * height_ - scale_ * glm::dot(upward_, v) / z, depth};
  }
  return {0.5 * width_ + scale_ * (glm::dot(right_, q) - centre_.x), 0.5 * height_ - scale_ * (glm::dot(upward_, q) - centre_.y),
          glm::dot(forward_, q)};
}

}  // namespace posec
