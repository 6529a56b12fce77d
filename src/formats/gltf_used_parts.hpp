// The glTF reader's map of what it uses: the accessors, buffer views, buffers and meshes that the
// nodes, skins and animations reach. A fault elsewhere (an unused accessor, a material) does not
// stop posec from reading the file: it is set aside and warned of, as glTF's validator treats a
// fault there as harmless to a reader that never touches it.
#pragma once

#include <string>
#include <vector>

#include "formats/json_document.hpp"

namespace posec::gltf_input {

struct UsedParts {
  std::vector<bool> accessors;
  std::vector<bool> views;
  std::vector<bool> buffers;
  std::vector<bool> meshes;  // those of skinned nodes, when the skinned mesh is read

  // Whether a fault at `pointer` lies in a part posec does not read: an unused accessor, buffer
  // view, buffer or mesh, or a material, texture, image, sampler, camera or light.
  [[nodiscard]] bool unread(const std::string& pointer) const;
};

// What the document's references reach, before any check: a reference that is not a valid index
// reaches nothing (its own check reports it). Meshes and inverse bind matrices only with
// `read_meshes`.
[[nodiscard]] UsedParts find_used_parts(const json::Json& doc, bool read_meshes);

}  // namespace posec::gltf_input
