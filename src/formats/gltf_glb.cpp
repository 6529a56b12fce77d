// The glTF reader's container (gltf_glb.hpp): GLB chunks and the JSON text.
#include "formats/gltf_glb.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "formats/shown_text.hpp"
#include "posec/base/error.hpp"

namespace posec::gltf_input {

namespace {

constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::uint32_t u32(std::string_view bytes, std::size_t at) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 2])) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 3])) << 24;
}

std::string hex32(std::uint32_t v) {
  static const char* digits = "0123456789ABCDEF";
  std::string out = "0x";
  for (int shift = 28; shift >= 0; shift -= 4) out += digits[(v >> shift) & 15];
  return out;
}

// Byte offset of LINE:COL (1-based) in `text`.
std::size_t offset_of(std::string_view text, std::size_t line, std::size_t column) {
  std::size_t at = 0;
  for (std::size_t l = 1; l < line && at < text.size(); ++at) {
    if (text[at] == '\n') ++l;
  }
  return std::min(text.size(), at + (column > 0 ? column - 1 : 0));
}

}  // namespace

// Stricter than tinygltf 2.7 was where it read past the chunk it was told of.
Glb read_glb(std::string_view bytes, const std::string& path, const Warnings& warnings) {
  auto fail = [&](std::size_t at, const std::string& message) {
    throw InputError(in_file(path, "GLB byte " + std::to_string(at) + ": " + message));
  };
  const std::size_t file_size = bytes.size();
  std::size_t size = file_size;
  if (size < 12) fail(0, "the file has " + std::to_string(size) + " bytes, fewer than the 12 of a GLB header");
  if (bytes.substr(0, 4) != "glTF") fail(0, "a GLB starts with the magic \"glTF\", this one with \"" + shown(bytes.substr(0, 4)) + "\"");
  const std::uint32_t version = u32(bytes, 4);
  if (version != 2) fail(4, "GLB version " + std::to_string(version) + "; glTF 2.0 files say 2");
  const std::uint32_t length = u32(bytes, 8);
  if (length > size || length < 12) {
    fail(8, "the header gives the file's length as " + std::to_string(length) + " bytes, but it has " +
                std::to_string(size));
  }
  // Bytes after the GLB the header describes belong to no chunk (glTF's validator warns of them).
  if (length < size) {
    warnings(path + ": GLB byte " + std::to_string(length) + ": " + std::to_string(size - length) +
             (size - length == 1 ? " byte" : " bytes") + " after the length the header gives (" + std::to_string(length) + "), not read");
    size = length;
    bytes = bytes.substr(0, length);
  }
  if (size < 20) fail(12, "the file ends inside the header of the JSON chunk (bytes 12 to 19)");
  const std::uint32_t json_length = u32(bytes, 12);
  const std::uint32_t json_type = u32(bytes, 16);
  if (json_type != kChunkJson) {
    fail(16, "the first chunk must be of type JSON (" + hex32(kChunkJson) + "), got " + hex32(json_type));
  }
  if (json_length == 0) fail(12, "the JSON chunk is empty");
  const std::string end_of = size < file_size ? "past the end of the GLB (" + std::to_string(size) +
                                                    " bytes, the length its header gives; the file has " +
                                                    std::to_string(file_size) + ")"
                                              : "past the end of the file (" + std::to_string(size) + " bytes)";
  if (json_length > size - 20) {
    fail(12, "the JSON chunk's length " + std::to_string(json_length) + " reaches byte " +
                 std::to_string(20 + static_cast<std::uint64_t>(json_length)) + ", " + end_of);
  }
  Glb glb;
  glb.json = bytes.substr(20, json_length);
  const std::size_t at = 20 + static_cast<std::size_t>(json_length);
  if (at == size) return glb;
  if (size - at < 8) fail(at, "the file ends inside the header of the second chunk");
  const std::uint32_t bin_length = u32(bytes, at);
  const std::uint32_t bin_type = u32(bytes, at + 4);
  if (bin_type != kChunkBin) {
    fail(at + 4, "the second chunk must be of type BIN (" + hex32(kChunkBin) + "), got " + hex32(bin_type));
  }
  if (bin_length > size - at - 8) {
    fail(at, "the BIN chunk's length " + std::to_string(bin_length) + " reaches byte " +
                 std::to_string(at + 8 + static_cast<std::uint64_t>(bin_length)) + ", " + end_of);
  }
  if (bin_length < 4 || bin_length % 4 != 0) {
    fail(at, "the BIN chunk's length " + std::to_string(bin_length) + " is not a positive multiple of 4");
  }
  glb.bin_at = at + 8;
  glb.bin_size = bin_length;
  return glb;
}

json::Json parse_json(std::string_view text, const std::string& path, bool binary) {
  try {
    return json::parse_document(text, path);
  } catch (const InputError& error) {
    if (!binary) throw;
    // In a GLB, a line and column of the JSON chunk are named with the byte of the file.
    std::vector<Diagnostic> out;
    for (const Diagnostic& d : error.diagnostics()) {
      if (d.line == 0) {
        out.push_back(d);
        continue;
      }
      out.push_back(in_file(d.file, "GLB byte " + std::to_string(20 + offset_of(text, d.line, d.column)) +
                                        " (JSON chunk line " + std::to_string(d.line) + ", column " +
                                        std::to_string(d.column) + "): " + d.message));
    }
    throw InputError(std::move(out));
  }
}

}  // namespace posec::gltf_input
