// The skinned mesh drawn (picture_mesh.hpp).
#include "formats/picture_mesh.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "formats/picture_drawing.hpp"
#include "posec/base/error.hpp"

namespace posec {

namespace {

// Clay, a little bluer on the left and redder on the right, as the bones are.
constexpr float kBase[3][3] = {{0.80f, 0.78f, 0.74f}, {0.64f, 0.74f, 0.88f}, {0.90f, 0.69f, 0.66f}};
constexpr double kAmbient = 0.35;
constexpr double kEdgeOn = 1e-9;  // square pixels (twice a triangle's area) below which it is seen edge-on

// Twice the signed area of a triangle of pixels.
double screen_area(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

std::uint32_t argb(const float rgb[3], double light) {
  std::uint32_t out = 0xff000000u;
  for (int c = 0; c < 3; ++c) {
    const double v = std::clamp(static_cast<double>(rgb[c]) * light, 0.0, 1.0);
    out |= static_cast<std::uint32_t>(std::lround(v * 255.0)) << (16 - 8 * c);
  }
  return out;
}

// The one light: from above, in front and to the left of the figure, whichever way the world's up.
glm::dvec3 light_direction(const Camera& camera) {
  const glm::dvec3 y_up = glm::normalize(glm::dvec3(-0.4, 0.8, 0.45));
  return camera.world_up().y != 0.0 ? y_up : glm::dvec3(y_up.x, -y_up.z, y_up.y);
}

}  // namespace

MeshPainter::MeshPainter(const Skeleton& skeleton, std::shared_ptr<const SkinnedMesh> mesh)
    : mesh_(std::move(mesh)), skin_joints_(skin_joint_indices(skeleton, *mesh_)) {
  std::vector<std::uint8_t> joint_side;
  for (const std::string& name : mesh_->joint_names) {
    const Side side = side_of(name);
    joint_side.push_back(side == Side::Left ? 1 : side == Side::Right ? 2 : 0);
  }
  const SkinnedMesh& m = *mesh_;
  for (std::size_t t = 0; 3 * t + 2 < m.triangles.size(); ++t) {
    // The triangle's first vertex's heaviest influence.
    const std::size_t v = m.triangles[3 * t];
    std::size_t best = 0;
    for (std::size_t i = 1; i < m.influences; ++i) {
      if (m.weights[v * m.influences + i] > m.weights[v * m.influences + best]) best = i;
    }
    side_.push_back(joint_side[m.joints[v * m.influences + best]]);
  }
  std::vector<std::uint8_t> used(m.vertex_count(), 0);
  for (const std::uint32_t v : m.triangles) used[v] = 1;
  for (std::size_t v = 0; v < used.size(); ++v) {
    if (used[v] != 0) drawn_.push_back(static_cast<std::uint32_t>(v));
  }
  matrices_.resize(m.joint_names.size());
  posed_.resize(m.positions.size());
  pixel_.resize(m.vertex_count());
}

void MeshPainter::draw(cairo_t* cr, const Camera& camera, std::span<const Affine> world, double width, double height,
                       double alpha) const {
  if (mesh_->triangles.empty()) return;
  pose(camera, world);
  const bool raster = cairo_surface_get_type(cairo_get_target(cr)) == CAIRO_SURFACE_TYPE_IMAGE;
  // No cairo groups: cairo 1.16's SVG surface leaks their snapshots.
  cairo_save(cr);
  if (raster) {
    fill_raster(cr, camera, width, height, alpha);
  } else {
    fill_vector(cr, alpha);
  }
  cairo_restore(cr);
}

void MeshPainter::skin(std::span<const Affine> world) const {
  skin_matrices(world, skin_joints_, mesh_->inverse_bind, matrices_);
  skin_vertices(matrices_, mesh_->vertices(), posed_);
}

void MeshPainter::add_to_bounds(std::span<const Affine> world, Bounds& bounds) const {
  skin(world);
  for (const std::uint32_t v : drawn_) bounds.add({posed_[3 * v], posed_[3 * v + 1], posed_[3 * v + 2]});
}

// The vertices skinned and projected; each triangle's shade and mean depth.
void MeshPainter::pose(const Camera& camera, std::span<const Affine> world) const {
  const SkinnedMesh& m = *mesh_;
  skin(world);
  const auto point = [&](std::size_t v) {
    return glm::dvec3(posed_[3 * v], posed_[3 * v + 1], posed_[3 * v + 2]);
  };
  for (std::size_t v = 0; v < pixel_.size(); ++v) pixel_[v] = camera.project(point(v));
  const glm::dvec3 light = light_direction(camera);
  shaded_.clear();
  for (std::size_t t = 0; t < side_.size(); ++t) {
    const std::uint32_t* i = &m.triangles[3 * t];
    const glm::dvec3 a = point(i[0]);
    const glm::dvec3 normal = glm::cross(point(i[1]) - a, point(i[2]) - a);
    const double length = glm::length(normal);
    // Lit on either side: a mesh may be open, or wound either way.
    const double lambert = length > 0.0 ? std::abs(glm::dot(normal, light)) / length : 0.0;
    const float depth = static_cast<float>((pixel_[i[0]].z + pixel_[i[1]].z + pixel_[i[2]].z) / 3.0);
    shaded_.push_back({depth, static_cast<std::uint32_t>(t), argb(kBase[side_[t]], kAmbient + (1.0 - kAmbient) * lambert)});
  }
}

// Far to near, each triangle filled and its edge stroked in its own colour, which closes the
// hairline seams antialiasing leaves between neighbours. Triangles seen edge-on are left out. A
// faded mesh is filled translucent, unstroked (a stroke over a translucent fill would draw the
// edges darker).
void MeshPainter::fill_vector(cairo_t* cr, double alpha) const {
  std::vector<Shaded> order = shaded_;
  std::stable_sort(order.begin(), order.end(), [](const Shaded& x, const Shaded& y) { return x.depth > y.depth; });
  cairo_set_line_width(cr, 0.5);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const Shaded& s : order) {
    const std::uint32_t* i = &mesh_->triangles[3 * s.triangle];
    if (!(std::abs(screen_area(pixel_[i[0]], pixel_[i[1]], pixel_[i[2]])) > kEdgeOn)) continue;
    cairo_set_source_rgba(cr, ((s.argb >> 16) & 0xff) / 255.0, ((s.argb >> 8) & 0xff) / 255.0, (s.argb & 0xff) / 255.0, alpha);
    cairo_move_to(cr, pixel_[i[0]].x, pixel_[i[0]].y);
    cairo_line_to(cr, pixel_[i[1]].x, pixel_[i[1]].y);
    cairo_line_to(cr, pixel_[i[2]].x, pixel_[i[2]].y);
    cairo_close_path(cr);
    if (alpha < 1.0) {
      cairo_fill(cr);
    } else {
      cairo_fill_preserve(cr);
      cairo_stroke(cr);
    }
  }
}

// A depth buffer over the cell's pixels: each pixel centre inside a triangle takes the triangle's
// colour where it is nearer than what the pixel holds. Nearness is affine across the picture: 1 /
// depth in perspective, −depth in the orthographic views.
void MeshPainter::fill_raster(cairo_t* cr, const Camera& camera, double width, double height, double alpha) const {
  const int w = static_cast<int>(std::ceil(width));
  const int h = static_cast<int>(std::ceil(height));
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  if (cairo_surface_status(image) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(image);
    throw InputError(in_options("cannot make a " + std::to_string(w) + "x" + std::to_string(h) + " image for the mesh"));
  }
  cairo_surface_flush(image);
  auto* pixels = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  std::vector<float> nearest(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -INFINITY);
  const bool perspective = camera.perspective();
  for (const Shaded& s : shaded_) {
    const std::uint32_t* i = &mesh_->triangles[3 * s.triangle];
    const glm::dvec3 p[3] = {pixel_[i[0]], pixel_[i[1]], pixel_[i[2]]};
    double near[3];
    for (int k = 0; k < 3; ++k) near[k] = perspective ? 1.0 / p[k].z : -p[k].z;
    const double area = screen_area(p[0], p[1], p[2]);
    if (!(std::abs(area) > kEdgeOn)) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].x, p[1].x, p[2].x}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({p[0].x, p[1].x, p[2].x}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].y, p[1].y, p[2].y}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({p[0].y, p[1].y, p[2].y}))));
    for (int y = y0; y <= y1; ++y) {
      const double cy = y + 0.5;
      auto* row = reinterpret_cast<std::uint32_t*>(pixels + static_cast<std::ptrdiff_t>(y) * stride);
      for (int x = x0; x <= x1; ++x) {
        const double cx = x + 0.5;
        // Barycentric weights of the pixel centre; all ≥ 0 inside, whichever the winding.
        const double b0 = ((p[1].x - cx) * (p[2].y - cy) - (p[1].y - cy) * (p[2].x - cx)) / area;
        const double b1 = ((p[2].x - cx) * (p[0].y - cy) - (p[2].y - cy) * (p[0].x - cx)) / area;
        const double b2 = 1.0 - b0 - b1;
        if (b0 < 0.0 || b1 < 0.0 || b2 < 0.0) continue;
        const auto z = static_cast<float>(b0 * near[0] + b1 * near[1] + b2 * near[2]);
        float& held = nearest[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
        if (z <= held) continue;
        held = z;
        row[x] = s.argb;
      }
    }
  }
  cairo_surface_mark_dirty(image);
  cairo_set_source_surface(cr, image, 0.0, 0.0);
  cairo_paint_with_alpha(cr, alpha);
  cairo_surface_destroy(image);
}

}  // namespace posec
