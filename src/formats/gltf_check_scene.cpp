// The glTF reader's checks of the scene (gltf_checks.hpp): meshes' indices, nodes, scenes, skins and
// animations, each index in range of the array it names.
#include <cmath>
#include <optional>

#include "formats/gltf_checks.hpp"
#include "formats/gltf_model.hpp"
#include "posec/base/number_format.hpp"

namespace posec::gltf_input {

void check_meshes(const Json& doc, const Counts& counts, const std::vector<bool>& accessor_has_view, Checker& c) {
  const Json* meshes = c.array(doc, "", "meshes", false);
  if (meshes == nullptr) return;
  for (std::size_t i = 0; i < meshes->size(); ++i) {
    const std::string at = child("/meshes", i);
    if (!c.object((*meshes)[i], at)) continue;
    const Json* primitives = Checker::member((*meshes)[i], "primitives");
    if (primitives == nullptr || !primitives->is_array()) continue;
    for (std::size_t k = 0; k < primitives->size(); ++k) {
      const Json& prim = (*primitives)[k];
      const std::string pat = child(child(at, "primitives"), k);
      if (!prim.is_object()) continue;
      if (const Json* attributes = Checker::member(prim, "attributes"); attributes != nullptr) {
        if (c.object(*attributes, pat + "/attributes")) {
          for (const auto& [name, value] : attributes->items()) {
            (void)c.index_value(value, child(pat + "/attributes", name), counts.accessors, "accessor");
          }
        }
      }
      if (const auto mode = c.whole(prim, pat, "mode", false); mode && *mode > 6) {
        c.add(pat + "/mode", "unknown primitive mode " + std::to_string(*mode) + "; glTF has 0 to 6");
      }
      if (const auto indices = c.index(prim, pat, "indices", false, counts.accessors, "accessor");
          indices && !accessor_has_view[*indices]) {
        c.add(pat + "/indices", "accessor " + std::to_string(*indices) + " has no buffer view, which mesh indices need");
      }
    }
  }
}

namespace {

// How far from orthogonal a TRS matrix's columns may be (float32 rounding of R·S).
constexpr double kOrthogonalSlack = 1e-4;

// glTF: a node's rotation `q` is a unit quaternion, and its matrix `m` a translation, rotation and
// scale: players decompose it so, and would each lose a shear or projection their own way.
void check_node_transform(const std::optional<std::vector<double>>& q, const std::optional<std::vector<double>>& m,
                          const std::string& at, Checker& c) {
  if (q) {
    const double length = std::sqrt((*q)[0] * (*q)[0] + (*q)[1] * (*q)[1] + (*q)[2] * (*q)[2] + (*q)[3] * (*q)[3]);
    if (std::abs(length - 1.0) > kUnitQuaternionSlack) {
      c.add(at + "/rotation", "the rotation has length " + format_number(length) + ", not 1 (glTF asks for a unit quaternion)");
    }
  }
  if (!m) return;  // column-major
  const auto dot = [&](int a, int b) {
    return (*m)[4 * a] * (*m)[4 * b] + (*m)[4 * a + 1] * (*m)[4 * b + 1] + (*m)[4 * a + 2] * (*m)[4 * b + 2];
  };
  bool trs = (*m)[3] == 0 && (*m)[7] == 0 && (*m)[11] == 0 && (*m)[15] == 1;
  for (int a = 0; a < 3; ++a) {
    trs = trs && dot(a, a) > 0;
    for (int b = a + 1; b < 3; ++b) trs = trs && std::abs(dot(a, b)) <= kOrthogonalSlack * std::sqrt(dot(a, a) * dot(b, b));
  }
  if (!trs) {
    c.add(at + "/matrix", "the matrix is not a translation, rotation and scale, which glTF asks a node's matrix to be "
                          "(it shears, projects or flattens)");
  }
}

}  // namespace

void check_nodes(const Json& doc, const Counts& counts, Checker& c) {
  const Json* nodes = c.array(doc, "", "nodes", false);
  if (nodes == nullptr) return;
  for (std::size_t i = 0; i < nodes->size(); ++i) {
    const Json& n = (*nodes)[i];
    const std::string at = child("/nodes", i);
    if (!c.object(n, at)) continue;
    (void)c.string(n, at, "name", false);
    c.indices(n, at, "children", false, counts.nodes, "node");
    const auto matrix = c.numbers(n, at, "matrix", 16);
    (void)c.numbers(n, at, "translation", 3);
    const auto rotation = c.numbers(n, at, "rotation", 4);
    (void)c.numbers(n, at, "scale", 3);
    (void)c.numbers(n, at, "weights", 0);
    check_node_transform(rotation, matrix, at, c);
    (void)c.index(n, at, "mesh", false, counts.meshes, "mesh");
    (void)c.index(n, at, "skin", false, counts.skins, "skin");
    (void)c.index(n, at, "camera", false, counts.cameras, "camera");
    if (Checker::member(n, "matrix") != nullptr) {
      for (const char* trs : {"translation", "rotation", "scale"}) {
        if (Checker::member(n, trs) != nullptr) {
          c.add(at + "/" + trs, "a node has a matrix or translation, rotation and scale, not both");
          break;
        }
      }
    }
  }
}

void check_scenes_and_skins(const Json& doc, const Counts& counts, Checker& c) {
  if (const Json* scenes = c.array(doc, "", "scenes", false)) {
    for (std::size_t i = 0; i < scenes->size(); ++i) {
      const std::string at = child("/scenes", i);
      if (c.object((*scenes)[i], at)) c.indices((*scenes)[i], at, "nodes", false, counts.nodes, "node");
    }
  }
  (void)c.index(doc, "", "scene", false, counts.scenes, "scene");

  if (const Json* skins = c.array(doc, "", "skins", false)) {
    for (std::size_t i = 0; i < skins->size(); ++i) {
      const Json& s = (*skins)[i];
      const std::string at = child("/skins", i);
      if (!c.object(s, at)) continue;
      c.indices(s, at, "joints", true, counts.nodes, "node", true);
      (void)c.index(s, at, "inverseBindMatrices", false, counts.accessors, "accessor");
      (void)c.index(s, at, "skeleton", false, counts.nodes, "node");
    }
  }
}

namespace {

// An animation's samplers; returns how many there are (0 when they are missing).
std::size_t check_samplers(const Json& anim, const std::string& at, const Counts& counts, Checker& c) {
  const Json* samplers = c.array(anim, at, "samplers", true);
  if (samplers == nullptr) return 0;
  if (samplers->empty()) c.add(at + "/samplers", "must not be empty");
  for (std::size_t s = 0; s < samplers->size(); ++s) {
    const Json& sampler = (*samplers)[s];
    const std::string sat = child(at + "/samplers", s);
    if (!c.object(sampler, sat)) continue;
    (void)c.index(sampler, sat, "input", true, counts.accessors, "accessor");
    (void)c.index(sampler, sat, "output", true, counts.accessors, "accessor");
    const auto interpolation = c.string(sampler, sat, "interpolation", false);
    if (interpolation && *interpolation != "LINEAR" && *interpolation != "STEP" && *interpolation != "CUBICSPLINE") {
      c.add(sat + "/interpolation",
            "unknown interpolation \"" + shown(*interpolation) + "\"; glTF has LINEAR, STEP and CUBICSPLINE");
    }
  }
  return samplers->size();
}

void check_channels(const Json& anim, const std::string& at, const Counts& counts, std::size_t sampler_count,
                    Checker& c) {
  const Json* channels = c.array(anim, at, "channels", true);
  if (channels == nullptr) return;
  if (channels->empty()) c.add(at + "/channels", "must not be empty");
  for (std::size_t k = 0; k < channels->size(); ++k) {
    const Json& channel = (*channels)[k];
    const std::string cat = child(at + "/channels", k);
    if (!c.object(channel, cat)) continue;
    (void)c.index(channel, cat, "sampler", true, sampler_count, "sampler");
    const Json* target = Checker::member(channel, "target");
    if (target == nullptr) {
      c.add(cat, "missing required key \"target\"");
      continue;
    }
    if (!c.object(*target, cat + "/target")) continue;
    (void)c.index(*target, cat + "/target", "node", false, counts.nodes, "node");
    (void)c.string(*target, cat + "/target", "path", true);
  }
}

}  // namespace

void check_animations(const Json& doc, const Counts& counts, Checker& c) {
  const Json* animations = c.array(doc, "", "animations", false);
  if (animations == nullptr) return;
  for (std::size_t a = 0; a < animations->size(); ++a) {
    const Json& anim = (*animations)[a];
    const std::string at = child("/animations", a);
    if (!c.object(anim, at)) continue;
    (void)c.string(anim, at, "name", false);
    const std::size_t sampler_count = check_samplers(anim, at, counts, c);
    check_channels(anim, at, counts, sampler_count, c);
  }
}

}  // namespace posec::gltf_input
