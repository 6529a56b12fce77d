// The glTF reader's map of what it uses (gltf_used_parts.hpp).
#include "formats/gltf_used_parts.hpp"

#include <charconv>
#include <cstdint>
#include <optional>
#include <string_view>

#include "formats/gltf_checker.hpp"

namespace posec::gltf_input {

namespace {

const Json& array_at(const Json& object, std::string_view key) {
  static const Json kEmpty = Json::array();
  if (!object.is_object()) return kEmpty;
  const auto it = object.find(key);
  return it != object.end() && it->is_array() ? *it : kEmpty;
}

const Json* object_at(const Json& object, std::string_view key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it != object.end() && it->is_object() ? &*it : nullptr;
}

// A value that is an index below `count` (a whole number, 4.0 included), else nothing.
std::optional<std::size_t> index_in(const Json& value, std::size_t count) {
  const auto x = as_whole(value);
  if (x && *x < count) return static_cast<std::size_t>(*x);
  return std::nullopt;
}

void mark(const Json& object, std::string_view key, std::vector<bool>& used) {
  if (!object.is_object()) return;
  const auto it = object.find(key);
  if (it == object.end()) return;
  if (const auto i = index_in(*it, used.size())) used[*i] = true;
}

}  // namespace

UsedParts find_used_parts(const Json& doc, bool read_meshes) {
  UsedParts u;
  u.accessors.assign(array_at(doc, "accessors").size(), false);
  u.views.assign(array_at(doc, "bufferViews").size(), false);
  u.buffers.assign(array_at(doc, "buffers").size(), false);
  u.meshes.assign(array_at(doc, "meshes").size(), false);
  for (const Json& node : array_at(doc, "nodes")) {
    if (read_meshes && node.is_object() && node.contains("skin")) mark(node, "mesh", u.meshes);
  }
  // Inverse bind matrices place a mesh's vertices: read with the mesh only.
  if (read_meshes) {
    for (const Json& skin : array_at(doc, "skins")) mark(skin, "inverseBindMatrices", u.accessors);
  }
  for (const Json& animation : array_at(doc, "animations")) {
    for (const Json& sampler : array_at(animation, "samplers")) {
      mark(sampler, "input", u.accessors);
      mark(sampler, "output", u.accessors);
    }
  }
  const Json& meshes = array_at(doc, "meshes");
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    if (!u.meshes[m]) continue;
    for (const Json& primitive : array_at(meshes[m], "primitives")) {
      mark(primitive, "indices", u.accessors);
      if (const Json* attributes = object_at(primitive, "attributes")) {
        for (const auto& [name, accessor] : attributes->items()) {
          if (const auto i = index_in(accessor, u.accessors.size())) u.accessors[*i] = true;
        }
      }
    }
  }
  const Json& accessors = array_at(doc, "accessors");
  for (std::size_t a = 0; a < accessors.size(); ++a) {
    if (!u.accessors[a]) continue;
    mark(accessors[a], "bufferView", u.views);
    if (const Json* sparse = object_at(accessors[a], "sparse")) {
      for (const char* part : {"indices", "values"}) {
        if (const Json* o = object_at(*sparse, part)) mark(*o, "bufferView", u.views);
      }
    }
  }
  const Json& views = array_at(doc, "bufferViews");
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (!u.views[v]) continue;
    mark(views[v], "buffer", u.buffers);
    const Json* extensions = object_at(views[v], "extensions");
    if (const Json* meshopt = extensions != nullptr ? object_at(*extensions, "EXT_meshopt_compression") : nullptr) {
      mark(*meshopt, "buffer", u.buffers);
    }
  }
  return u;
}

bool UsedParts::unread(const std::string& pointer) const {
  const std::string_view p(pointer);
  for (const std::string_view part : {"/materials", "/textures", "/images", "/samplers", "/cameras",
                                      "/extensions/KHR_lights_punctual"}) {
    if (p.starts_with(part) && (p.size() == part.size() || p[part.size()] == '/')) return true;
  }
  const std::pair<std::string_view, const std::vector<bool>*> indexed[] = {
      {"/accessors/", &accessors}, {"/bufferViews/", &views}, {"/buffers/", &buffers}, {"/meshes/", &meshes}};
  for (const auto& [prefix, used] : indexed) {
    if (!p.starts_with(prefix)) continue;
    const std::string_view rest = p.substr(prefix.size());
    std::size_t i = 0;
    const auto [end, error] = std::from_chars(rest.data(), rest.data() + rest.size(), i);
    if (error != std::errc() || (end != rest.data() + rest.size() && *end != '/')) return false;
    return i < used->size() && !(*used)[i];
  }
  return false;
}

}  // namespace posec::gltf_input
