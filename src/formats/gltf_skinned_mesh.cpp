// The glTF reader's skinned meshes (gltf_skinned_mesh.hpp).
#include "formats/gltf_skinned_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "formats/gltf_accessor.hpp"
#include "formats/gltf_read_fault.hpp"

namespace posec::gltf_read {

namespace {

using gltf_input::Model;
using gltf_input::Primitive;

constexpr int kTriangles = 4;
// How far a vertex's weights may sum from 1 before they are normalised: glTF's validator allows
// the rounding of weights stored as normalised bytes.
constexpr double kWeightSlack = 2e-3;

std::string attribute_at(std::size_t mesh, std::size_t primitive, const std::string& name) {
  return item("meshes", mesh) + "/primitives/" + std::to_string(primitive) + "/attributes/" + name;
}

// What an accessor's elements stand for: numbers, or indices (of vertices or joints), which glTF
// stores only as unsigned integers, not normalized.
enum class Values { Numbers, Indices };

// The accessor's elements after checking that it has `components` each and `count` of them (when
// given).
std::vector<double> elements(const Model& model, int accessor, int components, std::optional<std::size_t> count,
                             const std::string& path, const std::string& what, const std::string& reference,
                             Values values = Values::Numbers) {
  const auto& a = model.accessors[static_cast<std::size_t>(accessor)];
  const std::string at = item("accessors", static_cast<std::size_t>(accessor));
  const bool unsigned_integer = gltf_input::is_unsigned_integer(a.component_type);
  if (values == Values::Indices && (!unsigned_integer || a.normalized)) {
    fail_at(path, at + (unsigned_integer ? "/normalized" : "/componentType"),
            what + ": accessor " + std::to_string(accessor) +
                " holds indices, which must be unsigned bytes, shorts or ints, not normalized");
  }
  if (a.components != components) {
    fail_at(path, at + "/type", what + ": accessor " + std::to_string(accessor) + " has " + std::to_string(a.components) +
                                    " components per element, not " + std::to_string(components));
  }
  if (count && a.count != *count) {
    fail_at(path, at + "/count", what + ": accessor " + std::to_string(accessor) + " has " + std::to_string(a.count) +
                                     " elements where POSITION has " + std::to_string(*count));
  }
  return read_accessor(model, accessor, path, what, reference);
}

struct MeshReader {
  const Model& model;
  const std::string& path;
  SkinnedMesh out;
  std::size_t normalised = 0;   // vertices whose weights were normalised
  std::string first_normalised; // where the first of them is
  std::size_t weightless = 0;   // vertices whose weights are all 0: left out, with their triangles
  std::string first_weightless;

  // The skin's joints appended to out's, named; their first index there.
  std::uint32_t add_skin(std::size_t skin_index, const std::vector<std::string>& names) {
    const auto& skin = model.skins[skin_index];
    const auto base = static_cast<std::uint32_t>(out.joint_names.size());
    out.joint_names.insert(out.joint_names.end(), names.begin(), names.end());
    std::vector<double> m;
    if (skin.inverse_bind_matrices >= 0) {
      const std::string at = item("skins", skin_index) + "/inverseBindMatrices";
      m = elements(model, skin.inverse_bind_matrices, 16, std::nullopt, path, "inverse bind matrices", at);
      if (m.size() < 16 * names.size()) {
        fail_at(path, at, "skin " + std::to_string(skin_index) + " has " + std::to_string(names.size()) +
                              " joints but " + std::to_string(m.size() / 16) + " inverse bind matrices");
      }
    }
    for (std::size_t j = 0; j < names.size(); ++j) {
      Affine a;
      if (!m.empty()) {
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 4; ++c) a(r, c) = m[16 * j + 4 * static_cast<std::size_t>(c) + static_cast<std::size_t>(r)];
        }
      }
      out.inverse_bind.push_back(a);
    }
    return base;
  }

