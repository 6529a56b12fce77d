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

// One buffer view's bytes: pieces kept alive by their owners until written, one after another.
struct ViewBytes {
  std::vector<std::pair<const char*, std::size_t>> pieces;
  std::size_t size = 0;
  // EXT_meshopt_compression's filter the pieces are encoded for ("QUATERNION", "EXPONENTIAL"), or
  // null: the pieces are the accessors' own bytes.
  const char* filter = nullptr;
};

// Binary data: views appended in order, each padded to 4 bytes; bufferViews point into it.
class BinaryLayout {
 public:
  // Registers `bytes` (kept alive by the caller until written) and returns its bufferView index.
  int add(const void* data, std::size_t bytes, int target, ordered_json& views) {
    ViewBytes view;
    view.pieces.push_back({static_cast<const char*>(data), bytes});
    view.size = bytes;
    return add(std::move(view), target, views);
  }
  // A view of several pieces, each a multiple of 4 bytes so that no padding comes between them.
  int add(ViewBytes view, int target, ordered_json& views) {
    ordered_json json = {{"buffer", 0}, {"byteOffset", size_}, {"byteLength", view.size}};
    if (target != 0) json["target"] = target;
    views.push_back(std::move(json));
    size_ += (view.size + 3) & ~std::size_t{3};
    views_.push_back(std::move(view));
    return static_cast<int>(views.size()) - 1;
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  // Each bufferView's bytes, in order.
  [[nodiscard]] const std::vector<ViewBytes>& views() const { return views_; }
  template <typename Sink>
  void write(Sink&& sink) const {
    static const char zeros[4] = {0, 0, 0, 0};
    for (const ViewBytes& view : views_) {
      for (const auto& [data, bytes] : view.pieces) sink(std::string_view(data, bytes));
      const std::size_t pad = ((view.size + 3) & ~std::size_t{3}) - view.size;
      if (pad != 0) sink(std::string_view(zeros, pad));
    }
  }

 private:
  std::vector<ViewBytes> views_;
  std::size_t size_ = 0;
};

// How an accessor reads its elements.
struct AccessorFormat {
  int component = kFloat;
  const char* type = "SCALAR";
  bool normalized = false;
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
  // An accessor at `offset` bytes into a view that is added later (SharedView::close).
  int add_pending_accessor(std::size_t offset, const AccessorFormat& format, std::size_t count,
                           const std::vector<float>* min, const std::vector<float>* max);
};

// Accessors that share one bufferView, their elements one after another (all a multiple of 4
// bytes): a reduced animation's inputs, or its outputs of one format. Fewer views make a smaller
// JSON, and one meshopt stream compresses better than many short ones.
class SharedView {
 public:
  explicit SharedView(const char* filter = nullptr) { bytes_.filter = filter; }
  // Returns the accessor's index; `data` stays alive until written.
  int add(BinaryData& data, const void* bytes, std::size_t size, const AccessorFormat& format, std::size_t count,
          const std::vector<float>* min = nullptr, const std::vector<float>* max = nullptr);
  // Adds the view (if any accessor is over it) and points its accessors at it.
  void close(BinaryData& data);

 private:
  ViewBytes bytes_;
  std::vector<int> accessors_;
};

// Adds "accessors", "bufferViews" and "buffers" to `doc` and writes it to `path` as `options` say
// (GLB; or .gltf with `<stem>.bin` beside it, or with the buffer as a data URI).
void write_document(const std::string& path, ordered_json doc, BinaryData& data, const GltfWriteOptions& options);

}  // namespace posec::gltf_write
