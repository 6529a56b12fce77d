// glTF reader (of the model gltf_input.hpp checks and reads): a skin's joints (or a node tree) become posec joints whose channels
// are the T·R·S of every node between a joint and its parent joint, and the chosen animation is
// resampled at a fixed frame rate into a clip.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "model/trs.hpp"
#include "formats/gltf_input.hpp"
#include "formats/shown_text.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError(in_file(path, message));
}

// A fault at the JSON pointer of the offending value.
[[noreturn]] void fail_at(const std::string& path, const std::string& pointer, const std::string& message) {
  throw InputError(at_pointer(path, pointer, message));
}

std::string item(const char* array, std::size_t index) { return std::string("/") + array + "/" + std::to_string(index); }

// a + b·c, or nothing when it passes 2^64.
std::optional<std::size_t> reach(std::size_t a, std::size_t b, std::size_t c) {
  std::size_t product = 0;
  std::size_t sum = 0;
  if (__builtin_mul_overflow(b, c, &product) || __builtin_add_overflow(a, product, &sum)) return std::nullopt;
  return sum;
}

std::string byte_text(const std::optional<std::size_t>& at) { return at ? "byte " + std::to_string(*at) : "past byte 2^64"; }

// Bytes per component of a glTF component type; 0 for one posec does not read.
int component_size(int type) {
  switch (type) {
    case gltf_input::kByte:
    case gltf_input::kUnsignedByte: return 1;
    case gltf_input::kShort:
    case gltf_input::kUnsignedShort: return 2;
    case gltf_input::kUnsignedInt:
    case gltf_input::kFloat: return 4;
    default: return 0;
  }
}

// An accessor's elements as doubles, after checking that they lie inside their buffer. `reference`
// is the pointer of the value that names the accessor.
std::vector<double> read_accessor(const gltf_input::Model& model, int index, const std::string& path,
                                  const std::string& what, const std::string& reference) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) {
    fail_at(path, reference, what + ": accessor " + std::to_string(index) + " does not exist");
  }
  const std::string at = item("accessors", static_cast<std::size_t>(index));
  const std::string where = "accessor " + std::to_string(index) + " (" + what + ")";
  const gltf_input::Accessor& accessor = model.accessors[static_cast<std::size_t>(index)];
  const int components = accessor.components;
  const int size = component_size(accessor.component_type);
  if (components <= 0) fail_at(path, at + "/type", where + " has an unknown type");
  if (size <= 0) fail_at(path, at + "/componentType", where + " has an unknown component type");
  if (accessor.sparse) fail_at(path, at + "/sparse", where + " is sparse, and posec reads no sparse accessor");
  if (accessor.buffer_view < 0 || static_cast<std::size_t>(accessor.buffer_view) >= model.buffer_views.size()) {
    fail_at(path, at, where + " has no buffer view (sparse accessors are not read)");
  }
  const auto view_index = static_cast<std::size_t>(accessor.buffer_view);
  const std::string view_at = item("bufferViews", view_index);
  const gltf_input::BufferView& view = model.buffer_views[view_index];
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size()) {
    fail_at(path, view_at + "/buffer", where + ": its buffer view " + std::to_string(view_index) + " points to a missing buffer");
  }
  const std::span<const unsigned char> data = model.buffers[static_cast<std::size_t>(view.buffer)].bytes();
  const std::size_t element = static_cast<std::size_t>(components) * static_cast<std::size_t>(size);
  const std::size_t stride = view.byte_stride != 0 ? view.byte_stride : element;
  const std::size_t count = accessor.count;
  if (view.byte_offset > data.size() || view.byte_length > data.size() - view.byte_offset) {
    fail_at(path, view_at + (view.byte_length <= data.size() ? "/byteOffset" : "/byteLength"),
            where + ": its buffer view lies outside its buffer: buffer view " + std::to_string(view_index) + " reaches " +
                byte_text(reach(view.byte_offset, 1, view.byte_length)) + " of buffer " + std::to_string(view.buffer) +
                ", which has " + std::to_string(data.size()) + " bytes");
  }
  if (stride < element) {
    fail_at(path, view_at + "/byteStride",
            where + ": byteStride " + std::to_string(stride) + " is less than its " + std::to_string(element) + "-byte elements");
  }
  if (count > 0 && (accessor.byte_offset > view.byte_length ||
                    (count - 1) > (view.byte_length - accessor.byte_offset - std::min(element, view.byte_length - accessor.byte_offset)) / stride ||
                    accessor.byte_offset + (count - 1) * stride + element > view.byte_length)) {
    const auto end = reach(accessor.byte_offset, count - 1, stride);
    // The offset is at fault when the elements would fit from byte 0 of the view, else the count.
    const auto from_start = reach(0, count - 1, stride);
    const bool fits_from_start = from_start && *from_start <= view.byte_length && element <= view.byte_length - *from_start;
    fail_at(path, at + (fits_from_start ? "/byteOffset" : "/count"),
            where + ": " + std::to_string(count) + " elements do not fit in its buffer view: they reach " +
                byte_text(end ? reach(*end, 1, element) : end) + " of buffer view " + std::to_string(view_index) +
                ", which has " + std::to_string(view.byte_length) + " bytes");
  }
  std::vector<double> out;
  out.reserve(count * static_cast<std::size_t>(components));
  const unsigned char* base = data.data() + view.byte_offset + accessor.byte_offset;
  for (std::size_t i = 0; i < count; ++i) {
    const unsigned char* p = base + i * stride;
    for (int c = 0; c < components; ++c) {
      const unsigned char* q = p + static_cast<std::size_t>(c * size);
      double v = 0.0;
      switch (accessor.component_type) {
        case gltf_input::kFloat: {
          float f;
          std::memcpy(&f, q, 4);
          v = f;
          break;
        }
        case gltf_input::kByte: {
          const auto x = static_cast<std::int8_t>(*q);
          v = accessor.normalized ? std::max(x / 127.0, -1.0) : x;
          break;
        }
        case gltf_input::kUnsignedByte: v = accessor.normalized ? *q / 255.0 : *q; break;
        case gltf_input::kShort: {
          std::int16_t x;
          std::memcpy(&x, q, 2);
          v = accessor.normalized ? std::max(x / 32767.0, -1.0) : x;
          break;
        }
        case gltf_input::kUnsignedShort: {
          std::uint16_t x;
          std::memcpy(&x, q, 2);
          v = accessor.normalized ? x / 65535.0 : x;
          break;
        }
        case gltf_input::kUnsignedInt: {
          std::uint32_t x;
          std::memcpy(&x, q, 4);
          v = x;
          break;
        }
        default: fail_at(path, at + "/componentType", where + " has a component type posec does not read");
      }
      if (!std::isfinite(v)) fail_at(path, at, where + " holds a value that is not finite (element " + std::to_string(i) + ")");
      out.push_back(v);
    }
  }
  return out;
}

