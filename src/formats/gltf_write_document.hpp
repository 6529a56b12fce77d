// The glTF writer's document: binary data laid out in buffer views with accessors that name it,
// and the finished JSON written as a GLB, or as a .gltf with a .bin beside it or a data URI.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "posec/formats/gltf.hpp"

namespace posec::gltf_write {

using nlohmann::ordered_json;

constexpr int kFloat = 5126;
constexpr int kByte = 5120;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// Binary data: pieces appended in order, each padded to 4 bytes; bufferViews point into it.
class BinaryLayout {
 public:
  // Registers `bytes` (kept alive by the caller until written) and returns its bufferView index.
  int add(const void* data, std::size_t bytes, int target, ordered_json& views) {
    ordered_json view = {{"buffer", 0}, {"byteOffset", size_}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    views.push_back(std::move(view));
    pieces_.push_back({static_cast<const char*>(data), bytes});
    size_ += (bytes + 3) & ~std::size_t{3};
    return static_cast<int>(views.size()) - 1;
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  // Each piece, in order: a buffer view's bytes.
  [[nodiscard]] const std::vector<std::pair<const char*, std::size_t>>& pieces() const { return pieces_; }
  template <typename Sink>
  void write(Sink&& sink) const {
    static const char zeros[4] = {0, 0, 0, 0};
    for (const auto& [data, bytes] : pieces_) {
      sink(std::string_view(data, bytes));
      const std::size_t pad = ((bytes + 3) & ~std::size_t{3}) - bytes;
      if (pad != 0) sink(std::string_view(zeros, pad));
    }
  }

 private:
  std::vector<std::pair<const char*, std::size_t>> pieces_;
  std::size_t size_ = 0;
};

// The one buffer of a written glTF, its bufferViews and their accessors, in the order added.
struct BinaryData {
  BinaryLayout layout;
  ordered_json views = ordered_json::array();
  ordered_json accessors = ordered_json::array();

  // A bufferView of `bytes` at `data` (kept alive by the caller until written) and an accessor of
  // `count` elements over it; returns the accessor's index. `min` and `max`, when given, are
  // written as the accessor's bounds.
  int add_accessor(const void* data, std::size_t bytes, int target, int component, std::size_t count,
                   const char* type, const std::vector<float>* min = nullptr, const std::vector<float>* max = nullptr,
                   bool normalized = false);
};

// Adds "accessors", "bufferViews" and "buffers" to `doc` and writes it to `path` as `options` say
// (GLB; or .gltf with `<stem>.bin` beside it, or with the buffer as a data URI).
void write_document(const std::string& path, ordered_json doc, BinaryData& data, const GltfWriteOptions& options);

}  // namespace posec::gltf_write
