// A skinned mesh drawn on a cairo context, posed for one frame by linear blend skinning
// (skin_vertices), flat-shaded with one light. Hidden surfaces: on an image surface (PNG) a depth
// buffer per pixel, the cell's pixels then painted as one image; on SVG and PDF the triangles
// filled far to near.
#pragma once

#include <cairo.h>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "posec/model/camera.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/skin_mesh.hpp"

namespace posec {

class MeshPainter {
 public:
  // Throws InputError when a skin joint is not a joint of the skeleton.
  MeshPainter(const Skeleton& skeleton, std::shared_ptr<const SkinnedMesh> mesh);

  // The mesh posed by `world` (one frame's world matrices) in the width × height cell whose top
  // left the context's origin is, with opacity alpha.
  void draw(cairo_t* cr, const Camera& camera, std::span<const Affine> world, double width, double height,
            double alpha) const;
  // The posed vertices of one frame added to `bounds`.
  void add_to_bounds(std::span<const Affine> world, Bounds& bounds) const;

 private:
  struct Shaded {
    float depth;  // the triangle's mean depth (sorting) 
    std::uint32_t triangle;
    std::uint32_t argb;  // opaque, as cairo's ARGB32 pixels
  };
  void skin(std::span<const Affine> world) const;
  void pose(const Camera& camera, std::span<const Affine> world) const;
  void fill_vector(cairo_t* cr, double alpha) const;
  void fill_raster(cairo_t* cr, const Camera& camera, double width, double height, double alpha) const;

  std::shared_ptr<const SkinnedMesh> mesh_;
  std::vector<std::uint32_t> skin_joints_;
  std::vector<std::uint8_t> side_;  // per triangle: 0 centre, 1 left, 2 right (its first joint's side)
  std::vector<std::uint32_t> drawn_;  // the vertices some triangle uses: those the framing takes
  // Per frame, reused.
  mutable std::vector<SkinMatrix> matrices_;
  mutable std::vector<float> posed_;
  mutable std::vector<glm::dvec3> pixel_;
  mutable std::vector<Shaded> shaded_;
};

}  // namespace posec
