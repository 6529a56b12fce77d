// A plot drawn on a cairo context in a box of its own (plot_writer.cpp): what draw_plot draws on
// a whole surface, for pictures that hold a plot beside other things (diff's).
#pragma once

#include <cairo.h>

#include <span>
#include <string>

#include "posec/formats/plot.hpp"

namespace posec {

// The plot in the w × h box at (left, top). Throws InputError naming `output_name` when there is
// nothing to plot.
void paint_plot(cairo_t* cr, double left, double top, double w, double h, std::span<const PlotSeries> series,
                double seconds_per_frame, const PlotOptions& options, const std::string& output_name);

}  // namespace posec
