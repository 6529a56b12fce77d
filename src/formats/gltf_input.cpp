// The glTF reader's first pass (see gltf_input.hpp): GLB container, JSON syntax, and a check of the
// JSON against glTF 2.0 for every part posec reads and every value tinygltf 2.7 would reject or
// silently drop, each fault named by its JSON pointer; then the external buffers, read safely.
#include "formats/gltf_input.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>

#include "formats/json_document.hpp"
#include "formats/shown_text.hpp"
#include "posec/base/error.hpp"

namespace posec::gltf_input {

namespace {

using json::child;
using json::Json;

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

struct Glb {
  std::string_view json;
  std::size_t bin_at = 0;    // offset of the BIN chunk's data
  std::size_t bin_size = 0;  // 0: no BIN chunk
};

// The GLB header and chunks (glTF 2.0, section 4.4), each fault at its byte offset. Stricter than
// tinygltf where it reads past the chunk it was told of.
Glb read_glb(std::string_view bytes, const std::string& path) {
  auto fail = [&](std::size_t at, const std::string& message) {
    throw InputError(in_file(path, "GLB byte " + std::to_string(at) + ": " + message));
  };
  const std::size_t size = bytes.size();
  if (size < 12) fail(0, "the file has " + std::to_string(size) + " bytes, fewer than the 12 of a GLB header");
  if (bytes.substr(0, 4) != "glTF") fail(0, "a GLB starts with the magic \"glTF\", this one with \"" + shown(bytes.substr(0, 4)) + "\"");
  const std::uint32_t version = u32(bytes, 4);
  if (version != 2) fail(4, "GLB version " + std::to_string(version) + "; glTF 2.0 files say 2");
  const std::uint32_t length = u32(bytes, 8);
  if (length != size) {
    fail(8, "the header gives the file's length as " + std::to_string(length) + " bytes, but it has " +
                std::to_string(size));
  }
  if (size < 20) fail(12, "the file ends inside the header of the JSON chunk (bytes 12 to 19)");
  const std::uint32_t json_length = u32(bytes, 12);
  const std::uint32_t json_type = u32(bytes, 16);
  if (json_type != kChunkJson) {
    fail(16, "the first chunk must be of type JSON (" + hex32(kChunkJson) + "), got " + hex32(json_type));
  }
  if (json_length == 0) fail(12, "the JSON chunk is empty");
  if (json_length > size - 20) {
    fail(12, "the JSON chunk's length " + std::to_string(json_length) + " reaches byte " +
                 std::to_string(20 + static_cast<std::uint64_t>(json_length)) + ", past the end of the file (" +
                 std::to_string(size) + " bytes)");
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
                 std::to_string(at + 8 + static_cast<std::uint64_t>(bin_length)) + ", past the end of the file (" +
                 std::to_string(size) + " bytes)");
  }
  if (bin_length < 4 || bin_length % 4 != 0) {
    fail(at, "the BIN chunk's length " + std::to_string(bin_length) + " is not a positive multiple of 4");
  }
  glb.bin_at = at + 8;
  glb.bin_size = bin_length;
  return glb;
}

// Byte offset of LINE:COL (1-based) in `text`.
std::size_t offset_of(std::string_view text, std::size_t line, std::size_t column) {
  std::size_t at = 0;
  for (std::size_t l = 1; l < line && at < text.size(); ++at) {
    if (text[at] == '\n') ++l;
  }
  return std::min(text.size(), at + (column > 0 ? column - 1 : 0));
}

Json parse(std::string_view text, const std::string& path, bool binary) {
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

std::string describe(const Json& value) {
  if (value.is_number()) return shown(value.dump(), 40);
  if (value.is_string()) return "\"" + shown(value.get_ref<const std::string&>(), 40) + "\"";
  return json::type_name(value);
}

// tinygltf's urldecode ('+' is a space, "%XY" a byte whatever X and Y are), so that posec's callbacks
// are asked for the path under which they hold a file.
std::string tinygltf_decode(const std::string& uri) {
  auto hex = [](char c) -> unsigned {
    if (c >= '0' && c <= '9') return static_cast<unsigned>(c - '0');
    if (c >= 'a' && c <= 'f') return static_cast<unsigned>(c - 'a' + 10);
    if (c >= 'A' && c <= 'F') return static_cast<unsigned>(c - 'A' + 10);
    return 0;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && uri.size() > i + 2) {
      out += static_cast<char>((hex(uri[i + 1]) << 4) | hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// tinygltf's JoinPath.
std::string join(const std::string& base, const std::string& name) {
  if (base.empty()) return name;
  return base.back() == '/' ? base + name : base + "/" + name;
}

// A URI reference's path, %-decoded as RFC 3986 says ("%41" is "A"; a '%' not followed by two hex
// digits stays itself).
std::string uri_decode(std::string_view uri) {
  auto hex = [](char c) {
    return (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : (c >= 'A' && c <= 'F') ? c - 'A' + 10 : -1;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && hex(uri[i + 1]) >= 0 && hex(uri[i + 2]) >= 0) {
      out += static_cast<char>(hex(uri[i + 1]) * 16 + hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// The data URIs tinygltf decodes, and the bytes its base64 decoder makes of the rest: it stops at
// the first '=' or byte outside the alphabet.
const std::array<std::string_view, 7> kDataHeaders = {
    "data:application/octet-stream;base64,", "data:image/jpeg;base64,", "data:image/png;base64,",
    "data:image/bmp;base64,",  "data:image/gif;base64,", "data:text/plain;base64,",
    "data:application/gltf-buffer;base64,"};

std::optional<std::string_view> data_payload(std::string_view uri) {
  for (std::string_view header : kDataHeaders) {
    if (uri.starts_with(header)) return uri.substr(header.size());
  }
  return std::nullopt;
}

std::size_t base64_length(std::string_view payload) {
  std::size_t k = 0;
  auto in_alphabet = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' || c == '/';
  };
  while (k < payload.size() && in_alphabet(payload[k])) ++k;
  return k / 4 * 3 + (k % 4 > 1 ? k % 4 - 1 : 0);
}

class Checker {
 public:
  explicit Checker(json::Problems& p) : p_(p) {}

  static const Json* member(const Json& object, std::string_view key) {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  }

  // A top-level array (absent: nullptr).
  const Json* array(const Json& object, const std::string& pointer, std::string_view key, bool required) {
    const Json* v = member(object, key);
    if (v == nullptr) {
      if (required) p_.add(pointer, "missing required key \"" + std::string(key) + "\"");
      return nullptr;
    }
    if (!v->is_array()) {
      p_.add(child(pointer, key), "expected an array, got " + describe(*v));
      return nullptr;
    }
    return v;
  }

  bool object(const Json& value, const std::string& pointer) { return p_.expect_object(value, pointer); }

  std::optional<std::uint64_t> whole_value(const Json& v, const std::string& pointer, std::uint64_t min) {
    if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<std::int64_t>() >= 0)) {
      p_.add(pointer, "expected a whole number of at least " + std::to_string(min) + ", got " + describe(v));
      return std::nullopt;
    }
    const auto x = v.get<std::uint64_t>();
    if (x < min) {
      p_.add(pointer, "must be at least " + std::to_string(min) + ", got " + std::to_string(x));
      return std::nullopt;
    }
    return x;
  }

  std::optional<std::uint64_t> whole(const Json& object, const std::string& pointer, std::string_view key,
                                     bool required, std::uint64_t min = 0) {
    const Json* v = member(object, key);
    if (v == nullptr) {
      if (required) p_.add(pointer, "missing required key \"" + std::string(key) + "\"");
      return std::nullopt;
    }
    return whole_value(*v, child(pointer, key), min);
  }

  std::optional<std::size_t> index_value(const Json& v, const std::string& pointer, std::size_t count,
                                         const char* what) {
    const auto x = whole_value(v, pointer, 0);
    if (!x) return std::nullopt;
    if (*x >= count) {
      p_.add(pointer, std::string(what) + " " + std::to_string(*x) + " does not exist (the file has " +
                          std::to_string(count) + ")");
      return std::nullopt;
    }
    return static_cast<std::size_t>(*x);
  }

  std::optional<std::size_t> index(const Json& object, const std::string& pointer, std::string_view key,
                                   bool required, std::size_t count, const char* what) {
    const Json* v = member(object, key);
    if (v == nullptr) {
      if (required) p_.add(pointer, "missing required key \"" + std::string(key) + "\"");
      return std::nullopt;
    }
    return index_value(*v, child(pointer, key), count, what);
  }

  // An array of indices (absent: nullptr).
  const Json* indices(const Json& object, const std::string& pointer, std::string_view key, bool required,
                      std::size_t count, const char* what, bool non_empty = false) {
    const Json* v = array(object, pointer, key, required);
    if (v == nullptr) return nullptr;
    if (non_empty && v->empty()) p_.add(child(pointer, key), "must not be empty");
    for (std::size_t i = 0; i < v->size(); ++i) index_value((*v)[i], child(child(pointer, key), i), count, what);
    return v;
  }

  std::optional<std::string> string(const Json& object, const std::string& pointer, std::string_view key,
                                    bool required) {
    return p_.string_at(object, pointer, key, required);
  }

  // An array of numbers, of `count` (0: any number of them).
  void numbers(const Json& object, const std::string& pointer, std::string_view key, std::size_t count) {
    const Json* v = member(object, key);
    if (v == nullptr) return;
    const std::string at = child(pointer, key);
    if (count > 0) {
      (void)p_.numbers(*v, at, count);
      return;
    }
    if (!v->is_array()) {
      p_.add(at, "expected an array of numbers, got " + describe(*v));
      return;
    }
    for (std::size_t i = 0; i < v->size(); ++i) (void)p_.number((*v)[i], child(at, i));
  }

  void boolean(const Json& object, const std::string& pointer, std::string_view key) {
    const Json* v = member(object, key);
    if (v != nullptr && !v->is_boolean()) p_.add(child(pointer, key), "expected true or false, got " + describe(*v));
  }

  void add(const std::string& pointer, std::string message) { p_.add(pointer, std::move(message)); }

 private:
  json::Problems& p_;
};

struct PendingFile {
  std::size_t buffer;
  std::string name;  // %-decoded, relative, not climbing out
  std::string key;   // the path tinygltf asks for
  std::size_t length;
};

// A relative URI's file name, or why it is refused.
std::optional<std::string> external_name(const std::string& uri, std::string& why) {
  if (uri.empty()) {
    why = "an empty uri names no file";
    return std::nullopt;
  }
  std::size_t colon = 0;
  while (colon < uri.size() && (std::isalnum(static_cast<unsigned char>(uri[colon])) != 0 || uri[colon] == '+' ||
                                uri[colon] == '-' || uri[colon] == '.')) {
    ++colon;
  }
  if (colon > 0 && colon < uri.size() && uri[colon] == ':' && std::isalpha(static_cast<unsigned char>(uri[0])) != 0) {
    why = "\"" + shown(uri) + "\" is not a relative file name (it has the scheme \"" + shown(uri.substr(0, colon)) +
          ":\"); posec reads buffers only from files in the glTF file's folder, or from base64 data: URIs";
    return std::nullopt;
  }
  const std::string name = uri_decode(uri);
  if (name.find('\0') != std::string::npos) {
    why = "\"" + shown(uri) + "\" holds a NUL byte";
    return std::nullopt;
  }
  if (name.front() == '/') {
    why = "\"" + shown(uri) + "\" is an absolute path; posec reads buffers only from the glTF file's folder";
    return std::nullopt;
  }
  int depth = 0;
  for (std::size_t start = 0; start <= name.size();) {
    std::size_t end = name.find('/', start);
    if (end == std::string::npos) end = name.size();
    const std::string_view part = std::string_view(name).substr(start, end - start);
    if (part == "..") {
      if (--depth < 0) {
        why = "\"" + shown(uri) + "\" climbs out of the glTF file's folder; posec reads buffers only from inside it";
        return std::nullopt;
      }
    } else if (!part.empty() && part != ".") {
      ++depth;
    }
    start = end + 1;
  }
  return name;
}

}  // namespace

Prepared prepare(std::string_view bytes, const std::string& path) {
  Prepared prepared;
  const auto slash = path.find_last_of('/');
  prepared.base_dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  // A GLB by its magic, or by its name (so that a broken one is not read as JSON).
  const bool glb_name = path.size() >= 4 && (path.ends_with(".glb") || path.ends_with(".GLB"));
  prepared.binary = (bytes.size() >= 4 && bytes.substr(0, 4) == "glTF") || glb_name;
  Glb glb;
  if (prepared.binary) {
    glb = read_glb(bytes, path);
    prepared.json = glb.json;
  } else {
    prepared.json = bytes;
  }
  const Json doc = parse(prepared.json, path, prepared.binary);
  json::Problems problems(path);
  Checker c(problems);
  if (!doc.is_object()) {
    problems.add("", "a glTF document is a JSON object, not " + json::type_name(doc));
    problems.throw_if_any();
  }

  if (const Json* asset = Checker::member(doc, "asset"); asset == nullptr) {
    problems.add("", "missing required key \"asset\"");
  } else if (c.object(*asset, "/asset")) {
    const auto version = c.string(*asset, "/asset", "version", true);
    if (version && !version->starts_with("2.")) {
      problems.add("/asset/version", "glTF version \"" + shown(*version) + "\"; posec reads glTF 2.x");
    }
  }

  auto count = [&](const char* key) -> std::size_t {
    const Json* v = Checker::member(doc, key);
    return v != nullptr && v->is_array() ? v->size() : 0;
  };
  const std::size_t buffer_count = count("buffers");
  const std::size_t view_count = count("bufferViews");
  const std::size_t accessor_count = count("accessors");
  const std::size_t node_count = count("nodes");
  const std::size_t mesh_count = count("meshes");
  const std::size_t skin_count = count("skins");
  const std::size_t scene_count = count("scenes");
  const std::size_t camera_count = count("cameras");

  // Buffers.
  std::vector<std::uint64_t> buffer_length(buffer_count, 0);  // 0: not known good
  std::vector<PendingFile> pending;
  if (const Json* buffers = c.array(doc, "", "buffers", false)) {
    for (std::size_t i = 0; i < buffers->size(); ++i) {
      const Json& b = (*buffers)[i];
      const std::string at = child("/buffers", i);
      if (!c.object(b, at)) continue;
      const auto length = c.whole(b, at, "byteLength", true, 1);
      const auto uri = c.string(b, at, "uri", false);
      if (!length) continue;
      if (!uri) {
        if (Checker::member(b, "uri") != nullptr) continue;  // mistyped: reported
        if (!prepared.binary || i != 0) {
          problems.add(at, prepared.binary ? "only the first buffer of a GLB may leave out \"uri\""
                                           : "missing required key \"uri\" (only a GLB's first buffer may leave it out)");
        } else if (glb.bin_size == 0) {
          problems.add(at, "this buffer has no uri, so its bytes are the GLB's BIN chunk, but the file has none");
        } else if (*length > glb.bin_size) {
          problems.add(at + "/byteLength", "byteLength " + std::to_string(*length) + " is more than the " +
                                               std::to_string(glb.bin_size) + " bytes of the GLB's BIN chunk (at byte " +
                                               std::to_string(glb.bin_at) + ")");
        } else {
          buffer_length[i] = *length;
        }
        continue;
      }
      if (uri->starts_with("data:")) {
        const auto payload = data_payload(*uri);
        if (!payload || uri->starts_with("data:image/")) {
          problems.add(at + "/uri", "a buffer's data URI must start \"data:application/octet-stream;base64,\" or "
                                    "\"data:application/gltf-buffer;base64,\"");
        } else if (const std::size_t n = base64_length(*payload); n != *length) {
          problems.add(at + "/byteLength", "byteLength " + std::to_string(*length) + ", but the buffer's data URI holds " +
                                               std::to_string(n) + " bytes");
        } else {
          buffer_length[i] = *length;
        }
        continue;
      }
      std::string why;
      const auto name = external_name(*uri, why);
      if (!name) {
        problems.add(at + "/uri", why);
        continue;
      }
      pending.push_back({i, *name, join(prepared.base_dir, tinygltf_decode(*uri)), static_cast<std::size_t>(*length)});
      buffer_length[i] = *length;
    }
  }

  // Buffer views: inside their buffers.
  std::vector<bool> view_ok(view_count, false);
  if (const Json* views = c.array(doc, "", "bufferViews", false)) {
    for (std::size_t i = 0; i < views->size(); ++i) {
      const Json& v = (*views)[i];
      const std::string at = child("/bufferViews", i);
      if (!c.object(v, at)) continue;
      const auto buffer = c.index(v, at, "buffer", true, buffer_count, "buffer");
      const auto offset = c.whole(v, at, "byteOffset", false);
      const auto length = c.whole(v, at, "byteLength", true, 1);
      if (const auto stride = c.whole(v, at, "byteStride", false); stride && (*stride < 4 || *stride > 252 || *stride % 4 != 0)) {
        problems.add(at + "/byteStride", "byteStride " + std::to_string(*stride) + " is not a multiple of 4 from 4 to 252");
      }
      if (!buffer || !length || buffer_length[*buffer] == 0) continue;
      if (Checker::member(v, "byteOffset") != nullptr && !offset) continue;
      const std::uint64_t start = offset.value_or(0);
      const std::uint64_t size = buffer_length[*buffer];
      if (start >= size || *length > size - start) {
        // The offset is at fault when the view would fit from byte 0, else its length.
        problems.add(at + (*length <= size ? "/byteOffset" : "/byteLength"),
                     "buffer view " + std::to_string(i) + " reaches byte " +
                         (start > UINT64_MAX - *length ? std::string("past 2^64") : std::to_string(start + *length)) +
                         " of buffer " + std::to_string(*buffer) + ", which has " + std::to_string(size) + " bytes");
        continue;
      }
      view_ok[i] = true;
    }
  }

  // Accessors.
  std::vector<bool> accessor_has_view(accessor_count, false);
  if (const Json* accessors = c.array(doc, "", "accessors", false)) {
    static const std::vector<std::string> kTypes = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
    for (std::size_t i = 0; i < accessors->size(); ++i) {
      const Json& a = (*accessors)[i];
      const std::string at = child("/accessors", i);
      if (!c.object(a, at)) continue;
      accessor_has_view[i] = c.index(a, at, "bufferView", false, view_count, "buffer view").has_value();
      (void)c.whole(a, at, "byteOffset", false);
      if (const auto type = c.whole(a, at, "componentType", true)) {
        if (*type != 5120 && *type != 5121 && *type != 5122 && *type != 5123 && *type != 5125 && *type != 5126) {
          problems.add(at + "/componentType", "unknown componentType " + std::to_string(*type) +
                                                  "; glTF has 5120, 5121, 5122, 5123, 5125 and 5126");
        }
      }
      (void)c.whole(a, at, "count", true, 1);
      if (const auto type = c.string(a, at, "type", true); type && std::find(kTypes.begin(), kTypes.end(), *type) == kTypes.end()) {
        problems.add(at + "/type", "unknown accessor type \"" + shown(*type) + "\"; glTF has SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 and MAT4");
      }
      c.boolean(a, at, "normalized");
      if (const Json* sparse = Checker::member(a, "sparse")) {
        const std::string sat = at + "/sparse";
        if (c.object(*sparse, sat)) {
          (void)c.whole(*sparse, sat, "count", true, 1);
          for (const char* part : {"indices", "values"}) {
            const Json* o = Checker::member(*sparse, part);
            if (o == nullptr) {
              problems.add(sat, "missing required key \"" + std::string(part) + "\"");
            } else if (c.object(*o, child(sat, part))) {
              (void)c.index(*o, child(sat, part), "bufferView", true, view_count, "buffer view");
              (void)c.whole(*o, child(sat, part), "byteOffset", false);
              if (std::string_view(part) == "indices") (void)c.whole(*o, child(sat, part), "componentType", true);
            }
          }
        }
      }
    }
  }

  // Meshes: only what tinygltf rejects (their indices' accessors).
  if (const Json* meshes = c.array(doc, "", "meshes", false)) {
    for (std::size_t i = 0; i < meshes->size(); ++i) {
      const std::string at = child("/meshes", i);
      if (!c.object((*meshes)[i], at)) continue;
      const Json* primitives = Checker::member((*meshes)[i], "primitives");
      if (primitives == nullptr || !primitives->is_array()) continue;
      for (std::size_t k = 0; k < primitives->size(); ++k) {
        const Json& prim = (*primitives)[k];
        const std::string pat = child(child(at, "primitives"), k);
        if (!prim.is_object()) continue;
        if (const auto indices = c.index(prim, pat, "indices", false, accessor_count, "accessor");
            indices && !accessor_has_view[*indices]) {
          problems.add(pat + "/indices", "accessor " + std::to_string(*indices) + " has no buffer view, which mesh indices need");
        }
      }
    }
  }

  // Nodes.
  if (const Json* nodes = c.array(doc, "", "nodes", false)) {
    for (std::size_t i = 0; i < nodes->size(); ++i) {
      const Json& n = (*nodes)[i];
      const std::string at = child("/nodes", i);
      if (!c.object(n, at)) continue;
      (void)c.string(n, at, "name", false);
      c.indices(n, at, "children", false, node_count, "node");
      c.numbers(n, at, "matrix", 16);
      c.numbers(n, at, "translation", 3);
      c.numbers(n, at, "rotation", 4);
      c.numbers(n, at, "scale", 3);
      c.numbers(n, at, "weights", 0);
      (void)c.index(n, at, "mesh", false, mesh_count, "mesh");
      (void)c.index(n, at, "skin", false, skin_count, "skin");
      (void)c.index(n, at, "camera", false, camera_count, "camera");
      if (Checker::member(n, "matrix") != nullptr) {
        for (const char* trs : {"translation", "rotation", "scale"}) {
          if (Checker::member(n, trs) != nullptr) {
            problems.add(at + "/" + trs, "a node has a matrix or translation, rotation and scale, not both");
            break;
          }
        }
      }
    }
  }

  if (const Json* scenes = c.array(doc, "", "scenes", false)) {
    for (std::size_t i = 0; i < scenes->size(); ++i) {
      const std::string at = child("/scenes", i);
      if (c.object((*scenes)[i], at)) c.indices((*scenes)[i], at, "nodes", false, node_count, "node");
    }
  }
  (void)c.index(doc, "", "scene", false, scene_count, "scene");

  if (const Json* skins = c.array(doc, "", "skins", false)) {
    for (std::size_t i = 0; i < skins->size(); ++i) {
      const Json& s = (*skins)[i];
      const std::string at = child("/skins", i);
      if (!c.object(s, at)) continue;
      c.indices(s, at, "joints", true, node_count, "node", true);
      (void)c.index(s, at, "inverseBindMatrices", false, accessor_count, "accessor");
      (void)c.index(s, at, "skeleton", false, node_count, "node");
    }
  }

  // Animations.
  if (const Json* animations = c.array(doc, "", "animations", false)) {
    prepared.channels.resize(animations->size());
    for (std::size_t a = 0; a < animations->size(); ++a) {
      const Json& anim = (*animations)[a];
      const std::string at = child("/animations", a);
      if (!c.object(anim, at)) continue;
      (void)c.string(anim, at, "name", false);
      const Json* samplers = c.array(anim, at, "samplers", true);
      const std::size_t sampler_count = samplers != nullptr ? samplers->size() : 0;
      if (samplers != nullptr) {
        if (samplers->empty()) problems.add(at + "/samplers", "must not be empty");
        for (std::size_t s = 0; s < samplers->size(); ++s) {
          const Json& sampler = (*samplers)[s];
          const std::string sat = child(at + "/samplers", s);
          if (!c.object(sampler, sat)) continue;
          (void)c.index(sampler, sat, "input", true, accessor_count, "accessor");
          (void)c.index(sampler, sat, "output", true, accessor_count, "accessor");
          const auto interpolation = c.string(sampler, sat, "interpolation", false);
          if (interpolation && *interpolation != "LINEAR" && *interpolation != "STEP" && *interpolation != "CUBICSPLINE") {
            problems.add(sat + "/interpolation", "unknown interpolation \"" + shown(*interpolation) +
                                                     "\"; glTF has LINEAR, STEP and CUBICSPLINE");
          }
        }
      }
      const Json* channels = c.array(anim, at, "channels", true);
      if (channels == nullptr) continue;
      if (channels->empty()) problems.add(at + "/channels", "must not be empty");
      for (std::size_t k = 0; k < channels->size(); ++k) {
        const Json& channel = (*channels)[k];
        const std::string cat = child(at + "/channels", k);
        if (!c.object(channel, cat)) continue;
        (void)c.index(channel, cat, "sampler", true, sampler_count, "sampler");
        const Json* target = Checker::member(channel, "target");
        if (target == nullptr) {
          problems.add(cat, "missing required key \"target\"");
          continue;
        }
        if (!c.object(*target, cat + "/target")) continue;
        (void)c.index(*target, cat + "/target", "node", false, node_count, "node");
        (void)c.string(*target, cat + "/target", "path", true);
        if (Checker::member(*target, "node") != nullptr) prepared.channels[a].push_back(k);
      }
    }
  }

  // The rest posec does not read: only what tinygltf would reject, so that it does not.
  if (const Json* materials = c.array(doc, "", "materials", false)) {
    for (std::size_t i = 0; i < materials->size(); ++i) {
      const std::string at = child("/materials", i);
      if (c.object((*materials)[i], at)) c.numbers((*materials)[i], at, "emissiveFactor", 3);
    }
  }
  if (const Json* images = c.array(doc, "", "images", false)) {
    for (std::size_t i = 0; i < images->size(); ++i) {
      const Json& image = (*images)[i];
      const std::string at = child("/images", i);
      if (!c.object(image, at)) continue;
      const bool has_view = Checker::member(image, "bufferView") != nullptr;
      const bool has_uri = Checker::member(image, "uri") != nullptr;
      if (has_view == has_uri) {
        problems.add(at, has_view ? "an image has a bufferView or a uri, not both" : "an image needs a bufferView or a uri");
        continue;
      }
      if (has_view) {
        if (const auto view = c.index(image, at, "bufferView", true, view_count, "buffer view"); view && !view_ok[*view]) {
          problems.add(at + "/bufferView", "buffer view " + std::to_string(*view) + " is not usable");
        }
        continue;
      }
      const auto uri = c.string(image, at, "uri", true);
      if (!uri) continue;
      if (uri->empty()) {
        problems.add(at + "/uri", "an empty uri names no image");
      } else if (const auto payload = data_payload(*uri)) {
        if (base64_length(*payload) == 0) problems.add(at + "/uri", "the data URI holds no bytes");
      } else {
        prepared.images.insert(join(prepared.base_dir, tinygltf_decode(*uri)));  // never read
      }
    }
  }
  for (const char* key : {"textures", "samplers"}) {
    if (const Json* list = c.array(doc, "", key, false)) {
      for (std::size_t i = 0; i < list->size(); ++i) (void)c.object((*list)[i], child(child("", key), i));
    }
  }
  if (const Json* cameras = c.array(doc, "", "cameras", false)) {
    for (std::size_t i = 0; i < cameras->size(); ++i) {
      const Json& camera = (*cameras)[i];
      const std::string at = child("/cameras", i);
      if (!c.object(camera, at)) continue;
      const auto type = c.string(camera, at, "type", true);
      if (!type) continue;
      if (*type != "perspective" && *type != "orthographic") {
        problems.add(at + "/type", "unknown camera type \"" + shown(*type) + "\"; glTF has perspective and orthographic");
        continue;
      }
      const Json* params = Checker::member(camera, *type);
      if (params == nullptr) {
        problems.add(at, "missing required key \"" + *type + "\"");
      } else if (c.object(*params, child(at, *type))) {
        const std::vector<const char*> keys = *type == "perspective" ? std::vector<const char*>{"yfov", "znear"}
                                                                     : std::vector<const char*>{"xmag", "ymag", "zfar", "znear"};
        for (const char* key : keys) (void)problems.number_at(*params, child(at, *type), key, true);
      }
    }
  }
  if (const Json* extensions = Checker::member(doc, "extensions"); extensions != nullptr && extensions->is_object()) {
    const Json* lights_ext = Checker::member(*extensions, "KHR_lights_punctual");
    const Json* lights = lights_ext != nullptr && lights_ext->is_object() ? Checker::member(*lights_ext, "lights") : nullptr;
    if (lights != nullptr && lights->is_array()) {
      for (std::size_t i = 0; i < lights->size(); ++i) {
        const Json& light = (*lights)[i];
        const std::string at = child("/extensions/KHR_lights_punctual/lights", i);
        if (!c.object(light, at)) continue;
        const auto type = c.string(light, at, "type", true);
        if (type && *type == "spot") {
          const Json* spot = Checker::member(light, "spot");
          if (spot == nullptr) {
            problems.add(at, "missing required key \"spot\"");
          } else {
            (void)c.object(*spot, at + "/spot");
          }
        }
      }
    }
  }
  problems.throw_if_any();

  // External buffer files, once everything else is known to be good.
  const BufferFileReader reader = buffer_file_reader();
  for (const PendingFile& file : pending) {
    std::vector<unsigned char> data;
    if (auto why = reader(prepared.base_dir, file.name, file.length, data)) {
      throw InputError(at_pointer(path, "/buffers/" + std::to_string(file.buffer) + "/uri", *why));
    }
    prepared.files[file.key].push_back(std::move(data));
    prepared.external_files.push_back(join(prepared.base_dir, file.name));
  }
  return prepared;
}

}  // namespace posec::gltf_input
