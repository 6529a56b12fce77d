// EXT_meshopt_compression for the glTF writer (--compress meshopt): every buffer view encoded by
// meshoptimizer's vertex codec in ATTRIBUTES mode with no filter, so that decoding gives back the
// very bytes (a reduced animation's bound holds as verified); the views then point into a fallback
// buffer that holds no data, their extension into the compressed one.
#pragma once

#include <string>
#include <vector>

#include "formats/gltf_write_document.hpp"

namespace posec::gltf_write {

struct CompressedBuffer {
  std::vector<std::string> pieces;  // the compressed bytes of each view
  BinaryLayout layout;              // over `pieces`, buffer 0
};

// Encodes each of data's views (its element size from the accessor over it) into `out` and
// rewrites data.views to name them; buffer 1 becomes the fallback.
void compress_views(BinaryData& data, CompressedBuffer& out);

// The document's buffers for a compressed file: the compressed one, and the fallback of
// `uncompressed` bytes that holds no data; the extension listed as used and required.
[[nodiscard]] ordered_json meshopt_buffers(ordered_json& doc, const CompressedBuffer& compressed, std::size_t uncompressed);

}  // namespace posec::gltf_write
