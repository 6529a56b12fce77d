// EXT_meshopt_compression (gltf_meshopt.hpp).
#include "formats/gltf_meshopt.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <meshoptimizer.h>

namespace posec::gltf_write {

void compress_views(BinaryData& data, CompressedBuffer& out) {
  // A view's elements are its accessors': its bytes over their count are the vertex size.
  std::vector<std::size_t> elements(data.views.size(), 0);
  for (const ordered_json& accessor : data.accessors) {
    elements[accessor["bufferView"].get<std::size_t>()] += accessor["count"].get<std::size_t>();
  }
  const auto& views = data.layout.views();
  out.pieces.resize(views.size());
  // Version 0: decodable by every meshoptimizer, three.js's decoder among them.
  meshopt_encodeVertexVersion(0);
  ordered_json scratch = ordered_json::array();
  std::string joined;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const ViewBytes& view = views[v];
    const unsigned char* bytes = nullptr;
    if (view.pieces.size() == 1) {
      bytes = reinterpret_cast<const unsigned char*>(view.pieces[0].first);
    } else {
      joined.clear();
      for (const auto& [piece, size] : view.pieces) joined.append(piece, size);
      bytes = reinterpret_cast<const unsigned char*>(joined.data());
    }
    // ATTRIBUTES mode: elements of 4 to 256 bytes, a multiple of 4 (every view posec writes).
    const std::size_t count = elements[v];
    const std::size_t stride = count == 0 ? 0 : view.size / count;
    std::string& encoded = out.pieces[v];
    encoded.resize(meshopt_encodeVertexBufferBound(count, stride));
    encoded.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(encoded.data()), encoded.size(), bytes, count,
                                              stride));
    (void)out.layout.add(encoded.data(), encoded.size(), 0, scratch);
    ordered_json extension = {{"buffer", 0},
                              {"byteOffset", scratch.back()["byteOffset"]},
                              {"byteLength", encoded.size()},
                              {"byteStride", stride},
                              {"count", count},
                              {"mode", "ATTRIBUTES"}};
    if (view.filter != nullptr) extension["filter"] = view.filter;
    ordered_json& json = data.views[v];
    json["buffer"] = 1;
    json["extensions"] = {{"EXT_meshopt_compression", std::move(extension)}};
  }
}

void quaternion_filter(const float* q, std::size_t count, int bits, std::int16_t* encoded, float* decoded) {
  meshopt_encodeFilterQuat(encoded, count, 8, bits, q);
  std::vector<std::int16_t> played(encoded, encoded + 4 * count);
  meshopt_decodeFilterQuat(played.data(), count, 8);
  // As a player reads a normalised short: c / 32767, at least -1.
  for (std::size_t k = 0; k < 4 * count; ++k) {
    decoded[k] = std::max(static_cast<float>(played[k] * (1.0 / 32767.0)), -1.0F);
  }
}

void exponential_filter(const float* v, std::size_t count, int width, double quantum, std::uint32_t* encoded,
                        float* decoded) {
  int q = 0;
  (void)std::frexp(quantum, &q);
  const auto w = static_cast<std::size_t>(width);
  for (std::size_t i = 0; i < count; ++i) {
    // The largest component's binary exponent e (|v| < 2^e; a zero's is 0, as meshoptimizer takes
    // it) and the quantum 2^(q−1): a mantissa of e − q + 2 bits (its sign included) makes the
    // vector's exponent q − 1. At most 23 bits, so that rounding up cannot overflow the 24-bit
    // mantissa.
    int largest = -1000;
    for (std::size_t k = 0; k < w; ++k) {
      int e = 0;
      (void)std::frexp(v[i * w + k], &e);
      largest = std::max(largest, e);
    }
    const int bits = std::clamp(largest - q + 2, 1, 23);
    meshopt_encodeFilterExp(encoded + i * w, 1, 4 * w, bits, v + i * w);
  }
  std::vector<std::uint32_t> played(encoded, encoded + w * count);
  meshopt_decodeFilterExp(played.data(), count, 4 * w);
  std::memcpy(decoded, played.data(), sizeof(float) * w * count);
}

ordered_json meshopt_buffers(ordered_json& doc, const CompressedBuffer& compressed, std::size_t uncompressed) {
  doc["extensionsUsed"] = ordered_json::array({"EXT_meshopt_compression"});
  doc["extensionsRequired"] = ordered_json::array({"EXT_meshopt_compression"});
  return ordered_json::array(
      {{{"byteLength", compressed.layout.size()}},
       {{"byteLength", uncompressed}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}}});
}

}  // namespace posec::gltf_write
