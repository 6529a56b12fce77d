// Drawing a skeleton's frames on a cairo context (picture_writer.cpp makes the surface): the
// ground grid, the axis triad, the mesh (picture_mesh.hpp), bones, joints, the root, labels and
// trails.
#pragma once

#include <cairo.h>

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "formats/picture_mesh.hpp"
#include "posec/formats/picture.hpp"
#include "posec/model/camera.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"

namespace posec {

// Which side of the body a joint is on, from its name: Left/Right anywhere (any case), a prefix
// L_/R_, a suffix .L/.R or _L/_R (any case), or CMU's and similar single letters before a
// capital (LHipJoint, rFoot).
enum class Side { Centre, Left, Right };
[[nodiscard]] Side side_of(const std::string& joint_name);

// A clip's world matrices, frame-major, and what the drawing needs of its skeleton.
struct PictureClip {
  const Skeleton* skeleton = nullptr;
  std::span<const Affine> world;  // frames × joints
  std::size_t frames = 0;
  double seconds_per_frame = 0.0;
  [[nodiscard]] const Affine& at(std::size_t frame, std::size_t joint) const {
    return world[frame * skeleton->joint_count() + joint];
  }
};

// Every joint of every frame, and the mesh's vertices in every frame when there is one.
[[nodiscard]] Bounds clip_bounds(const PictureClip& clip, const MeshPainter* mesh = nullptr);

// The picture of `options` in a width × height box at (x, y) of the context: one frame, an
// overlay, or (the caller lays out cells) one cell of a sheet with its label.
class SkeletonPainter {
 public:
  SkeletonPainter(cairo_t* cr, const PictureClip& clip, const PictureOptions& options);
  // The ground, the triad and the trails, then the frames, faintest first, in the box.
  void draw(double x, double y, double width, double height, std::span<const std::size_t> frames,
            const std::string& caption) const;

 private:
  void draw_ground(const Camera& camera, const Bounds& bounds) const;
  void draw_triad(const Camera& camera, double height) const;
  void draw_trails(const Camera& camera) const;
  void draw_frame(const Camera& camera, std::size_t frame, double alpha) const;

  cairo_t* cr_;
  const PictureClip& clip_;
  const PictureOptions& options_;
  Bounds bounds_;
  std::vector<Side> sides_;
  std::vector<std::uint8_t> tip_;  // per joint: a leaf without DoFs (an End Site), drawn smaller
  std::vector<std::uint32_t> trails_;
  std::optional<MeshPainter> mesh_;  // drawn under each frame's skeleton
};

}  // namespace posec
