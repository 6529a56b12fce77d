// The CLI's names for the library options that messages name (see posec::option_ref).
#include <array>
#include <utility>

#include "cli/commands.hpp"

namespace posec::cli {

std::string cli_option(std::string_view library_name) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 29> kNames = {{
      {"trust_frame_data", "--trust-frame-data"},
      {"out_dir", "--out-dir DIR"},
      {"output_format", "--to"},
      {"output_path", "-o"},
      {"poses_path", "--poses"},
      {"clip_name", "--name"},
      {"root", "--root"},
      {"bind_frame", "--bind-frame"},
      {"embedded_buffers", "--buffers embed"},
      {"fps", "--fps"},
      {"no_split", "--no-split"},
      {"no_mesh", "--mesh none"},
      {"joint", "--joint"},
      {"smooth", "--smooth"},
      {"effectors", "--effectors"},
      {"free", "--free"},
      {"lock", "--lock"},
      {"two_bone", "--two-bone"},
      {"dofs", "--dofs"},
      {"quantity", "--quantity"},
      {"joints", "--joints"},
      {"background", "--background"},
      {"overlay", "--frames"},
      {"frame", "--frame"},
      {"mesh_boxes", "--mesh boxes"},
      {"trails", "--trail"},
      {"quantize_rotations", "--quantize-rotations"},
      {"optimize", "--optimize"},
      {"compress", "--compress"},
  }};
  for (const auto& [library, cli] : kNames) {
    if (library == library_name) return std::string(cli);
  }
  return std::string(library_name);
}

}  // namespace posec::cli
