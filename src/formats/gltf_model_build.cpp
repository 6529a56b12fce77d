// The glTF reader's model of a checked document (gltf_model_build.hpp). The checks have made every
// value read here valid; what is absent gets glTF's default.
#include "formats/gltf_model_build.hpp"

#include <meshoptimizer.h>

#include "formats/gltf_input.hpp"
#include "formats/gltf_uri.hpp"
#include "posec/base/error.hpp"

namespace posec::gltf_input {

namespace {

const Json* member(const Json& object, std::string_view key) { return Checker::member(object, key); }

const Json& array_of(const Json& doc, std::string_view key) {
  static const Json kEmpty = Json::array();
  const Json* v = member(doc, key);
  return v != nullptr ? *v : kEmpty;
}

int index_at(const Json& object, std::string_view key, int absent = -1) {
  const Json* v = member(object, key);
  return v != nullptr ? static_cast<int>(v->get<std::uint64_t>()) : absent;
}

std::size_t whole_at(const Json& object, std::string_view key) {
  const Json* v = member(object, key);
  return v != nullptr ? static_cast<std::size_t>(v->get<std::uint64_t>()) : 0;
}

std::string string_at(const Json& object, std::string_view key, const char* absent = "") {
  const Json* v = member(object, key);
  return v != nullptr ? v->get<std::string>() : std::string(absent);
}

std::vector<double> numbers_at(const Json& object, std::string_view key) {
  std::vector<double> out;
  if (const Json* v = member(object, key)) {
    out.reserve(v->size());
    for (const Json& x : *v) out.push_back(x.get<double>());
  }
  return out;
}

std::vector<int> indices_at(const Json& object, std::string_view key) {
  std::vector<int> out;
  if (const Json* v = member(object, key)) {
    out.reserve(v->size());
    for (const Json& x : *v) out.push_back(static_cast<int>(x.get<std::uint64_t>()));
  }
  return out;
}

int components_of(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4" || type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  return type == "MAT4" ? 16 : 0;
}

Animation animation_of(const Json& a) {
  Animation animation;
  animation.name = string_at(a, "name");
  for (const Json& s : array_of(a, "samplers")) {
    animation.samplers.push_back({index_at(s, "input"), index_at(s, "output"), string_at(s, "interpolation", "LINEAR")});
  }
  const Json& channels = array_of(a, "channels");
  for (std::size_t k = 0; k < channels.size(); ++k) {
    const Json& target = *member(channels[k], "target");
    if (member(target, "node") == nullptr) continue;  // moves nothing
    animation.channels.push_back({k, index_at(channels[k], "sampler"), index_at(target, "node"), string_at(target, "path")});
  }
  return animation;
}

Mesh mesh_of(const Json& m) {
  Mesh mesh;
  for (const Json& p : array_of(m, "primitives")) {
    Primitive primitive;
    if (const Json* attributes = member(p, "attributes")) {
      for (const auto& [name, value] : attributes->items()) {
        primitive.attributes.emplace_back(name, static_cast<int>(value.get<std::uint64_t>()));
      }
    }
    primitive.indices = index_at(p, "indices");
    primitive.mode = index_at(p, "mode", 4);
    mesh.primitives.push_back(std::move(primitive));
  }
  return mesh;
}

// Every EXT_meshopt_compression view decoded into its fallback buffer, which is first given its
// byteLength in zeros. That length is bounded by the compressed bytes (256 times them: far more
// than meshoptimizer's codecs reach), so that a small file cannot make posec allocate gigabytes.
void decode_meshopt_views(const std::vector<BufferSource>& sources, const UsedParts& used, const std::string& path,
                          Model& model) {
  std::uint64_t compressed = 0, fallback = 0;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (used.buffers[i]) (sources[i].kind == BufferSource::Kind::Fallback ? fallback : compressed) += sources[i].length;
  }
  if (fallback == 0) return;
  if (fallback > 256 * compressed + (std::uint64_t{1} << 20)) {
    throw InputError(at_pointer(path, "/buffers", "EXT_meshopt_compression fallback buffers of " + std::to_string(fallback) +
                                                      " bytes from " + std::to_string(compressed) +
                                                      " bytes of data: more than compression can hold"));
  }
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (used.buffers[i] && sources[i].kind == BufferSource::Kind::Fallback) model.buffers[i].owned.assign(sources[i].length, 0);
  }
  for (std::size_t v = 0; v < model.buffer_views.size(); ++v) {
    const BufferView& view = model.buffer_views[v];
    const MeshoptSource& m = view.meshopt;
    if (!used.views[v] || m.buffer < 0) continue;
    const std::string at = "/bufferViews/" + std::to_string(v) + "/extensions/EXT_meshopt_compression";
    const std::span<const unsigned char> from = model.buffers[static_cast<std::size_t>(m.buffer)].bytes().subspan(m.byte_offset, m.byte_length);
    Buffer& into = model.buffers[static_cast<std::size_t>(view.buffer)];
    if (!into.is_borrowed && view.byte_offset + view.byte_length > into.owned.size()) {
      throw InputError(at_pointer(path, at, "the buffer view reaches past its fallback buffer"));
    }
    unsigned char* out = into.owned.data() + view.byte_offset;
    int status = 0;
    if (m.mode == "ATTRIBUTES") {
      status = meshopt_decodeVertexBuffer(out, m.count, m.byte_stride, from.data(), from.size());
    } else if (m.mode == "TRIANGLES") {
      status = meshopt_decodeIndexBuffer(out, m.count, m.byte_stride, from.data(), from.size());
    } else {
      status = meshopt_decodeIndexSequence(out, m.count, m.byte_stride, from.data(), from.size());
    }
    if (status != 0) throw InputError(at_pointer(path, at, "the compressed bytes do not decode (meshoptimizer: " + std::to_string(status) + ")"));
    if (m.filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out, m.count, m.byte_stride);
    if (m.filter == "QUATERNION") meshopt_decodeFilterQuat(out, m.count, m.byte_stride);
    if (m.filter == "EXPONENTIAL") meshopt_decodeFilterExp(out, m.count, m.byte_stride);
  }
}

