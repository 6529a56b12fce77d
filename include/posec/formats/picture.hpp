// Pictures of a clip (PNG, SVG, PDF, drawn with cairo from one drawing code): the skeleton as bones
// and joints, framed by a camera that fits the whole clip (model/camera.hpp); one frame, frames drawn
// over each other, or a contact sheet.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "posec/model/camera.hpp"
#include "posec/model/skin_mesh.hpp"

namespace posec {

enum class PictureMesh { Input, Boxes, None };

struct PictureOptions {
  ViewKind view = ViewKind::Perspective;
  WorldUp up = WorldUp::Y;
  int width = 800;   // pixels (points for SVG and PDF); 1 to kMaxPictureSide
  int height = 800;
  std::size_t frame = 0;  // the frame drawn, when neither overlay nor sheet is asked for
  // Frames first, first + step, … before end drawn over each other, the earlier ones fainter.
  struct Overlay {
    std::size_t first = 0;
    std::optional<std::size_t> end;  // empty: the clip's end
    std::size_t step = 1;
  };
  std::optional<Overlay> overlay;
  // A contact sheet: columns × rows cells of evenly spaced frames, each labelled.
  int sheet_columns = 0;
  int sheet_rows = 0;
  bool labels = false;               // every joint's name beside it
  std::vector<std::string> trails;   // joints whose paths through the clip are drawn
  std::string background = "#ffffff";  // #rrggbb, or "none" for a transparent PNG
  // The mesh drawn under the skeleton: the input's skinned mesh (when it has one), the joints'
  // boxes (JointSpec::box), or none.
  PictureMesh mesh = PictureMesh::Input;
  std::shared_ptr<const SkinnedMesh> input_mesh;  // the pipeline sets it from the input
};

inline constexpr int kMaxPictureSide = 16384;

}  // namespace posec