// One animation sampler, read and ready to evaluate at any time.
struct Sampler {
  std::vector<double> times;
  std::vector<double> values;  // keys × width (× 3 for CUBICSPLINE: in-tangent, value, out-tangent)
  int width = 0;
  std::string interpolation = "LINEAR";
  bool rotation = false;
  std::string pointer;          // of the sampler
  std::string channel_pointer;  // of the channel that uses it

  void sample(double t, double* out) const {
    const std::size_t keys = times.size();
    const bool cubic = interpolation == "CUBICSPLINE";
    auto value = [&](std::size_t k) { return values.data() + (cubic ? (3 * k + 1) : k) * static_cast<std::size_t>(width); };
    if (keys == 1 || t <= times.front()) {
      std::copy_n(value(0), width, out);
      return;
    }
    if (t >= times.back()) {
      std::copy_n(value(keys - 1), width, out);
      return;
    }
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    const double dt = times[k + 1] - times[k];
    const double s = dt > 0 ? (t - times[k]) / dt : 0.0;
    const double* a = value(k);
    const double* b = value(k + 1);
    if (interpolation == "STEP") {
      std::copy_n(a, width, out);
    } else if (cubic) {
      const double* out_tangent = values.data() + (3 * k + 2) * static_cast<std::size_t>(width);
      const double* in_tangent = values.data() + (3 * (k + 1)) * static_cast<std::size_t>(width);
      const double s2 = s * s;
      const double s3 = s2 * s;
      for (int i = 0; i < width; ++i) {
        out[i] = (2 * s3 - 3 * s2 + 1) * a[i] + (s3 - 2 * s2 + s) * dt * out_tangent[i] + (-2 * s3 + 3 * s2) * b[i] +
                 (s3 - s2) * dt * in_tangent[i];
      }
    } else if (rotation) {
      const Quat q = slerp({a[0], a[1], a[2], a[3]}, {b[0], b[1], b[2], b[3]}, s);
      std::copy(q.begin(), q.end(), out);
    } else {
      for (int i = 0; i < width; ++i) out[i] = a[i] + s * (b[i] - a[i]);
    }
    if (rotation && interpolation != "LINEAR") {  // slerp's result is unit already
      const double n = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
      if (n > 0) {
        for (int i = 0; i < 4; ++i) out[i] /= n;
      }
    }
  }
};

