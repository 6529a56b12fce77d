// A glTF skeleton input: the skin (or --root's node tree) and one animation, read whole.
#include "posec/formats/format_table.hpp"
#include "posec/formats/gltf.hpp"

namespace posec {

OpenedInput open_gltf_input(InputStream& input, std::string head, const ReadOptions& options) {
  input.read_rest(head);
  GltfDocument document = read_gltf(head, input.display_name(), options.gltf, options.warnings);
  OpenedInput opened;
  opened.clip_name = clip_name_of(input.display_name());
  opened.files_read.push_back(input.path());
  for (std::string& file : document.external_files) opened.files_read.push_back(std::move(file));
  opened.resampled = options.gltf.resample.has_value();
  if (document.mesh) opened.mesh = std::make_shared<const SkinnedMesh>(std::move(*document.mesh));
  opened.frames = std::make_unique<HeldClip>(std::move(document.skeleton), std::move(document.clip));
  return opened;
}

}  // namespace posec

namespace posec {

void check_gltf_file(InputStream& input, std::string head, const CheckOptions& options) {
  input.read_rest(head);
  (void)read_gltf(head, input.display_name(), options.read.gltf, options.read.warnings);
}

}  // namespace posec