Accessor accessor_of(const Json& a) {
  const Json* normalized = member(a, "normalized");
  Accessor accessor{index_at(a, "bufferView"), whole_at(a, "byteOffset"), index_at(a, "componentType", 0),
                    components_of(string_at(a, "type")), whole_at(a, "count"),
                    normalized != nullptr && normalized->get<bool>(), member(a, "sparse") != nullptr, {}};
  if (accessor.sparse) {
    const Json& sparse = *member(a, "sparse");
    const Json& indices = *member(sparse, "indices");
    const Json& values = *member(sparse, "values");
    accessor.sparse_part = {whole_at(sparse, "count"),       index_at(indices, "bufferView"), whole_at(indices, "byteOffset"),
                            index_at(indices, "componentType", 0), index_at(values, "bufferView"), whole_at(values, "byteOffset")};
  }
  return accessor;
}

BufferView view_of(const Json& v) {
  BufferView view{index_at(v, "buffer"), whole_at(v, "byteOffset"), whole_at(v, "byteLength"), whole_at(v, "byteStride"), {}};
  const Json* extensions = member(v, "extensions");
  const Json* ext = extensions != nullptr && extensions->is_object() ? member(*extensions, "EXT_meshopt_compression") : nullptr;
  if (ext != nullptr) {
    view.meshopt = {index_at(*ext, "buffer"), whole_at(*ext, "byteOffset"), whole_at(*ext, "byteLength"),
                    whole_at(*ext, "byteStride"), whole_at(*ext, "count"), string_at(*ext, "mode"),
                    string_at(*ext, "filter", "NONE")};
  }
  return view;
}

}  // namespace

Model build_model(const Json& doc, const UsedParts& used) {
  Model model;
  for (const Json& n : array_of(doc, "nodes")) {
    model.nodes.push_back({string_at(n, "name"), indices_at(n, "children"), numbers_at(n, "matrix"),
                           numbers_at(n, "translation"), numbers_at(n, "rotation"), numbers_at(n, "scale"),
                           index_at(n, "mesh"), index_at(n, "skin")});
  }
  const Json& scenes = array_of(doc, "scenes");
  if (!scenes.empty()) {
    model.scene = index_at(doc, "scene", 0);
    model.scene_nodes = indices_at(scenes[static_cast<std::size_t>(model.scene)], "nodes");
  }
  for (const Json& s : array_of(doc, "skins")) {
    model.skins.push_back({indices_at(s, "joints"), index_at(s, "inverseBindMatrices")});
  }
  const Json& meshes = array_of(doc, "meshes");
  for (std::size_t i = 0; i < meshes.size(); ++i) model.meshes.push_back(used.meshes[i] ? mesh_of(meshes[i]) : Mesh{});
  for (const Json& a : array_of(doc, "animations")) model.animations.push_back(animation_of(a));
  const Json& accessors = array_of(doc, "accessors");
  for (std::size_t i = 0; i < accessors.size(); ++i) {
    model.accessors.push_back(used.accessors[i] ? accessor_of(accessors[i]) : Accessor{});
  }
  const Json& views = array_of(doc, "bufferViews");
  for (std::size_t i = 0; i < views.size(); ++i) model.buffer_views.push_back(used.views[i] ? view_of(views[i]) : BufferView{});
  return model;
}

void read_buffers(std::string_view bytes, const Glb& glb, const std::vector<BufferSource>& sources,
                  const UsedParts& used, const std::string& path, const std::string& base_dir, Model& model) {
  const BufferFileReader reader = buffer_file_reader();
  model.buffers.resize(sources.size());
  for (std::size_t i = 0; i < sources.size(); ++i) {
    if (!used.buffers[i]) continue;  // not read: its file need not be there
    const BufferSource& source = sources[i];
    Buffer& buffer = model.buffers[i];
    const auto length = static_cast<std::size_t>(source.length);
    switch (source.kind) {
      case BufferSource::Kind::GlbChunk:
        buffer.is_borrowed = true;
        buffer.borrowed = {reinterpret_cast<const unsigned char*>(bytes.data()) + glb.bin_at, length};
        break;
      case BufferSource::Kind::DataUri: buffer.owned = base64_decode(source.payload); break;
      case BufferSource::Kind::File:
        if (auto why = reader(base_dir, source.file, length, buffer.owned)) {
          throw InputError(at_pointer(path, "/buffers/" + std::to_string(i) + "/uri", *why));
        }
        model.external_files.push_back(join(base_dir, source.file));
        break;
      case BufferSource::Kind::Fallback: break;  // decoded below
    }
  }
  decode_meshopt_views(sources, used, path, model);
}

}  // namespace posec::gltf_input
