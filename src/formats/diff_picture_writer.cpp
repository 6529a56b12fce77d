// The diff picture (diff_picture.hpp): the overlaid frame in the top part, framed by the picture
// camera, and the per-frame difference plotted below it.
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "formats/picture_surface.hpp"
#include "formats/plot_drawing.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/diff_picture.hpp"

namespace posec {

namespace {

constexpr double kA[3] = {0.12, 0.47, 0.71};
constexpr double kB[3] = {1.0, 0.5, 0.05};
constexpr double kCircle[3] = {0.84, 0.15, 0.16};
constexpr double kFigureShare = 0.66;  // of the height, for the figure; the plot has the rest

// One side's bones (where parents are known) and joints as dots.
void draw_side(cairo_t* cr, const Camera& camera, const OverlaidFrame& frame, const std::vector<glm::dvec3>& at,
               const double colour[3], double dash) {
  std::vector<glm::dvec3> pixel;
  for (const glm::dvec3& p : at) pixel.push_back(camera.project(p));
  cairo_set_source_rgba(cr, colour[0], colour[1], colour[2], 0.9);
  cairo_set_line_width(cr, 2.5);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  const double dashes[] = {dash, dash};
  if (dash > 0.0) cairo_set_dash(cr, dashes, 2, 0.0);
  for (std::size_t j = 0; j < pixel.size(); ++j) {
    if (frame.parents[j] < 0) continue;
    const glm::dvec3& q = pixel[static_cast<std::size_t>(frame.parents[j])];
    cairo_move_to(cr, q.x, q.y);
    cairo_line_to(cr, pixel[j].x, pixel[j].y);
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  for (const glm::dvec3& p : pixel) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, p.x, p.y, 3.0, 0.0, 2.0 * std::numbers::pi);
  }
  cairo_fill(cr);
}

void draw_legend(cairo_t* cr, double x, double y) {
  const struct {
    const double* colour;
    const char* text;
  } rows[] = {{kA, "A"}, {kB, "B"}, {kCircle, "differs"}};
  cairo_set_font_size(cr, 12.0);
  for (const auto& row : rows) {
    cairo_set_source_rgb(cr, row.colour[0], row.colour[1], row.colour[2]);
    cairo_rectangle(cr, x, y - 9.0, 14.0, 4.0);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_move_to(cr, x + 20.0, y - 3.0);
    cairo_show_text(cr, row.text);
    y += 16.0;
  }
}

}  // namespace

std::string draw_diff_picture(const DiffPicture& picture, const DiffPictureOptions& options, OutputFormat format,
                              const std::string& output_name) {
  const OverlaidFrame& frame = picture.worst;
  const double w = options.width;
  const double figure_h = std::floor(kFigureShare * options.height);
  PictureSurface surface(format, options.width, options.height, output_name, options.warnings);
  cairo_t* cr = surface.context();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  if (!frame.a.empty()) {
    Bounds bounds = Bounds::of_point(frame.a.front());
    for (const glm::dvec3& p : frame.a) bounds.add(p);
    for (const glm::dvec3& p : frame.b) bounds.add(p);
    const Camera camera = Camera::framing(bounds, options.view, options.up, w, figure_h);
    draw_side(cr, camera, frame, frame.a, kA, 0.0);
    draw_side(cr, camera, frame, frame.b, kB, 5.0);
    cairo_set_source_rgb(cr, kCircle[0], kCircle[1], kCircle[2]);
    cairo_set_line_width(cr, 1.8);
    cairo_set_font_size(cr, 11.0);
    for (std::size_t j = 0; j < frame.a.size(); ++j) {
      if (frame.circled[j] == 0) continue;
      const glm::dvec3 pa = camera.project(frame.a[j]);
      const glm::dvec3 pb = camera.project(frame.b[j]);
      const glm::dvec3 centre = 0.5 * (pa + pb);
      const double radius = 9.0 + 0.5 * std::hypot(pa.x - pb.x, pa.y - pb.y);
      cairo_new_sub_path(cr);
      cairo_arc(cr, centre.x, centre.y, radius, 0.0, 2.0 * std::numbers::pi);
      cairo_stroke(cr);
      cairo_move_to(cr, centre.x + radius + 3.0, centre.y + 4.0);
      cairo_show_text(cr, frame.joints[j].c_str());
    }
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_font_size(cr, 13.0);
  cairo_move_to(cr, 12.0, 22.0);
  cairo_show_text(cr, picture.caption.c_str());
  draw_legend(cr, w - 110.0, 24.0);

  const std::string unit = picture.unit;
  PlotSeries series{"largest position difference", unit, picture.frame_difference, std::nullopt, {}};
  PlotOptions plot;
  plot.threshold = picture.tolerance;
  plot.threshold_label = "tolerance " + format_number(picture.tolerance, 3) + (unit.empty() ? "" : " " + unit);
  plot.marked_time = static_cast<double>(frame.frame) * picture.seconds_per_frame;
  if (!picture.frame_difference.empty()) {
    paint_plot(cr, 0.0, figure_h, w, options.height - figure_h, {&series, 1}, picture.seconds_per_frame, plot, output_name);
  }
  return surface.finish();
}

}  // namespace posec
