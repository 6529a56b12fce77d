// The glTF writer's container (gltf_write_document.hpp): accessors over one buffer, and the JSON
// and binary data written in one pass, as GLB chunks or as a .gltf with its buffer beside it or in it.
#include "formats/gltf_write_document.hpp"

#include <cstdint>

#include "formats/gltf_meshopt.hpp"
#include "posec/formats/output_file.hpp"

namespace posec::gltf_write {

namespace {

std::string base64(std::string_view bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void append_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

std::string stem_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

// GLB: the header, the JSON chunk (padded with spaces) and the BIN chunk.
void write_glb(const std::string& path, ordered_json& doc, const BinaryLayout& layout, ordered_json buffers) {
  const std::size_t bin_size = layout.size();
  doc["buffers"] = std::move(buffers);
  std::string json = doc.dump();
  while (json.size() % 4 != 0) json += ' ';
  std::string header = "glTF";
  append_u32(header, 2);
  append_u32(header, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin_size));
  append_u32(header, static_cast<std::uint32_t>(json.size()));
  header += "JSON";
  OutputFile out(path);
  out.write(header);
  out.write(json);
  std::string bin_header;
  append_u32(bin_header, static_cast<std::uint32_t>(bin_size));
  bin_header += std::string("BIN\0", 4);
  out.write(bin_header);
  layout.write([&](std::string_view bytes) { out.write(bytes); });
  out.commit();
}

// A .gltf whose buffer is a base64 data URI.
void write_embedded(const std::string& path, ordered_json& doc, const BinaryLayout& layout, ordered_json buffers) {
  std::string bin;
  bin.reserve(layout.size());
  layout.write([&](std::string_view bytes) { bin.append(bytes); });
  buffers[0]["uri"] = "data:application/octet-stream;base64," + base64(bin);
  doc["buffers"] = std::move(buffers);
  OutputFile out(path);
  out.write(doc.dump(1) + "\n");
  out.commit();
}

// A .gltf and `<stem>.bin` beside it, both committed only once both are written.
void write_with_bin(const std::string& path, ordered_json& doc, const BinaryLayout& layout, ordered_json buffers) {
  const std::string bin_name = stem_of(path) + ".bin";
  const auto slash = path.find_last_of('/');
  const std::string bin_path = slash == std::string::npos ? bin_name : path.substr(0, slash + 1) + bin_name;
  buffers[0]["uri"] = bin_name;
  doc["buffers"] = std::move(buffers);
  OutputFile bin(bin_path);
  layout.write([&](std::string_view bytes) { bin.write(bytes); });
  OutputFile out(path);
  out.write(doc.dump(1) + "\n");
  bin.commit();
  out.commit();
}

}  // namespace

namespace {

ordered_json accessor_json(int view, std::size_t offset, const AccessorFormat& format, std::size_t count,
                           const std::vector<float>* min, const std::vector<float>* max) {
  ordered_json accessor = {{"bufferView", view}};
  if (offset != 0) accessor["byteOffset"] = offset;
  accessor["componentType"] = format.component;
  accessor["count"] = count;
  accessor["type"] = format.type;
  if (format.normalized) accessor["normalized"] = true;
  if (min != nullptr) {
    accessor["min"] = ordered_json::array();
    accessor["max"] = ordered_json::array();
    for (float v : *min) accessor["min"].push_back(static_cast<double>(v));
    for (float v : *max) accessor["max"].push_back(static_cast<double>(v));
  }
  return accessor;
}

}  // namespace

int BinaryData::add_accessor(const void* data, std::size_t bytes, int target, int component, std::size_t count,
                             const char* type, const std::vector<float>* min, const std::vector<float>* max,
                             bool normalized) {
  const int view = layout.add(data, bytes, target, views);
  accessors.push_back(accessor_json(view, 0, {component, type, normalized}, count, min, max));
  return static_cast<int>(accessors.size()) - 1;
}

int BinaryData::add_pending_accessor(std::size_t offset, const AccessorFormat& format, std::size_t count,
                                     const std::vector<float>* min, const std::vector<float>* max) {
  accessors.push_back(accessor_json(-1, offset, format, count, min, max));
  return static_cast<int>(accessors.size()) - 1;
}

int SharedView::add(BinaryData& data, const void* bytes, std::size_t size, const AccessorFormat& format,
                    std::size_t count, const std::vector<float>* min, const std::vector<float>* max) {
  const int accessor = data.add_pending_accessor(bytes_.size, format, count, min, max);
  bytes_.pieces.push_back({static_cast<const char*>(bytes), size});
  bytes_.size += size;
  accessors_.push_back(accessor);
  return accessor;
}

void SharedView::close(BinaryData& data) {
  if (accessors_.empty()) return;
  const int view = data.layout.add(std::move(bytes_), 0, data.views);
  for (const int a : accessors_) data.accessors[static_cast<std::size_t>(a)]["bufferView"] = view;
  accessors_.clear();
}

void write_document(const std::string& path, ordered_json doc, BinaryData& data, const GltfWriteOptions& options) {
  CompressedBuffer compressed;
  ordered_json buffers = ordered_json::array({{{"byteLength", data.layout.size()}}});
  if (options.meshopt) {
    compress_views(data, compressed);
    buffers = meshopt_buffers(doc, compressed, data.layout.size());
  }
  const BinaryLayout& layout = options.meshopt ? compressed.layout : data.layout;
  doc["accessors"] = std::move(data.accessors);
  doc["bufferViews"] = std::move(data.views);
  if (options.binary) {
    write_glb(path, doc, layout, std::move(buffers));
  } else if (options.buffers == GltfBuffers::Embed) {
    write_embedded(path, doc, layout, std::move(buffers));
  } else {
    write_with_bin(path, doc, layout, std::move(buffers));
  }
}

}  // namespace posec::gltf_write