  // One triangle primitive's vertices and triangles, its joints offset to the skin's at `base`.
  void add_primitive(std::size_t mesh, std::size_t k, const Primitive& p, std::uint32_t base, std::size_t skin_joints) {
    const std::string position_at = attribute_at(mesh, k, "POSITION");
    const std::vector<double> positions = elements(model, p.attribute("POSITION"), 3, std::nullopt, path, "POSITION", position_at);
    const std::size_t count = positions.size() / 3;
    const auto first = static_cast<std::uint32_t>(out.vertex_count());
    std::vector<double> joints, weights;
    std::vector<std::string> joints_at;
    for (std::size_t set = 0; p.attribute("JOINTS_" + std::to_string(set)) >= 0; ++set) {
      const std::string jn = "JOINTS_" + std::to_string(set), wn = "WEIGHTS_" + std::to_string(set);
      if (p.attribute(wn) < 0) fail_at(path, attribute_at(mesh, k, jn), jn + " has no " + wn + " beside it");
      const std::vector<double> j = elements(model, p.attribute(jn), 4, count, path, jn, attribute_at(mesh, k, jn), Values::Indices);
      const std::vector<double> w = elements(model, p.attribute(wn), 4, count, path, wn, attribute_at(mesh, k, wn));
      for (std::size_t v = 0; v < count; ++v) {
        joints.insert(joints.end(), j.begin() + 4 * v, j.begin() + 4 * v + 4);
        weights.insert(weights.end(), w.begin() + 4 * v, w.begin() + 4 * v + 4);
      }
      joints_at.push_back(attribute_at(mesh, k, jn));
    }
    const std::size_t influences = joints.size() / std::max<std::size_t>(count, 1);
    std::vector<std::uint32_t> without_weight;  // in order
    widen(std::max(out.influences, influences));
    for (std::size_t v = 0; v < count; ++v) {
      double sum = 0.0;
      for (std::size_t i = 0; i < influences; ++i) {
        const double joint = joints[v * influences + i];
        const double weight = weights[v * influences + i];
        if (weight != 0.0 && joint >= static_cast<double>(skin_joints)) {
          fail_at(path, joints_at[i / 4], "vertex " + std::to_string(v) + " names joint " + std::to_string(static_cast<std::uint64_t>(joint)) +
                                              " of a skin that has " + std::to_string(skin_joints) + " (0 to " +
                                              std::to_string(skin_joints - 1) + ")");
        }
        if (weight < 0.0) fail_at(path, joints_at[i / 4], "vertex " + std::to_string(v) + " has a negative weight");
        sum += weight;
      }
      if (!(sum > 0.0)) {
        if (weightless++ == 0) first_weightless = attribute_at(mesh, k, "WEIGHTS_0") + ", vertex " + std::to_string(v);
        without_weight.push_back(static_cast<std::uint32_t>(v));
        sum = 1.0;
      } else if (std::abs(sum - 1.0) > kWeightSlack && normalised++ == 0) {
        first_normalised = attribute_at(mesh, k, "WEIGHTS_0") + ", vertex " + std::to_string(v) + ": sum " + std::to_string(sum);
      }
      for (int c = 0; c < 3; ++c) out.positions.push_back(static_cast<float>(positions[3 * v + static_cast<std::size_t>(c)]));
      for (std::size_t i = 0; i < out.influences; ++i) {
        const bool used = i < influences && weights[v * influences + i] != 0.0;
        out.joints.push_back(used ? base + static_cast<std::uint32_t>(joints[v * influences + i]) : base);
        out.weights.push_back(used ? static_cast<float>(weights[v * influences + i] / sum) : 0.0f);
      }
    }
    add_triangles(mesh, k, p, first, count, without_weight);
  }

  // Every vertex to `influences` (the new ones weighing 0).
  void widen(std::size_t influences) {
    if (influences <= out.influences && !out.joints.empty()) return;
    const std::size_t old = out.influences;
    if (out.joints.empty()) {
      out.influences = influences;
      return;
    }
    std::vector<std::uint32_t> joints;
    std::vector<float> weights;
    for (std::size_t v = 0; v < out.vertex_count(); ++v) {
      for (std::size_t i = 0; i < influences; ++i) {
        joints.push_back(i < old ? out.joints[v * old + i] : out.joints[v * old]);
        weights.push_back(i < old ? out.weights[v * old + i] : 0.0f);
      }
    }
    out.joints = std::move(joints);
    out.weights = std::move(weights);
    out.influences = influences;
  }