// The animation a name or index picks. A name two animations share is refused, as is one no
// animation has; both messages list what the file holds.
const gltf_input::Animation* find_animation(const gltf_input::Model& model, const std::string& wanted, const std::string& path) {
  std::string listing;
  std::vector<std::size_t> named;
  for (std::size_t i = 0; i < model.animations.size(); ++i) {
    if (model.animations[i].name == wanted) named.push_back(i);
    listing += (i > 0 ? ", " : "") + std::to_string(i) + " \"" + model.animations[i].name + "\"";
  }
  const std::string holds = "; the file has " + std::to_string(model.animations.size()) + ": " + listing;
  if (named.size() > 1) {
    fail(path, std::to_string(named.size()) + " animations are named \"" + wanted + "\"" + holds +
                   "; choose one by its index");
  }
  if (named.size() == 1) return &model.animations[named.front()];
  if (!wanted.empty() && std::all_of(wanted.begin(), wanted.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
      wanted.size() < 10) {
    const std::size_t index = std::stoul(wanted);
    if (index < model.animations.size()) return &model.animations[index];
  }
  fail(path, "no animation \"" + wanted + "\"" + holds);
}

struct NodeTrs {
  Trs trs;
  bool matrix = false;  // the node has a matrix instead of TRS
  Affine m;
};

NodeTrs node_transform(const gltf_input::Node& node) {
  NodeTrs out;
  if (node.matrix.size() == 16) {
    out.matrix = true;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) out.m(r, c) = node.matrix[static_cast<std::size_t>(c * 4 + r)];
    }
    return out;
  }
  if (node.translation.size() == 3) out.trs.translation = {node.translation[0], node.translation[1], node.translation[2]};
  if (node.rotation.size() == 4) out.trs.rotation = {node.rotation[0], node.rotation[1], node.rotation[2], node.rotation[3]};
  if (node.scale.size() == 3) out.trs.scale = {node.scale[0], node.scale[1], node.scale[2]};
  return out;
}

}  // namespace

