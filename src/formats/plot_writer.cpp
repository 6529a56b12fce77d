// Plots (plot.hpp): the frame of axes, then each series' band, curve and clamped marks, then the
// legend.
#include <algorithm>
#include <cmath>

#include "formats/picture_surface.hpp"
#include "formats/plot_drawing.hpp"
#include "posec/base/error.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/plot.hpp"

namespace posec {

namespace {

// Series colours, in order (then again).
constexpr double kColours[][3] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17}, {1.0, 0.5, 0.05},
                                  {0.58, 0.4, 0.74},  {0.55, 0.34, 0.29}, {0.89, 0.47, 0.76}, {0.5, 0.5, 0.5}};
constexpr double kLeft = 70.0, kRight = 20.0, kTop = 36.0, kBottom = 46.0;

// Tick values: a round step (1, 2 or 5 times a power of ten) giving about six ticks over [low, high].
std::vector<double> ticks(double low, double high) {
  std::vector<double> out;
  const double span = high - low;
  if (!(span > 0.0)) return {low};
  const double raw = span / 6.0;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * power;
  for (const double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) {
      step = m * power;
      break;
    }
  }
  for (double t = std::ceil(low / step) * step; t <= high + 1e-9 * span; t += step) out.push_back(std::abs(t) < 1e-12 * span ? 0.0 : t);
  return out;
}

}  // namespace

void paint_plot(cairo_t* cr, double left, double top, double w, double h, std::span<const PlotSeries> series,
                double seconds_per_frame, const PlotOptions& options, const std::string& output_name) {
  std::size_t frames = 0;
  double low = INFINITY, high = -INFINITY;
  for (const PlotSeries& s : series) {
    frames = std::max(frames, s.values.size());
    for (const double v : s.values) {
      if (std::isfinite(v)) low = std::min(low, v), high = std::max(high, v);
    }
    if (s.limits) low = std::min(low, s.limits->min), high = std::max(high, s.limits->max);
  }
  if (options.threshold) low = std::min(low, *options.threshold), high = std::max(high, *options.threshold);
  if (frames == 0 || !std::isfinite(low)) throw InputError(in_file(output_name, "nothing to plot: no frames"));
  if (high == low) low -= 0.5, high += 0.5;
  const double pad = 0.05 * (high - low);
  low -= pad, high += pad;
  const double duration = std::max(seconds_per_frame * static_cast<double>(frames - 1), 1e-9);
  const double x0 = kLeft, x1 = w - kRight, y0 = kTop, y1 = h - kBottom;
  auto px = [&](double t) { return x0 + (x1 - x0) * t / duration; };
  auto py = [&](double v) { return y1 - (y1 - y0) * (v - low) / (high - low); };

  cairo_save(cr);
  cairo_translate(cr, left, top);
  // Axes, ticks and their numbers, the grid light.
  cairo_set_font_size(cr, 11.0);
  cairo_set_line_width(cr, 1.0);
  for (const double t : ticks(0.0, duration)) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, px(t), y0);
    cairo_line_to(cr, px(t), y1);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, px(t) - 8.0, y1 + 15.0);
    cairo_show_text(cr, format_number(t, 6).c_str());
  }
  for (const double v : ticks(low, high)) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, x0, py(v));
    cairo_line_to(cr, x1, py(v));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    cairo_move_to(cr, 6.0, py(v) + 4.0);
    cairo_show_text(cr, format_number(v, 6).c_str());
  }
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, x0, y0, x1 - x0, y1 - y0);
  cairo_stroke(cr);
  cairo_move_to(cr, 0.5 * (x0 + x1) - 20.0, h - 10.0);
  cairo_show_text(cr, "time (s)");
  // The values' unit above their axis, when the series share one.
  const std::string unit = series.front().unit;
  if (!unit.empty() && std::all_of(series.begin(), series.end(), [&](const PlotSeries& s) { return s.unit == unit; })) {
    cairo_move_to(cr, 6.0, y0 - 8.0);
    cairo_show_text(cr, ("(" + unit + ")").c_str());
  }
  if (options.marked_time) {
    cairo_set_source_rgba(cr, 0.2, 0.2, 0.2, 0.5);
    cairo_move_to(cr, px(*options.marked_time), y0);
    cairo_line_to(cr, px(*options.marked_time), y1);
    cairo_stroke(cr);
  }
  if (options.threshold) {
    // A dashed line across, labelled at its right end.
    const double dash[] = {6.0, 4.0};
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_move_to(cr, x0, py(*options.threshold));
    cairo_line_to(cr, x1, py(*options.threshold));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_move_to(cr, x1 - 190.0, py(*options.threshold) - 4.0);
    cairo_show_text(cr, options.threshold_label.c_str());
  }
  if (!options.title.empty()) {
    cairo_set_font_size(cr, 13.0);
    cairo_move_to(cr, x0, 22.0);
    cairo_show_text(cr, options.title.c_str());
  }
  for (std::size_t i = 0; i < series.size(); ++i) {
    const PlotSeries& s = series[i];
    const double* c = kColours[i % std::size(kColours)];
    if (s.limits) {
      // The allowed band, faint in the series' colour.
      cairo_set_source_rgba(cr, c[0], c[1], c[2], 0.12);
      cairo_rectangle(cr, x0, py(s.limits->max), x1 - x0, py(s.limits->min) - py(s.limits->max));
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 1.8);
    for (std::size_t f = 0; f < s.values.size(); ++f) {
      const double x = px(seconds_per_frame * static_cast<double>(f));
      if (f == 0) {
        cairo_move_to(cr, x, py(s.values[f]));
      } else {
        cairo_line_to(cr, x, py(s.values[f]));
      }
    }
    cairo_stroke(cr);
    // Clamped frames: a cross on the curve.
    for (std::size_t f = 0; f < s.clamped.size() && f < s.values.size(); ++f) {
      if (s.clamped[f] == 0) continue;
      const double x = px(seconds_per_frame * static_cast<double>(f));
      const double y = py(s.values[f]);
      cairo_move_to(cr, x - 3, y - 3);
      cairo_line_to(cr, x + 3, y + 3);
      cairo_move_to(cr, x - 3, y + 3);
      cairo_line_to(cr, x + 3, y - 3);
    }
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
    // The legend, top right, one line a series.
    const double ly = y0 + 16.0 + 16.0 * static_cast<double>(i);
    cairo_rectangle(cr, x1 - 190.0, ly - 8.0, 14.0, 4.0);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_set_font_size(cr, 11.0);
    cairo_move_to(cr, x1 - 170.0, ly - 2.0);
    cairo_show_text(cr, (s.name + (s.unit.empty() ? "" : " (" + s.unit + ")")).c_str());
  }
  cairo_restore(cr);
}

std::string draw_plot(std::span<const PlotSeries> series, double seconds_per_frame, const PlotOptions& options,
                      OutputFormat format, const std::string& output_name) {
  PictureSurface surface(format, options.width, options.height, output_name, options.warnings);
  cairo_t* cr = surface.context();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  paint_plot(cr, 0.0, 0.0, options.width, options.height, series, seconds_per_frame, options, output_name);
  return surface.finish();
}

}  // namespace posec
