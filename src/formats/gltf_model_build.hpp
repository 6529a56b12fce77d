// The glTF reader's model (gltf_model.hpp) of a document its checks (gltf_checks.hpp) found no fault
// in, so that every value read here is there and of its type, and every index in range. The parts
// posec does not use (gltf_used_parts.hpp), whose faults were set aside, are left empty.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "formats/gltf_checks.hpp"
#include "formats/gltf_model.hpp"
#include "formats/gltf_used_parts.hpp"

namespace posec::gltf_input {

// Nodes, the default scene, skins, animations, accessors and buffer views.
[[nodiscard]] Model build_model(const Json& doc, const UsedParts& used);

// Each buffer's bytes, from where its check found them: the GLB's BIN chunk in `bytes` (borrowed),
// a data URI (decoded), or a file in `base_dir` (read through buffer_file_reader(), and listed in
// model.external_files). Throws InputError at the buffer's uri for a file that cannot be read.
void read_buffers(std::string_view bytes, const Glb& glb, const std::vector<BufferSource>& sources,
                  const UsedParts& used, const std::string& path, const std::string& base_dir, Model& model);

}  // namespace posec::gltf_input
