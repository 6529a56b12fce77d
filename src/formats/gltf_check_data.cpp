// The glTF reader's checks of the document's data (gltf_checks.hpp): asset, buffers and where their
// bytes are, buffer views inside their buffers, accessors.
#include <algorithm>

#include "formats/gltf_checks.hpp"
#include "formats/gltf_uri.hpp"

namespace posec::gltf_input {

namespace {

// A buffer without "uri": only a GLB's first, whose bytes are the BIN chunk.
void check_chunk_buffer(std::size_t i, std::uint64_t length, bool binary, const Glb& glb, const std::string& at,
                        BufferSource& source, Checker& c) {
  if (!binary || i != 0) {
    c.add(at, binary ? "only the first buffer of a GLB may leave out \"uri\""
                     : "missing required key \"uri\" (only a GLB's first buffer may leave it out)");
  } else if (glb.bin_size == 0) {
    c.add(at, "this buffer has no uri, so its bytes are the GLB's BIN chunk, but the file has none");
  } else if (length > glb.bin_size) {
    c.add(at + "/byteLength", "byteLength " + std::to_string(length) + " is more than the " +
                                  std::to_string(glb.bin_size) + " bytes of the GLB's BIN chunk (at byte " +
                                  std::to_string(glb.bin_at) + ")");
  } else {
    source.kind = BufferSource::Kind::GlbChunk;
    source.length = length;
  }
}

// A buffer whose "uri" is a data URI: a buffer's kind, holding byteLength bytes.
void check_data_buffer(std::string_view uri, std::uint64_t length, const std::string& at, BufferSource& source,
                       Checker& c) {
  const auto payload = data_payload(uri);
  if (!payload || uri.starts_with("data:image/")) {
    c.add(at + "/uri", "a buffer's data URI must start \"data:application/octet-stream;base64,\" or "
                       "\"data:application/gltf-buffer;base64,\"");
  } else if (const std::size_t n = base64_length(*payload); n != length) {
    c.add(at + "/byteLength",
          "byteLength " + std::to_string(length) + ", but the buffer's data URI holds " + std::to_string(n) + " bytes");
  } else {
    source.kind = BufferSource::Kind::DataUri;
    source.length = length;
    source.payload = *payload;
  }
}

bool is_meshopt_fallback(const Json& buffer) {
  const Json* extensions = Checker::member(buffer, "extensions");
  const Json* ext = extensions != nullptr && extensions->is_object() ? Checker::member(*extensions, "EXT_meshopt_compression") : nullptr;
  const Json* fallback = ext != nullptr && ext->is_object() ? Checker::member(*ext, "fallback") : nullptr;
  return fallback != nullptr && fallback->is_boolean() && fallback->get<bool>();
}

// A view's EXT_meshopt_compression: its compressed bytes inside a buffer that has bytes, a mode and
// filter meshoptimizer decodes, and count × byteStride the view's byteLength.
void check_meshopt_view(const Json& ext, const std::string& at, std::uint64_t view_length, const Counts& counts,
                        const std::vector<BufferSource>& buffers, Checker& c) {
  if (!c.object(ext, at)) return;
  const auto buffer = c.index(ext, at, "buffer", true, counts.buffers, "buffer");
  const auto offset = c.whole(ext, at, "byteOffset", false);
  const auto length = c.whole(ext, at, "byteLength", true, 1);
  const auto stride = c.whole(ext, at, "byteStride", true, 1);
  const auto count = c.whole(ext, at, "count", true, 1);
  const auto mode = c.string(ext, at, "mode", true);
  const auto filter = c.string(ext, at, "filter", false);
  if (mode && *mode != "ATTRIBUTES" && *mode != "TRIANGLES" && *mode != "INDICES") {
    c.add(at + "/mode", "unknown mode \"" + shown(*mode) + "\"; EXT_meshopt_compression has ATTRIBUTES, TRIANGLES and INDICES");
  }
  if (filter && *filter != "NONE" && *filter != "OCTAHEDRAL" && *filter != "QUATERNION" && *filter != "EXPONENTIAL") {
    c.add(at + "/filter", "unknown filter \"" + shown(*filter) + "\"; EXT_meshopt_compression has NONE, OCTAHEDRAL, QUATERNION and EXPONENTIAL");
  }
  if (stride && mode) {
    const bool ok = *mode == "ATTRIBUTES" ? *stride % 4 == 0 && *stride <= 256 : *stride == 2 || *stride == 4;
    if (!ok) c.add(at + "/byteStride", "byteStride " + std::to_string(*stride) + " does not suit mode " + *mode);
    // What meshoptimizer's decoders take: a filter over attributes of its own size, whole triangles.
    const std::string f = filter.value_or("NONE");
    const bool filter_ok = f == "NONE" || (*mode == "ATTRIBUTES" && (f == "QUATERNION" ? *stride == 8
                                                                    : f == "OCTAHEDRAL" ? *stride == 4 || *stride == 8
                                                                                         : true));
    if (!filter_ok) c.add(at + "/filter", "filter " + f + " does not suit mode " + *mode + " and byteStride " + std::to_string(*stride));
    if (*mode == "TRIANGLES" && count && *count % 3 != 0) c.add(at + "/count", "TRIANGLES takes whole triangles: count " + std::to_string(*count));
  }
  if (stride && count && (*count > view_length / *stride || *count * *stride != view_length)) {
    c.add(at + "/count", "count " + std::to_string(*count) + " × byteStride " + std::to_string(*stride) +
                             " is not the buffer view's byteLength " + std::to_string(view_length));
  }
  if (!buffer || !length) return;
  if (buffers[*buffer].kind == BufferSource::Kind::Fallback) {
    c.add(at + "/buffer", "buffer " + std::to_string(*buffer) + " is a fallback, with no bytes to decode");
    return;
  }
  const std::uint64_t start = offset.value_or(0), size = buffers[*buffer].length;
  if (size != 0 && (start >= size || *length > size - start)) {
    c.add(at + "/byteLength", "the compressed bytes reach past the " + std::to_string(size) + " bytes of buffer " +
                                  std::to_string(*buffer));
  }
}

}  // namespace

Counts count_arrays(const Json& doc) {
  auto count = [&](const char* key) -> std::size_t {
    const Json* v = Checker::member(doc, key);
    return v != nullptr && v->is_array() ? v->size() : 0;
  };
  return {count("buffers"), count("bufferViews"), count("accessors"), count("nodes"),
          count("meshes"),  count("skins"),       count("scenes"),    count("cameras")};
}

void check_asset(const Json& doc, Checker& c) {
  if (const Json* asset = Checker::member(doc, "asset"); asset == nullptr) {
    c.add("", "missing required key \"asset\"");
  } else if (c.object(*asset, "/asset")) {
    const auto version = c.string(*asset, "/asset", "version", true);
    if (version && !version->starts_with("2.")) {
      c.add("/asset/version", "glTF version \"" + shown(*version) + "\"; posec reads glTF 2.x");
    }
  }
}

std::vector<BufferSource> check_buffers(const Json& doc, const Counts& counts, bool binary, const Glb& glb,
                                        Checker& c) {
  std::vector<BufferSource> sources(counts.buffers);
  const Json* buffers = c.array(doc, "", "buffers", false);
  if (buffers == nullptr) return sources;
  for (std::size_t i = 0; i < buffers->size(); ++i) {
    const Json& b = (*buffers)[i];
    const std::string at = child("/buffers", i);
    if (!c.object(b, at)) continue;
    const auto length = c.whole(b, at, "byteLength", true, 1);
    const auto uri = c.string(b, at, "uri", false);
    if (!length) continue;
    if (!uri) {
      if (Checker::member(b, "uri") != nullptr) continue;  // mistyped: reported
      if (is_meshopt_fallback(b)) {
        sources[i].kind = BufferSource::Kind::Fallback;
        sources[i].length = *length;
        continue;
      }
      check_chunk_buffer(i, *length, binary, glb, at, sources[i], c);
      continue;
    }
    if (uri->starts_with("data:")) {
      // The payload as a view into the document, which outlives the sources.
      check_data_buffer(Checker::member(b, "uri")->get_ref<const std::string&>(), *length, at, sources[i], c);
      continue;
    }
    std::string why;
    const auto name = external_name(*uri, why);
    if (!name) {
      // Refused even where nothing uses the buffer: posec does not read files that point outside.
      c.add_always(at + "/uri", why);
      continue;
    }
    sources[i].kind = BufferSource::Kind::File;
    sources[i].length = *length;
    sources[i].file = *name;
  }
  return sources;
}

std::vector<bool> check_buffer_views(const Json& doc, const Counts& counts, const std::vector<BufferSource>& buffers,
                                     Checker& c) {
  std::vector<bool> view_ok(counts.views, false);
  const Json* views = c.array(doc, "", "bufferViews", false);
  if (views == nullptr) return view_ok;
  for (std::size_t i = 0; i < views->size(); ++i) {
    const Json& v = (*views)[i];
    const std::string at = child("/bufferViews", i);
    if (!c.object(v, at)) continue;
    const auto buffer = c.index(v, at, "buffer", true, counts.buffers, "buffer");
    const auto offset = c.whole(v, at, "byteOffset", false);
    const auto length = c.whole(v, at, "byteLength", true, 1);
    if (const auto stride = c.whole(v, at, "byteStride", false); stride && (*stride < 4 || *stride > 252 || *stride % 4 != 0)) {
      c.add(at + "/byteStride", "byteStride " + std::to_string(*stride) + " is not a multiple of 4 from 4 to 252");
    }
    const Json* extensions = Checker::member(v, "extensions");
    const Json* meshopt = extensions != nullptr && extensions->is_object() ? Checker::member(*extensions, "EXT_meshopt_compression") : nullptr;
    if (meshopt != nullptr && length) check_meshopt_view(*meshopt, at + "/extensions/EXT_meshopt_compression", *length, counts, buffers, c);
    if (buffer && buffers[*buffer].kind == BufferSource::Kind::Fallback && meshopt == nullptr) {
      c.add(at + "/buffer", "buffer " + std::to_string(*buffer) + " is an EXT_meshopt_compression fallback, with no bytes; "
                            "this view has no compressed bytes of its own");
      continue;
    }
    if (!buffer || !length || buffers[*buffer].length == 0) continue;
    if (Checker::member(v, "byteOffset") != nullptr && !offset) continue;
    const std::uint64_t start = offset.value_or(0);
    const std::uint64_t size = buffers[*buffer].length;
    if (start >= size || *length > size - start) {
      // The offset is at fault when the view would fit from byte 0, else its length.
      c.add(at + (*length <= size ? "/byteOffset" : "/byteLength"),
            "buffer view " + std::to_string(i) + " reaches byte " +
                (start > UINT64_MAX - *length ? std::string("past 2^64") : std::to_string(start + *length)) +
                " of buffer " + std::to_string(*buffer) + ", which has " + std::to_string(size) + " bytes");
      continue;
    }
    view_ok[i] = true;
  }
  return view_ok;
}

std::vector<bool> check_accessors(const Json& doc, const Counts& counts, Checker& c) {
  std::vector<bool> has_view(counts.accessors, false);
  const Json* accessors = c.array(doc, "", "accessors", false);
  if (accessors == nullptr) return has_view;
  static const std::vector<std::string> kTypes = {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"};
  for (std::size_t i = 0; i < accessors->size(); ++i) {
    const Json& a = (*accessors)[i];
    const std::string at = child("/accessors", i);
    if (!c.object(a, at)) continue;
    has_view[i] = c.index(a, at, "bufferView", false, counts.views, "buffer view").has_value();
    (void)c.whole(a, at, "byteOffset", false);
    if (const auto type = c.whole(a, at, "componentType", true)) {
      if (*type != 5120 && *type != 5121 && *type != 5122 && *type != 5123 && *type != 5125 && *type != 5126) {
        c.add(at + "/componentType",
              "unknown componentType " + std::to_string(*type) + "; glTF has 5120, 5121, 5122, 5123, 5125 and 5126");
      }
    }
    (void)c.whole(a, at, "count", true, 1);
    if (const auto type = c.string(a, at, "type", true); type && std::find(kTypes.begin(), kTypes.end(), *type) == kTypes.end()) {
      c.add(at + "/type", "unknown accessor type \"" + shown(*type) + "\"; glTF has SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 and MAT4");
    }
    c.boolean(a, at, "normalized");
    const Json* sparse = Checker::member(a, "sparse");
    if (sparse == nullptr) continue;
    const std::string sat = at + "/sparse";
    if (!c.object(*sparse, sat)) continue;
    (void)c.whole(*sparse, sat, "count", true, 1);
    for (const char* part : {"indices", "values"}) {
      const Json* o = Checker::member(*sparse, part);
      if (o == nullptr) {
        c.add(sat, "missing required key \"" + std::string(part) + "\"");
      } else if (c.object(*o, child(sat, part))) {
        (void)c.index(*o, child(sat, part), "bufferView", true, counts.views, "buffer view");
        (void)c.whole(*o, child(sat, part), "byteOffset", false);
        if (std::string_view(part) == "indices") (void)c.whole(*o, child(sat, part), "componentType", true);
      }
    }
  }
  return has_view;
}

}  // namespace posec::gltf_input
