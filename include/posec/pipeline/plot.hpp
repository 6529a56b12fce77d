// `posec plot` as a library call: DoF values of a clip over time as a plot (formats/plot.hpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "posec/formats/plot.hpp"
#include "posec/model/kinematics.hpp"
#include "posec/pipeline/compile.hpp"

namespace posec {

struct PlotRunOptions {
  // The skeleton input, at most one pose file, how they are read and the clip edits; the limits
  // policy is not used (the plot marks where values leave their limits, and draws them clamped,
  // as FK takes them). write.output_path and write.output_format name the picture.
  CompileOptions input;
  std::vector<std::string> dofs;  // Φ's names, "<joint>.<dof>"
  // Or a kinematic quantity of joints (world frame, model/kinematics.hpp): speed one curve a joint;
  // velocity, acceleration, angular velocity and angular acceleration three (x, y, z) a joint.
  std::optional<Quantity> quantity;
  std::vector<std::string> joints;
  PlotOptions plot;
};

// Writes the plot, or nothing: throws InputError for an unknown DoF or joint (with a
// suggestion), DoFs and a quantity both or neither, a quantity other than the derivatives above,
// an output that is not a picture, or a clip without frames.
void write_plot(const PlotRunOptions& options);

// What write_plot draws, without drawing it: the curves, and the time between frames. Throws as
// write_plot does, but for the output's name.
struct PlotData {
  std::vector<PlotSeries> series;
  double seconds_per_frame = 0.0;
};
[[nodiscard]] PlotData plot_data(const PlotRunOptions& options);

}  // namespace posec
