// The glTF reader's container: a GLB's header and chunks checked (each fault at its byte offset),
// and the JSON text parsed (syntax errors at LINE:COL, or in a GLB at the byte of the file).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "formats/json_document.hpp"
#include "posec/base/error.hpp"

namespace posec::gltf_input {

struct Glb {
  std::string_view json;
  std::size_t bin_at = 0;    // offset of the BIN chunk's data
  std::size_t bin_size = 0;  // 0: no BIN chunk
};

// The GLB header and chunks (glTF 2.0, section 4.4); bytes after the length the header gives are
// left unread, with a warning. Throws InputError.
[[nodiscard]] Glb read_glb(std::string_view bytes, const std::string& path, const Warnings& warnings);

// The JSON document (json::parse_document: duplicate keys refused at their pointer). `binary`: the
// text is a GLB's JSON chunk, and a syntax error is named by the file's byte. Throws InputError.
[[nodiscard]] json::Json parse_json(std::string_view text, const std::string& path, bool binary);

}  // namespace posec::gltf_input
