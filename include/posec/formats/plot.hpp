// Plots of values over a clip's time (PNG, SVG, PDF, drawn with cairo like the pictures): one
// curve a series, axes with ticks and units, a legend, a series' limits as a shaded band and the
// frames where its value was clamped to them marked.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "posec/base/error.hpp"
#include "posec/formats/formats.hpp"
#include "posec/model/skeleton_description.hpp"

namespace posec {

struct PlotSeries {
  std::string name;                    // the legend's
  std::string unit;                    // the values' ("deg", "m", …)
  std::vector<double> values;          // one per frame (clamped values as FK uses them)
  std::optional<Limits> limits;        // drawn as a band
  std::vector<std::uint8_t> clamped;   // per frame: the source's value was outside the limits
};

struct PlotOptions {
  int width = 900;   // pixels (points for SVG and PDF)
  int height = 500;
  std::string title;
  std::optional<double> threshold;  // a dashed line across at this value (a tolerance)
  std::string threshold_label;
  std::optional<double> marked_time;  // a vertical line at this time (seconds)
  Warnings warnings;                  // a missing font is said here
};

// The plot's bytes in `format` (Png, Svg or Pdf); frame f is at f · seconds_per_frame. Throws
// InputError naming `output_name` when there is nothing to plot or cairo cannot draw.
[[nodiscard]] std::string draw_plot(std::span<const PlotSeries> series, double seconds_per_frame, const PlotOptions& options,
                                    OutputFormat format, const std::string& output_name);

}  // namespace posec
