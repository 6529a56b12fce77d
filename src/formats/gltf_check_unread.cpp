// The glTF reader's checks of the parts posec does not read (gltf_checks.hpp): materials, images,
// textures, samplers, cameras and punctual lights, only for the faults that make a glTF unreadable
// to a reader that does read them (tinygltf 2.7). posec reads past them with a warning that names
// the first (gltf_used_parts.hpp).
#include "formats/gltf_checks.hpp"
#include "formats/gltf_uri.hpp"

namespace posec::gltf_input {

namespace {

// An image: a usable bufferView or a uri, not both; a data URI that holds bytes. An external image
// is never read.
void check_image(const Json& image, const std::string& at, const Counts& counts, const std::vector<bool>& view_ok,
                 Checker& c) {
  const bool has_view = Checker::member(image, "bufferView") != nullptr;
  const bool has_uri = Checker::member(image, "uri") != nullptr;
  if (has_view == has_uri) {
    c.add(at, has_view ? "an image has a bufferView or a uri, not both" : "an image needs a bufferView or a uri");
    return;
  }
  if (has_view) {
    if (const auto view = c.index(image, at, "bufferView", true, counts.views, "buffer view"); view && !view_ok[*view]) {
      c.add(at + "/bufferView", "buffer view " + std::to_string(*view) + " is not usable");
    }
    return;
  }
  const auto uri = c.string(image, at, "uri", true);
  if (!uri) return;
  if (uri->empty()) {
    c.add(at + "/uri", "an empty uri names no image");
  } else if (const auto payload = data_payload(*uri)) {
    if (base64_length(*payload) == 0) c.add(at + "/uri", "the data URI holds no bytes");
  }
}

// A camera: its type, and that type's parameters.
void check_camera(const Json& camera, const std::string& at, Checker& c) {
  const auto type = c.string(camera, at, "type", true);
  if (!type) return;
  if (*type != "perspective" && *type != "orthographic") {
    c.add(at + "/type", "unknown camera type \"" + shown(*type) + "\"; glTF has perspective and orthographic");
    return;
  }
  const Json* params = Checker::member(camera, *type);
  if (params == nullptr) {
    c.add(at, "missing required key \"" + *type + "\"");
  } else if (c.object(*params, child(at, *type))) {
    const std::vector<const char*> keys = *type == "perspective" ? std::vector<const char*>{"yfov", "znear"}
                                                                 : std::vector<const char*>{"xmag", "ymag", "zfar", "znear"};
    for (const char* key : keys) c.number(*params, child(at, *type), key, true);
  }
}

// KHR_lights_punctual: a spot light has its "spot" object.
void check_lights(const Json& doc, Checker& c) {
  const Json* extensions = Checker::member(doc, "extensions");
  if (extensions == nullptr || !extensions->is_object()) return;
  const Json* lights_ext = Checker::member(*extensions, "KHR_lights_punctual");
  const Json* lights = lights_ext != nullptr && lights_ext->is_object() ? Checker::member(*lights_ext, "lights") : nullptr;
  if (lights == nullptr || !lights->is_array()) return;
  for (std::size_t i = 0; i < lights->size(); ++i) {
    const Json& light = (*lights)[i];
    const std::string at = child("/extensions/KHR_lights_punctual/lights", i);
    if (!c.object(light, at)) continue;
    const auto type = c.string(light, at, "type", true);
    if (type && *type == "spot") {
      const Json* spot = Checker::member(light, "spot");
      if (spot == nullptr) {
        c.add(at, "missing required key \"spot\"");
      } else {
        (void)c.object(*spot, at + "/spot");
      }
    }
  }
}

}  // namespace

void check_unread_parts(const Json& doc, const Counts& counts, const std::vector<bool>& view_ok, Checker& c) {
  if (const Json* materials = c.array(doc, "", "materials", false)) {
    for (std::size_t i = 0; i < materials->size(); ++i) {
      const std::string at = child("/materials", i);
      if (c.object((*materials)[i], at)) (void)c.numbers((*materials)[i], at, "emissiveFactor", 3);
    }
  }
  if (const Json* images = c.array(doc, "", "images", false)) {
    for (std::size_t i = 0; i < images->size(); ++i) {
      const std::string at = child("/images", i);
      if (c.object((*images)[i], at)) check_image((*images)[i], at, counts, view_ok, c);
    }
  }
  for (const char* key : {"textures", "samplers"}) {
    if (const Json* list = c.array(doc, "", key, false)) {
      for (std::size_t i = 0; i < list->size(); ++i) (void)c.object((*list)[i], child(child("", key), i));
    }
  }
  if (const Json* cameras = c.array(doc, "", "cameras", false)) {
    for (std::size_t i = 0; i < cameras->size(); ++i) {
      const std::string at = child("/cameras", i);
      if (c.object((*cameras)[i], at)) check_camera((*cameras)[i], at, c);
    }
  }
  check_lights(doc, c);
}

}  // namespace posec::gltf_input