GltfDocument read_gltf(std::string_view bytes, const std::string& path, const GltfReadOptions& options,
                       const Warnings& warnings) {
  // Container, JSON syntax and every value checked at its location, external buffers read safely.
  const gltf_input::Model model = gltf_input::load(bytes, path);
  const auto slash = path.find_last_of('/');
  GltfDocument document;
  document.external_files = model.external_files;
  const std::size_t node_count = model.nodes.size();
  std::vector<int> parent(node_count, -1);
  for (std::size_t i = 0; i < node_count; ++i) {
    const auto& children = model.nodes[i].children;
    for (std::size_t k = 0; k < children.size(); ++k) {
      const int c = children[k];
      const std::string at = item("nodes", i) + "/children/" + std::to_string(k);
      if (c < 0 || static_cast<std::size_t>(c) >= node_count) {
        fail_at(path, at, "node " + std::to_string(i) + " has an invalid child " + std::to_string(c));
      }
      if (static_cast<std::size_t>(c) == i) fail_at(path, at, "node " + std::to_string(i) + " is its own child");
      if (parent[static_cast<std::size_t>(c)] != -1) {
        fail_at(path, at, "node " + std::to_string(c) + " is already a child of node " +
                              std::to_string(parent[static_cast<std::size_t>(c)]) + "; a node has one parent");
      }
      parent[static_cast<std::size_t>(c)] = static_cast<int>(i);
    }
  }
  // Depth-first order of the whole forest, parents first, without recursion.
  std::vector<int> order;
  {
    std::vector<int> stack;
    for (std::size_t i = node_count; i-- > 0;) {
      if (parent[i] < 0) stack.push_back(static_cast<int>(i));
    }
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      order.push_back(n);
      const auto& children = model.nodes[static_cast<std::size_t>(n)].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
    }
    if (order.size() != node_count) {
      // Every node left out lies on a cycle or below one: name the child link that closes one.
      std::vector<bool> reached(node_count, false);
      for (int n : order) reached[static_cast<std::size_t>(n)] = true;
      std::size_t n = 0;
      while (reached[n]) ++n;
      std::vector<bool> seen(node_count, false);
      while (!seen[n]) {
        seen[n] = true;
        n = static_cast<std::size_t>(parent[n]);
      }
      const std::size_t p = static_cast<std::size_t>(parent[n]);
      const auto& children = model.nodes[p].children;
      const auto k = static_cast<std::size_t>(std::find(children.begin(), children.end(), static_cast<int>(n)) - children.begin());
      fail_at(path, item("nodes", p) + "/children/" + std::to_string(k),
              "the node hierarchy has a cycle: node " + std::to_string(n) + ", a child of node " + std::to_string(p) +
                  ", is also its ancestor");
    }
  }

  // The joints: the first skin's, or the tree under --root.
  std::vector<bool> is_joint(node_count, false);
  if (!options.root.empty()) {
    int root = -1;
    for (std::size_t i = 0; i < node_count; ++i) {
      if (model.nodes[i].name == options.root) root = static_cast<int>(i);
    }
    if (root < 0) fail(path, "no node named \"" + options.root + "\"");
    for (int n : order) {
      for (int a = n; a >= 0; a = parent[static_cast<std::size_t>(a)]) {
        if (a == root) {
          is_joint[static_cast<std::size_t>(n)] = true;
          break;
        }
      }
    }
  } else {
    if (model.skins.empty()) fail(path, "no skin to read; name the node tree to read with --root NODE");
    const auto& joints = model.skins.front().joints;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const int j = joints[k];
      if (j < 0 || static_cast<std::size_t>(j) >= node_count) {
        fail_at(path, "/skins/0/joints/" + std::to_string(k), "skin 0 names a missing node " + std::to_string(j));
      }
      is_joint[static_cast<std::size_t>(j)] = true;
    }
  }

  // The animation.
  const gltf_input::Animation* animation = nullptr;
  if (!model.animations.empty()) {
    if (options.animation.empty()) {
      animation = &model.animations.front();
    } else {
      animation = find_animation(model, options.animation, path);
    }
  } else if (!options.animation.empty()) {
    fail(path, "the file has no animations");
  }
  // (node, path) → sampler
  std::map<std::pair<int, std::string>, Sampler> samplers;
  std::string animation_at;
  if (animation != nullptr) {
    const auto a = static_cast<std::size_t>(animation - model.animations.data());
    animation_at = item("animations", a);
    for (const gltf_input::AnimationChannel& channel : animation->channels) {
      // Named by its JSON index: the model leaves out the channels without a target node.
      const std::string channel_at = animation_at + "/channels/" + std::to_string(channel.json_index);
      if (channel.target_path != "translation" && channel.target_path != "rotation" && channel.target_path != "scale") {
        continue;  // morph weights move no joint
      }
      if (channel.sampler < 0 || static_cast<std::size_t>(channel.sampler) >= animation->samplers.size()) {
        fail_at(path, channel_at + "/sampler", "an animation channel names a missing sampler " + std::to_string(channel.sampler));
      }
      if (channel.target_node < 0 || static_cast<std::size_t>(channel.target_node) >= model.nodes.size()) {
        fail_at(path, channel_at + "/target/node",
                "an animation channel targets node " + std::to_string(channel.target_node) + ", which does not exist");
      }
      const auto& s = animation->samplers[static_cast<std::size_t>(channel.sampler)];
      const std::string sampler_at = animation_at + "/samplers/" + std::to_string(channel.sampler);
      if (!s.interpolation.empty() && s.interpolation != "LINEAR" && s.interpolation != "STEP" &&
          s.interpolation != "CUBICSPLINE") {
        fail_at(path, sampler_at + "/interpolation",
                "unknown interpolation \"" + shown(s.interpolation) + "\"; glTF has LINEAR, STEP and CUBICSPLINE");
      }
      Sampler sampler;
      sampler.pointer = sampler_at;
      sampler.channel_pointer = channel_at;
      sampler.rotation = channel.target_path == "rotation";
      sampler.width = sampler.rotation ? 4 : 3;
      sampler.interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
      sampler.times = read_accessor(model, s.input, path, "animation input", sampler_at + "/input");
      sampler.values = read_accessor(model, s.output, path, "animation output", sampler_at + "/output");
      const std::size_t per_key = static_cast<std::size_t>(sampler.width) * (sampler.interpolation == "CUBICSPLINE" ? 3 : 1);
      if (sampler.times.empty() || sampler.values.size() != sampler.times.size() * per_key) {
        fail_at(path, sampler_at + "/output",
                "an animation sampler's input and output disagree in length: " + std::to_string(sampler.times.size()) +
                    " keyframes of " + channel.target_path + (sampler.interpolation == "CUBICSPLINE" ? " (CUBICSPLINE)" : "") +
                    " need " + std::to_string(sampler.times.size() * per_key) + " numbers, accessor " +
                    std::to_string(s.output) + " has " + std::to_string(sampler.values.size()));
      }
      for (std::size_t t = 1; t < sampler.times.size(); ++t) {
        if (!(sampler.times[t] > sampler.times[t - 1])) {
          fail_at(path, sampler_at + "/input",
                  "animation times must increase: keyframe " + std::to_string(t) + " of accessor " + std::to_string(s.input) +
                      " is at " + format_number(sampler.times[t]) + " s, keyframe " + std::to_string(t - 1) + " at " +
                      format_number(sampler.times[t - 1]) + " s");
        }
      }
      samplers[{channel.target_node, channel.target_path}] = std::move(sampler);
    }
  }

  // Joints: each carries the T·R·S of every node from below its parent joint down to itself.
  std::vector<JointSpec> specs;
  struct Source {
    int node;
    const char* path;  // "translation", "rotation", "scale"
    std::size_t first_dof;
  };
  std::vector<Source> sources;  // animated DoF groups, in Φ order
  std::size_t dof_cursor = 0;
  std::vector<int> joint_of_node(node_count, -1);
  std::vector<std::size_t> spec_node;  // the node of each spec
  std::set<std::string> names;
  for (int n : order) {
    if (!is_joint[static_cast<std::size_t>(n)]) continue;
    const gltf_input::Node& node = model.nodes[static_cast<std::size_t>(n)];
    JointSpec spec;
    spec.type = JointType::Custom;
    spec.name = node.name.empty() ? "node" + std::to_string(n) : node.name;
    for (int k = 2; names.contains(spec.name); ++k) spec.name = (node.name.empty() ? "node" + std::to_string(n) : node.name) + "_" + std::to_string(k);
    names.insert(spec.name);
    std::vector<int> chain;
    int a = n;
    for (; a >= 0 && (a == n || !is_joint[static_cast<std::size_t>(a)]); a = parent[static_cast<std::size_t>(a)]) chain.push_back(a);
    if (a >= 0) spec.parent = specs[static_cast<std::size_t>(joint_of_node[static_cast<std::size_t>(a)])].name;
    std::reverse(chain.begin(), chain.end());
    for (int c : chain) {
      const gltf_input::Node& link = model.nodes[static_cast<std::size_t>(c)];
      const std::string prefix = c == n ? "" : (link.name.empty() ? "node" + std::to_string(c) : link.name) + ":";
      const NodeTrs t = node_transform(link);
      const bool animated_t = samplers.contains({c, "translation"});
      const bool animated_r = samplers.contains({c, "rotation"});
      const bool animated_s = samplers.contains({c, "scale"});
      if (t.matrix && (animated_t || animated_r || animated_s)) {
        const char* animated_path = animated_t ? "translation" : animated_r ? "rotation" : "scale";
        fail_at(path, item("nodes", static_cast<std::size_t>(c)) + "/matrix",
                "node " + std::to_string(c) + " has a matrix and is animated (by " +
                    samplers.at({c, animated_path}).channel_pointer + "), which glTF forbids");
      }
      auto constant = [&](ChannelOp op, int axis, double value) {
        ChannelSpec ch;
        ch.op = op;
        ch.axis = Axis::coordinate(axis);
        ch.value = value;
        spec.channels.push_back(ch);
      };
      auto constant_quat = [&](const Quat& q) {
        if (q == Quat{0, 0, 0, 1}) return;
        ChannelSpec ch;
        ch.op = ChannelOp::Quaternion;
        ch.quat = q;
        spec.channels.push_back(ch);
      };
      if (t.matrix) {
        // A static matrix, written exactly as constants: T · U · Σ · Vᵀ.
        const Split s = split_matrix(t.m, nullptr);
        for (int i = 0; i < 3; ++i) {
          if (s.outer.translation[static_cast<std::size_t>(i)] != 0) constant(ChannelOp::Translate, i, s.outer.translation[static_cast<std::size_t>(i)]);
        }
        constant_quat(s.outer.rotation);
        for (int i = 0; i < 3; ++i) {
          if (s.outer.scale[static_cast<std::size_t>(i)] != 1) constant(ChannelOp::Scale, i, s.outer.scale[static_cast<std::size_t>(i)]);
        }
        constant_quat(s.inner);
        continue;
      }
      auto dof_channels = [&](ChannelOp op, const char* letters, const double* rest, const char* target) {
        sources.push_back({c, target, dof_cursor});
        for (int i = 0; i < 3; ++i) {
          ChannelSpec ch;
          ch.op = op;
          ch.axis = Axis::coordinate(i);
          ch.name = prefix + letters[0] + static_cast<char>('x' + i);
          spec.rest[ch.name] = rest[i];
          spec.channels.push_back(ch);
        }
        dof_cursor += 3;
      };
      if (animated_t) {
        dof_channels(ChannelOp::Translate, "t", t.trs.translation.data(), "translation");
      } else if (c == chain.front() && prefix.empty()) {
        spec.offset = {t.trs.translation[0], t.trs.translation[1], t.trs.translation[2]};
      } else if (c == chain.front()) {
        spec.offset = {t.trs.translation[0], t.trs.translation[1], t.trs.translation[2]};
      } else {
        for (int i = 0; i < 3; ++i) {
          if (t.trs.translation[static_cast<std::size_t>(i)] != 0) constant(ChannelOp::Translate, i, t.trs.translation[static_cast<std::size_t>(i)]);
        }
      }
      if (animated_r) {
        sources.push_back({c, "rotation", dof_cursor});
        ChannelSpec ch;
        ch.op = ChannelOp::Quaternion;
        ch.name = prefix + "q";
        spec.rest[ch.name + "x"] = t.trs.rotation[0];
        spec.rest[ch.name + "y"] = t.trs.rotation[1];
        spec.rest[ch.name + "z"] = t.trs.rotation[2];
        spec.rest[ch.name + "w"] = t.trs.rotation[3];
        spec.channels.push_back(ch);
        dof_cursor += 4;
      } else {
        constant_quat(t.trs.rotation);
      }
      if (animated_s) {
        dof_channels(ChannelOp::Scale, "s", t.trs.scale.data(), "scale");
      } else {
        for (int i = 0; i < 3; ++i) {
          if (t.trs.scale[static_cast<std::size_t>(i)] != 1) constant(ChannelOp::Scale, i, t.trs.scale[static_cast<std::size_t>(i)]);
        }
      }
    }
    if (spec.channels.empty()) spec.type = JointType::Fixed;
    joint_of_node[static_cast<std::size_t>(n)] = static_cast<int>(specs.size());
    specs.push_back(std::move(spec));
    spec_node.push_back(static_cast<std::size_t>(n));
  }
  if (specs.empty()) fail(path, "no joints to read");

  const auto problems = build_skeleton(specs, AngleUnit::Radian, document.skeleton);
  if (!problems.empty()) {
    fail_at(path, item("nodes", spec_node[problems.front().joint]),
            "joint \"" + specs[problems.front().joint].name + "\": " + problems.front().message);
  }
  document.skeleton.length_unit = LengthUnit::Metre;
  document.skeleton.angle_unit = AngleUnit::Degree;  // for files written from it; no angle DoFs here
  {
    const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    const auto dot = base.find('.');
    document.skeleton.name = dot == std::string::npos ? base : base.substr(0, dot);
  }

  // Resampling: the keyframe times when every sampler shares the same evenly spaced ones.
  Clip& clip = document.clip;
  clip.dof_count = document.skeleton.dof_count();
  double start = 0.0;
  double end = 0.0;
  bool any = false;
  bool uniform = true;
  const std::vector<double>* reference = nullptr;
  for (const Source& source : sources) {
    const Sampler& s = samplers.at({source.node, source.path});
    start = any ? std::min(start, s.times.front()) : s.times.front();
    end = any ? std::max(end, s.times.back()) : s.times.back();
    any = true;
    if (reference == nullptr) {
      reference = &s.times;
    } else if (s.times != *reference) {
      uniform = false;
    }
  }
  // The frames: the keyframes themselves when they are evenly spaced (their rate a whole number
  // of frames per second when every key time is that, up to float32's rounding), else resampled.
  FrameRate rate = FrameRate::per_second(30.0);
  if (reference != nullptr && reference->size() > 1 && uniform) {
    const auto& t = *reference;
    const double spacing = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    // Keyframe times are float32: allow their rounding (a few steps of 2^-24 of the time) as well.
    auto fits = [&](const FrameRate& r, double slack) {
      for (std::size_t k = 0; k < t.size(); ++k) {
        const double expected = t.front() + r.time(k);
        if (!(std::abs(t[k] - expected) <= std::max(slack, 8 * std::ldexp(std::abs(expected), -24)))) return false;
      }
      return true;
    };
    uniform = fits(FrameRate::period(spacing), 1e-4 * spacing);
    const FrameRate whole = FrameRate::per_second(std::max(1.0, std::round(1.0 / spacing)));
    if (uniform) rate = fits(whole, 0.0) ? whole : FrameRate::period(spacing);
  } else {
    uniform = false;
  }
  if (options.sample_times || options.resample) {
    uniform = false;
    if (options.resample) rate = *options.resample;
  } else if (!uniform && reference != nullptr && reference->size() > 1) {
    warnings(path + ": the keyframes are not evenly spaced or differ between channels; resampled at 30 fps");
  }
  // Resampling must not make more frames than the data can justify (and the count must fit).
  std::size_t keyframes = 0;
  for (const auto& [key, sampler] : samplers) keyframes += sampler.times.size();
  // The bound is on the values resampling makes (frames × animated channels), against the
  // keyframes the file holds.
  const double limit = std::max(1e6, 100.0 * static_cast<double>(keyframes)) /
                       static_cast<double>(std::max<std::size_t>(sources.size(), 1));
  const double resampled_frames = options.sample_times ? static_cast<double>(options.sample_times->size())
                                                       : (end - start) * rate.fps();
  if (!uniform && any && !(resampled_frames <= std::max(limit, 1.0))) {
    fail_at(path, animation_at, "resampling " + format_number(end - start) + " s at " + format_number(rate.fps()) +
                   " fps would make " + format_number(resampled_frames, 3) + " frames from " +
                   std::to_string(keyframes) + " keyframes; resample at a lower rate");
  }
  std::size_t frames = 1;
  if (options.sample_times) {
    frames = options.sample_times->size();
  } else if (any) {
    // The last frame is kept when it falls on the grid, up to the rounding of the times.
    frames = uniform ? reference->size()
                     : static_cast<std::size_t>(std::floor((end - start) * rate.fps() + kOnTheGrid)) + 1;
    if (!uniform && reference == nullptr) frames = 1;
  }
  clip.rate = rate;
  // Frame f's time in the animation's own clock.
  auto frame_time = [&](std::size_t f) {
    if (options.sample_times) return start + (*options.sample_times)[f];
    return uniform ? (*reference)[f] : start + rate.time(f);
  };
  const std::vector<double> rest = document.skeleton.rest_pose();
  std::vector<const Sampler*> source_samplers;
  for (const Source& source : sources) source_samplers.push_back(&samplers.at({source.node, source.path}));
  clip.values.reserve(frames * clip.dof_count);
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = frame_time(f);
    std::span<double> phi = clip.append_frame(rest);
    for (std::size_t k = 0; k < sources.size(); ++k) source_samplers[k]->sample(t, phi.data() + sources[k].first_dof);
  }
  for (std::uint32_t q : document.skeleton.quaternion_dofs) {
    for (std::size_t f = 0; f < frames; ++f) {
      double* v = clip.values.data() + f * clip.dof_count + q;
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      if (!(n > 0)) {
        const std::string message = "a zero rotation quaternion in the animation at frame " + std::to_string(f);
        for (std::size_t k = 0; k < sources.size(); ++k) {
          if (sources[k].first_dof == q) fail_at(path, source_samplers[k]->pointer + "/output", message);
        }
        fail(path, message);
      }
      for (int i = 0; i < 4; ++i) v[i] /= n;
    }
  }
  return document;
}

}  // namespace posec
