// `posec plot` as a library call: DoF values of a clip over time as a plot (formats/plot.hpp).
#pragma once

#include <string>
#include <vector>

#include "posec/formats/plot.hpp"
#include "posec/pipeline/compile.hpp"

namespace posec {

struct PlotRunOptions {
  // The skeleton input, at most one pose file, how they are read and the clip edits; the limits
  // policy is not used (the plot marks where values leave their limits, and draws them clamped,
  // as FK takes them). write.output_path and write.output_format name the picture.
  CompileOptions input;
  std::vector<std::string> dofs;  // Φ's names, "<joint>.<dof>"
  PlotOptions plot;
};

// Writes the plot, or nothing: throws InputError for an unknown DoF (with a suggestion), an
// output that is not a picture, or a clip without frames.
void write_plot(const PlotRunOptions& options);

}  // namespace posec