  // The primitive's triangles, but those with a vertex of no weight.
  void add_triangles(std::size_t mesh, std::size_t k, const Primitive& p, std::uint32_t first, std::size_t count,
                     const std::vector<std::uint32_t>& without_weight) {
    std::vector<std::uint32_t> corners;
    if (p.indices < 0) {
      for (std::size_t v = 0; v < count - count % 3; ++v) corners.push_back(static_cast<std::uint32_t>(v));
    } else {
      const std::string at = item("meshes", mesh) + "/primitives/" + std::to_string(k) + "/indices";
      const std::vector<double> indices = elements(model, p.indices, 1, std::nullopt, path, "indices", at, Values::Indices);
      for (std::size_t i = 0; i < indices.size() - indices.size() % 3; ++i) {
        if (indices[i] >= static_cast<double>(count)) {
          fail_at(path, at, "index " + std::to_string(i) + " is " + std::to_string(static_cast<std::uint64_t>(indices[i])) +
                                ", past the primitive's " + std::to_string(count) + " vertices");
        }
        corners.push_back(static_cast<std::uint32_t>(indices[i]));
      }
    }
    const auto weightless = [&](std::uint32_t v) { return std::binary_search(without_weight.begin(), without_weight.end(), v); };
    for (std::size_t t = 0; t < corners.size(); t += 3) {
      if (weightless(corners[t]) || weightless(corners[t + 1]) || weightless(corners[t + 2])) continue;
      for (std::size_t c = 0; c < 3; ++c) out.triangles.push_back(first + corners[t + c]);
    }
  }
};

}  // namespace

std::optional<SkinnedMesh> read_skinned_meshes(const Model& model, const JointChains& joints, const std::string& path,
                                               const Warnings& warnings) {
  std::vector<int> spec_of_node(model.nodes.size(), -1);
  for (std::size_t k = 0; k < joints.spec_node.size(); ++k) spec_of_node[joints.spec_node[k]] = static_cast<int>(k);
  MeshReader reader{model, path, {}, 0, {}, 0, {}};
  bool any = false;
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const auto& node = model.nodes[n];
    if (node.mesh < 0 || node.skin < 0) continue;
    const auto& skin = model.skins[static_cast<std::size_t>(node.skin)];
    std::vector<std::string> names;
    for (const int joint : skin.joints) {
      if (spec_of_node[static_cast<std::size_t>(joint)] < 0) break;
      names.push_back(joints.specs[static_cast<std::size_t>(spec_of_node[static_cast<std::size_t>(joint)])].name);
    }
    if (names.size() < skin.joints.size()) {
      warnings(path + ": the skinned mesh of node " + std::to_string(n) + " is not drawn: its skin's joint node " +
               std::to_string(skin.joints[names.size()]) + " is not among the joints read");
      continue;
    }
    const auto mesh_index = static_cast<std::size_t>(node.mesh);
    std::uint32_t base = 0;
    bool skin_added = false;
    const auto& primitives = model.meshes[mesh_index].primitives;
    for (std::size_t k = 0; k < primitives.size(); ++k) {
      const Primitive& p = primitives[k];
      const char* why = p.mode != kTriangles                 ? "it is not triangles"
                        : p.attribute("POSITION") < 0        ? "it has no POSITION"
                        : p.attribute("JOINTS_0") < 0        ? "it has no JOINTS_0"
                                                             : nullptr;
      if (why != nullptr) {
        warnings(path + ": node " + std::to_string(n) + ", mesh " + std::to_string(mesh_index) + ", primitive " + std::to_string(k) +
                 " is not drawn: " + why);
        continue;
      }
      if (!skin_added) base = reader.add_skin(static_cast<std::size_t>(node.skin), names);
      skin_added = true;
      reader.add_primitive(mesh_index, k, p, base, names.size());
      any = true;
    }
  }
  if (!any) return std::nullopt;
  const auto vertices = [](std::size_t n) { return std::to_string(n) + (n == 1 ? " vertex" : " vertices"); };
  if (reader.weightless > 0) {
    warnings(path + ": " + vertices(reader.weightless) + " with skin weights that are all 0 (the first at " +
             reader.first_weightless + "): not drawn, nor their triangles");
  }
  if (reader.normalised > 0) {
    warnings(path + ": " + vertices(reader.normalised) + " with skin weights that do not sum to 1 (the first at " +
             reader.first_normalised + "): normalised");
  }
  return std::move(reader.out);
}

}  // namespace posec::gltf_read
