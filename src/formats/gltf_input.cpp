// The glTF reader's input (gltf_input.hpp): the container, one parse of the JSON, the checks part by
// part (gltf_checks.hpp), then the model and its buffers (gltf_model_build.hpp).
#include "formats/gltf_input.hpp"

#include "formats/gltf_checks.hpp"
#include "formats/gltf_glb.hpp"
#include "formats/gltf_model_build.hpp"
#include "formats/gltf_used_parts.hpp"
#include "posec/base/error.hpp"

namespace posec::gltf_input {

Model load(std::string_view bytes, const std::string& path, bool read_meshes, const Warnings& warnings) {
  const auto slash = path.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  // A GLB by its magic, or by its name (so that a broken one is not read as JSON).
  const bool glb_name = path.size() >= 4 && (path.ends_with(".glb") || path.ends_with(".GLB"));
  const bool binary = (bytes.size() >= 4 && bytes.substr(0, 4) == "glTF") || glb_name;
  const Glb glb = binary ? read_glb(bytes, path, warnings) : Glb{};
  const Json doc = parse_json(binary ? glb.json : bytes, path, binary);
  json::Problems problems(path);
  Checker c(problems);
  if (!doc.is_object()) {
    problems.add("", "a glTF document is a JSON object, not " + json::type_name(doc));
    problems.throw_if_any();
  }
  // Nothing to convert: said first, whatever else the file holds or lacks.
  if (const Json* nodes = Checker::member(doc, "nodes"); nodes == nullptr || (nodes->is_array() && nodes->empty())) {
    throw InputError(at_pointer(path, "/nodes", "the file has no nodes: nothing to convert"));
  }
  const UsedParts used = find_used_parts(doc, read_meshes);
  problems.set_aside([&used](const std::string& pointer) { return used.unread(pointer); });
  check_asset(doc, c);
  const Counts counts = count_arrays(doc);
  const std::vector<BufferSource> buffers = check_buffers(doc, counts, binary, glb, c);
  const std::vector<bool> view_ok = check_buffer_views(doc, counts, buffers, c);
  const std::vector<bool> accessor_has_view = check_accessors(doc, counts, c);
  check_meshes(doc, counts, accessor_has_view, c);
  check_nodes(doc, counts, c);
  check_scenes_and_skins(doc, counts, c);
  check_animations(doc, counts, c);
  check_unread_parts(doc, counts, view_ok, c);
  problems.throw_if_any();
  if (const auto& aside = problems.aside_problems(); !aside.empty()) {
    warnings(path + ": read despite " + std::to_string(aside.size()) + (aside.size() == 1 ? " fault" : " faults") +
             " in parts posec does not use; the first: " + aside.front().pointer + ": " + aside.front().message);
  }

  // External buffer files, once everything else is known to be good.
  Model model = build_model(doc, used);
  read_buffers(bytes, glb, buffers, used, path, base_dir, model);
  return model;
}

}  // namespace posec::gltf_input
