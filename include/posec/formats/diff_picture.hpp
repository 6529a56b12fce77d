// The picture of a difference between two animations (PNG, SVG, PDF): the worst frame with both
// sides' joints overlaid, A and B in two colours and the joints that differ circled, and below it
// the largest position difference of each frame over the clip, with the tolerance as a line.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/base/error.hpp"
#include "posec/formats/formats.hpp"
#include "posec/model/camera.hpp"

namespace posec {

// One frame of the joints both sides have, as positions.
struct OverlaidFrame {
  std::size_t frame = 0;
  double time = 0.0;
  std::vector<std::string> joints;
  std::vector<std::int32_t> parents;  // per joint: its parent among `joints`, or −1 (a root, or unknown)
  std::vector<glm::dvec3> a;          // A's positions
  std::vector<glm::dvec3> b;          // B's, in A's length unit
  std::vector<std::uint8_t> circled;  // per joint: it differs in this frame
};

struct DiffPicture {
  OverlaidFrame worst;
  std::vector<double> frame_difference;  // per frame: the largest distance between a joint's two positions
  double seconds_per_frame = 0.0;
  double tolerance = 0.0;                // the position tolerance
  std::string unit;                      // A's length unit ("m", …), or empty when unknown
  std::string caption;                   // above the figure: what differs where
};

struct DiffPictureOptions {
  int width = 800;   // pixels (points for SVG and PDF), 1 to kMaxPictureSide
  int height = 900;
  ViewKind view = ViewKind::Perspective;
  WorldUp up = WorldUp::Y;
  Warnings warnings;  // a missing font is said here
};

// The picture's bytes in `format` (Png, Svg or Pdf). Throws InputError naming `output_name` when
// cairo cannot draw it.
[[nodiscard]] std::string draw_diff_picture(const DiffPicture& picture, const DiffPictureOptions& options,
                                            OutputFormat format, const std::string& output_name);

}  // namespace posec
