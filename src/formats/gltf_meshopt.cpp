// EXT_meshopt_compression (gltf_meshopt.hpp).
#include "formats/gltf_meshopt.hpp"

#include <meshoptimizer.h>

namespace posec::gltf_write {

void compress_views(BinaryData& data, CompressedBuffer& out) {
  // Each view holds one accessor's elements, packed: its bytes over their count are the vertex size.
  std::vector<std::size_t> element(data.views.size(), 0);
  for (const ordered_json& accessor : data.accessors) {
    const auto view = accessor["bufferView"].get<std::size_t>();
    const auto count = accessor["count"].get<std::size_t>();
    if (count != 0) element[view] = data.views[view]["byteLength"].get<std::size_t>() / count;
  }
  const auto& pieces = data.layout.pieces();
  out.pieces.resize(pieces.size());
  // Version 0: decodable by every meshoptimizer, three.js's decoder among them.
  meshopt_encodeVertexVersion(0);
  ordered_json scratch = ordered_json::array();
  for (std::size_t v = 0; v < pieces.size(); ++v) {
    const auto [bytes, size] = pieces[v];
    // ATTRIBUTES mode: elements of 4 to 256 bytes, a multiple of 4 (every view posec writes).
    const std::size_t stride = element[v];
    const std::size_t count = stride == 0 ? 0 : size / stride;
    std::string& encoded = out.pieces[v];
    encoded.resize(meshopt_encodeVertexBufferBound(count, stride));
    encoded.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(encoded.data()), encoded.size(), bytes, count,
                                              stride));
    (void)out.layout.add(encoded.data(), encoded.size(), 0, scratch);
    ordered_json& view = data.views[v];
    view["buffer"] = 1;
    view["extensions"] = {{"EXT_meshopt_compression",
                           {{"buffer", 0},
                            {"byteOffset", scratch.back()["byteOffset"]},
                            {"byteLength", encoded.size()},
                            {"byteStride", stride},
                            {"count", count},
                            {"mode", "ATTRIBUTES"}}}};
  }
}

ordered_json meshopt_buffers(ordered_json& doc, const CompressedBuffer& compressed, std::size_t uncompressed) {
  doc["extensionsUsed"] = ordered_json::array({"EXT_meshopt_compression"});
  doc["extensionsRequired"] = ordered_json::array({"EXT_meshopt_compression"});
  return ordered_json::array(
      {{{"byteLength", compressed.layout.size()}},
       {{"byteLength", uncompressed}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
}

}  // namespace posec::gltf_write
