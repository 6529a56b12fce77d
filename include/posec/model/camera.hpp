// A camera that frames a clip for a picture: a view (front, back, left, right, top, or a
// three-quarter perspective), the world's up axis, and a picture size; every frame of a picture
// shares it, so that one scale holds across them. The formulas are README's ("Pictures").
#pragma once

#include <optional>
#include <string_view>

#include <glm/vec3.hpp>

namespace posec {

enum class ViewKind { Front, Back, Left, Right, Top, Perspective };
[[nodiscard]] std::optional<ViewKind> parse_view(std::string_view text);  // "front", …, "persp"
[[nodiscard]] std::string_view to_string(ViewKind view);

enum class WorldUp { Y, Z };

// An axis-aligned box of world points.
struct Bounds {
  glm::dvec3 low{0.0};
  glm::dvec3 high{0.0};
  [[nodiscard]] static Bounds of_point(const glm::dvec3& p) { return {p, p}; }
  void add(const glm::dvec3& p);
};

class Camera {
 public:
  // The camera of `view` that fits `bounds` into width × height pixels with a margin of 8 % of the
  // smaller side.
  static Camera framing(const Bounds& bounds, ViewKind view, WorldUp up, double width, double height);

  // A world point's pixel (x right, y down, from the picture's top left corner) and its depth
  // along the view (larger is farther).
  [[nodiscard]] glm::dvec3 project(const glm::dvec3& world) const;
  // The world's up direction, in world coordinates.
  [[nodiscard]] glm::dvec3 world_up() const;
  // Whether depth grows along rays from an eye (then 1 / depth, not depth, is affine across the
  // picture).
  [[nodiscard]] bool perspective() const { return perspective_; }

 private:
  glm::dvec3 to_y_up(const glm::dvec3& world) const;
  WorldUp up_ = WorldUp::Y;
  bool perspective_ = false;
  glm::dvec3 right_{1.0, 0.0, 0.0}, upward_{0.0, 1.0, 0.0}, forward_{0.0, 0.0, -1.0};
  double width_ = 1.0, height_ = 1.0;
  double scale_ = 1.0;           // orthographic: pixels per unit; perspective: the focal length in pixels
  glm::dvec3 centre_{0.0};       // orthographic: the point at the picture's centre; perspective: the eye
};

}  // namespace posec
