// The skeleton drawn with cairo (picture_drawing.hpp).
#include "formats/picture_drawing.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <glm/geometric.hpp>

#include "base/suggest.hpp"
#include "posec/base/error.hpp"

namespace posec {

namespace {

struct Colour {
  double r, g, b;
};
constexpr Colour kLeft{0.12, 0.47, 0.71};
constexpr Colour kRight{0.84, 0.15, 0.16};
constexpr Colour kCentre{0.25, 0.25, 0.25};
constexpr Colour kGrid{0.86, 0.86, 0.86};
constexpr Colour kText{0.1, 0.1, 0.1};
constexpr double kBoneWidth = 2.5;
constexpr double kJointRadius = 3.5;
constexpr double kTipRadius = 2.0;
constexpr double kRootSide = 9.0;

Colour colour_of(Side side) { return side == Side::Left ? kLeft : side == Side::Right ? kRight : kCentre; }

std::string lower(const std::string& text) {
  std::string out = text;
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// A round step (1, 2 or 5 times a power of ten) near extent / 8.
double grid_step(double extent) {
  if (!(extent > 0.0)) return 1.0;
  const double raw = extent / 8.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

}  // namespace

Side side_of(const std::string& name) {
  const std::string l = lower(name);
  if (l.find("left") != std::string::npos) return Side::Left;
  if (l.find("right") != std::string::npos) return Side::Right;
  if (l.rfind("l_", 0) == 0) return Side::Left;
  if (l.rfind("r_", 0) == 0) return Side::Right;
  const std::size_t n = l.size();
  if (n >= 2 && (l[n - 2] == '.' || l[n - 2] == '_')) {
    if (l[n - 1] == 'l') return Side::Left;
    if (l[n - 1] == 'r') return Side::Right;
  }
  if (name.size() >= 2 && std::isupper(static_cast<unsigned char>(name[1])) != 0) {
    if (name[0] == 'L' || name[0] == 'l') return Side::Left;
    if (name[0] == 'R' || name[0] == 'r') return Side::Right;
  }
  return Side::Centre;
}

Bounds clip_bounds(const PictureClip& clip, const MeshPainter* mesh) {
  Bounds bounds = Bounds::of_point(origin(clip.world.front()));
  for (const Affine& w : clip.world) bounds.add(origin(w));
  if (mesh != nullptr) {
    const std::size_t n = clip.skeleton->joint_count();
    for (std::size_t f = 0; f < clip.frames; ++f) mesh->add_to_bounds(clip.world.subspan(f * n, n), bounds);
  }
  return bounds;
}

SkeletonPainter::SkeletonPainter(cairo_t* cr, const PictureClip& clip, const PictureOptions& options)
    : cr_(cr), clip_(clip), options_(options) {
  const Skeleton& skeleton = *clip.skeleton;
  if (options.mesh == PictureMesh::Boxes) {
    auto boxes = std::make_shared<const SkinnedMesh>(joint_box_mesh(skeleton));
    if (boxes->triangles.empty()) throw InputError(in_options(option_ref("mesh_boxes") + ": no joint of the skeleton has a box"));
    mesh_.emplace(skeleton, std::move(boxes));
  } else if (options.mesh == PictureMesh::Input && options.input_mesh) {
    mesh_.emplace(skeleton, options.input_mesh);
  }
  bounds_ = clip_bounds(clip, mesh_ ? &*mesh_ : nullptr);
  std::vector<std::uint8_t> has_child(skeleton.joint_count(), 0);
  for (const Joint& joint : skeleton.joints()) {
    if (joint.parent >= 0) has_child[static_cast<std::size_t>(joint.parent)] = 1;
  }
  for (std::size_t j = 0; j < skeleton.joint_count(); ++j) {
    sides_.push_back(side_of(skeleton.joints()[j].name));
    tip_.push_back(has_child[j] == 0 && skeleton.joints()[j].dof_count == 0 ? 1 : 0);
  }
  std::vector<std::string> names;
  for (const Joint& joint : skeleton.joints()) names.push_back(joint.name);
  for (const std::string& name : options.trails) {
    const auto j = skeleton.find_joint(name);
    if (!j) throw InputError(in_options(option_ref("trails") + " \"" + name + "\": no such joint in the skeleton" + suggestion_suffix(name, names)));
    trails_.push_back(*j);
  }
}

void SkeletonPainter::draw(double x, double y, double width, double height, std::span<const std::size_t> frames,
                           const std::string& caption) const {
  cairo_save(cr_);
  cairo_rectangle(cr_, x, y, width, height);
  cairo_clip(cr_);
  cairo_translate(cr_, x, y);
  const Camera camera = Camera::framing(bounds_, options_.view, options_.up, width, height);
  draw_ground(camera, bounds_);
  draw_triad(camera, height);
  draw_trails(camera);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double alpha = frames.size() == 1 ? 1.0 : 0.2 + 0.8 * static_cast<double>(k) / static_cast<double>(frames.size() - 1);
    if (mesh_) {
      const std::size_t n = clip_.skeleton->joint_count();
      mesh_->draw(cr_, camera, clip_.world.subspan(frames[k] * n, n), width, height, alpha);
    }
    draw_frame(camera, frames[k], alpha);
  }
  if (!caption.empty()) {
    cairo_set_source_rgb(cr_, kText.r, kText.g, kText.b);
    cairo_set_font_size(cr_, 12.0);
    cairo_move_to(cr_, 6.0, 16.0);
    cairo_show_text(cr_, caption.c_str());
  }
  cairo_restore(cr_);
}

// A square grid on the ground (the plane through the lowest point, across the world's up axis),
// over the clip's footprint and a step beyond it.
void SkeletonPainter::draw_ground(const Camera& camera, const Bounds& bounds) const {
  const glm::dvec3 up = camera.world_up();
  const int u = up.y != 0.0 ? 1 : 2;  // the up axis's index
  const int a = 0;
  const int b = u == 1 ? 2 : 1;
  const double extent = std::max(bounds.high[a] - bounds.low[a], bounds.high[b] - bounds.low[b]);
  const double step = grid_step(extent);
  const double a0 = std::floor(bounds.low[a] / step - 1.0) * step, a1 = std::ceil(bounds.high[a] / step + 1.0) * step;
  const double b0 = std::floor(bounds.low[b] / step - 1.0) * step, b1 = std::ceil(bounds.high[b] / step + 1.0) * step;
  cairo_set_source_rgb(cr_, kGrid.r, kGrid.g, kGrid.b);
  cairo_set_line_width(cr_, 1.0);
  auto line = [&](double pa, double pb, double qa, double qb) {
    glm::dvec3 p(0.0), q(0.0);
    p[a] = pa, p[b] = pb, p[u] = bounds.low[u];
    q[a] = qa, q[b] = qb, q[u] = bounds.low[u];
    const glm::dvec3 s = camera.project(p);
    const glm::dvec3 t = camera.project(q);
    cairo_move_to(cr_, s.x, s.y);
    cairo_line_to(cr_, t.x, t.y);
  };
  for (int i = 0; a0 + i * step <= a1 + 0.5 * step && i < 1000; ++i) line(a0 + i * step, b0, a0 + i * step, b1);
  for (int i = 0; b0 + i * step <= b1 + 0.5 * step && i < 1000; ++i) line(a0, b0 + i * step, a1, b0 + i * step);
  cairo_stroke(cr_);
}

// The world axes as seen, at the bottom left: x red, y green, z blue.
void SkeletonPainter::draw_triad(const Camera& camera, double height) const {
  const glm::dvec3 centre = 0.5 * (bounds_.low + bounds_.high);
  const glm::dvec3 o = camera.project(centre);
  const glm::dvec3 base(28.0, height - 28.0, 0.0);
  const double length = 20.0;
  const Colour colours[3] = {{0.85, 0.1, 0.1}, {0.1, 0.65, 0.1}, {0.1, 0.2, 0.85}};
  cairo_set_line_width(cr_, 2.0);
  for (int axis = 0; axis < 3; ++axis) {
    glm::dvec3 tip = centre;
    tip[axis] += 1e-3 * std::max(1.0, glm::length(bounds_.high - bounds_.low));
    glm::dvec3 d = camera.project(tip) - o;
    d.z = 0.0;
    const double n = glm::length(d);
    if (n > 0.0) d *= length / n;
    cairo_set_source_rgb(cr_, colours[axis].r, colours[axis].g, colours[axis].b);
    cairo_move_to(cr_, base.x, base.y);
    cairo_line_to(cr_, base.x + d.x, base.y + d.y);
    cairo_stroke(cr_);
  }
}

void SkeletonPainter::draw_trails(const Camera& camera) const {
  cairo_set_line_width(cr_, 1.5);
  for (const std::uint32_t j : trails_) {
    const Colour c = colour_of(sides_[j]);
    cairo_set_source_rgba(cr_, c.r, c.g, c.b, 0.6);
    for (std::size_t f = 0; f < clip_.frames; ++f) {
      const glm::dvec3 p = camera.project(origin(clip_.at(f, j)));
      if (f == 0) {
        cairo_move_to(cr_, p.x, p.y);
      } else {
        cairo_line_to(cr_, p.x, p.y);
      }
    }
    cairo_stroke(cr_);
  }
}

// Bones (parent to child), then joints as dots (End Sites smaller), the root as a square, and the
// names when asked for.
void SkeletonPainter::draw_frame(const Camera& camera, std::size_t frame, double alpha) const {
  const Skeleton& skeleton = *clip_.skeleton;
  const std::size_t n = skeleton.joint_count();
  std::vector<glm::dvec3> pixel(n);
  for (std::size_t j = 0; j < n; ++j) pixel[j] = camera.project(origin(clip_.at(frame, j)));
  cairo_set_line_width(cr_, kBoneWidth);
  cairo_set_line_cap(cr_, CAIRO_LINE_CAP_ROUND);
  for (std::size_t j = 0; j < n; ++j) {
    const std::int32_t parent = skeleton.joints()[j].parent;
    if (parent < 0) continue;
    const Colour c = colour_of(sides_[j]);
    cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
    cairo_move_to(cr_, pixel[static_cast<std::size_t>(parent)].x, pixel[static_cast<std::size_t>(parent)].y);
    cairo_line_to(cr_, pixel[j].x, pixel[j].y);
    cairo_stroke(cr_);
  }
  for (std::size_t j = 0; j < n; ++j) {
    const Colour c = colour_of(sides_[j]);
    cairo_set_source_rgba(cr_, c.r, c.g, c.b, alpha);
    if (skeleton.joints()[j].parent < 0) {
      cairo_rectangle(cr_, pixel[j].x - 0.5 * kRootSide, pixel[j].y - 0.5 * kRootSide, kRootSide, kRootSide);
    } else {
      cairo_new_sub_path(cr_);
      cairo_arc(cr_, pixel[j].x, pixel[j].y, tip_[j] != 0 ? kTipRadius : kJointRadius, 0.0, 2.0 * 3.14159265358979323846);
    }
    cairo_fill(cr_);
  }
  if (!options_.labels) return;
  cairo_set_source_rgba(cr_, kText.r, kText.g, kText.b, alpha);
  cairo_set_font_size(cr_, 10.0);
  for (std::size_t j = 0; j < n; ++j) {
    cairo_move_to(cr_, pixel[j].x + 5.0, pixel[j].y - 4.0);
    cairo_show_text(cr_, skeleton.joints()[j].name.c_str());
  }
}

}  // namespace posec
