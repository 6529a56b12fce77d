#include "posec/formats/gltf_facts.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include <nlohmann/json.hpp>

#include "posec/base/error.hpp"

namespace posec {

namespace {

// A GLB's JSON chunk (the first, after the 12-byte header), or the text of a .gltf.
std::string_view json_of(std::string_view bytes, const std::string& source) {
  if (!bytes.starts_with("glTF")) return bytes;
  std::uint32_t length = 0;
  if (bytes.size() < 20) throw InputError(in_file(source, "a GLB shorter than its header"));
  std::memcpy(&length, bytes.data() + 12, 4);
  if (length > bytes.size() - 20) throw InputError(in_file(source, "a GLB whose JSON chunk runs past its end"));
  return bytes.substr(20, length);
}

std::string name_of(const nlohmann::json& object) {
  const auto name = object.find("name");
  return name != object.end() && name->is_string() ? name->get<std::string>() : std::string();
}

// The latest time of a sampler's input accessor, from the max the format requires it to carry.
double input_end(const nlohmann::json& document, const nlohmann::json& sampler) {
  const auto input = sampler.find("input");
  const auto accessors = document.find("accessors");
  if (input == sampler.end() || !input->is_number_unsigned() || accessors == document.end()) return 0.0;
  const auto index = input->get<std::size_t>();
  if (index >= accessors->size()) return 0.0;
  const auto max = (*accessors)[index].find("max");
  if (max == (*accessors)[index].end() || !max->is_array() || max->empty() || !(*max)[0].is_number()) return 0.0;
  return (*max)[0].get<double>();
}

}  // namespace

GltfFacts read_gltf_facts(std::string_view bytes, const std::string& source) {
  const nlohmann::json document = nlohmann::json::parse(json_of(bytes, source), nullptr, false);
  if (!document.is_object()) throw InputError(in_file(source, "not glTF JSON"));
  GltfFacts facts;
  const nlohmann::json empty = nlohmann::json::array();
  auto array = [&](const char* key) -> const nlohmann::json& {
    const auto found = document.find(key);
    return found != document.end() && found->is_array() ? *found : empty;
  };
  facts.nodes = array("nodes").size();
  for (std::size_t i = 0; i < array("skins").size(); ++i) {
    const nlohmann::json& skin = array("skins")[i];
    const auto joints = skin.find("joints");
    facts.skins.push_back({i, name_of(skin), joints != skin.end() && joints->is_array() ? joints->size() : 0});
  }
  for (std::size_t i = 0; i < array("animations").size(); ++i) {
    const nlohmann::json& animation = array("animations")[i];
    GltfAnimationFacts item{i, name_of(animation), 0.0, 0};
    if (const auto channels = animation.find("channels"); channels != animation.end() && channels->is_array()) {
      item.channels = channels->size();
    }
    if (const auto samplers = animation.find("samplers"); samplers != animation.end() && samplers->is_array()) {
      for (const nlohmann::json& sampler : *samplers) item.duration = std::max(item.duration, input_end(document, sampler));
    }
    facts.animations.push_back(std::move(item));
  }
  return facts;
}

}  // namespace posec
