// What posec reads of a glTF document, as gltf_input::load leaves it: every index in range and every
// required value present (checked at its JSON pointer before), each buffer's bytes at hand. Only the
// parts that become a skeleton, a clip and a skinned mesh: nodes, skins, meshes, animations, accessors,
// buffer views, buffers.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace posec::gltf_input {

// glTF's accessor component types.
constexpr int kByte = 5120;
constexpr int kUnsignedByte = 5121;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;

// The component types of indices (of vertices, joints, sparse elements).
constexpr bool is_unsigned_integer(int component_type) {
  return component_type == kUnsignedByte || component_type == kUnsignedShort || component_type == kUnsignedInt;
}

// How far from 1 the length of a quaternion glTF asks to be unit may be (glTF-Validator's tolerance).
constexpr double kUnitQuaternionSlack = 0.00769;

struct Node {
  std::string name;
  std::vector<int> children;
  // As the file gives them (empty when absent): 16 numbers column-major, or T, R (x, y, z, w) and S.
  std::vector<double> matrix;
  std::vector<double> translation;
  std::vector<double> rotation;
  std::vector<double> scale;
  int mesh = -1;  // -1: none
  int skin = -1;
};

struct Skin {
  std::vector<int> joints;
  int inverse_bind_matrices = -1;  // accessor; -1: identities
};

struct Primitive {
  std::vector<std::pair<std::string, int>> attributes;  // name, accessor; in the file's order
  int indices = -1;                                     // accessor; -1: the vertices in order
  int mode = 4;                                         // glTF's TRIANGLES by default
  [[nodiscard]] int attribute(std::string_view name) const {
    for (const auto& [key, accessor] : attributes) {
      if (key == name) return accessor;
    }
    return -1;
  }
};

struct Mesh {
  std::vector<Primitive> primitives;
};

struct AnimationSampler {
  int input = -1;   // accessor
  int output = -1;  // accessor
  std::string interpolation = "LINEAR";
};

// A channel with a target node (one without, which glTF allows, moves nothing and is left out).
struct AnimationChannel {
  std::size_t json_index = 0;  // its index in the file's "channels", for error pointers
  int sampler = -1;
  int target_node = -1;
  std::string target_path;
};

struct Animation {
  std::string name;
  std::vector<AnimationChannel> channels;
  std::vector<AnimationSampler> samplers;
};

// glTF's sparse storage: `count` elements replaced, their indices (increasing) and values each in a
// buffer view.
struct SparsePart {
  std::size_t count = 0;
  int indices_view = -1;
  std::size_t indices_offset = 0;
  int indices_type = 0;  // kUnsignedByte, kUnsignedShort or kUnsignedInt
  int values_view = -1;
  std::size_t values_offset = 0;
};

struct Accessor {
  int buffer_view = -1;  // -1: none (zeros, before any sparse replacement)
  std::size_t byte_offset = 0;
  int component_type = 0;
  int components = 0;  // per element: 1 for SCALAR … 16 for MAT4
  std::size_t count = 0;
  bool normalized = false;
  bool sparse = false;
  SparsePart sparse_part;  // when sparse
};

// A buffer view's EXT_meshopt_compression: where its compressed bytes are and how to decode them.
struct MeshoptSource {
  int buffer = -1;  // -1: the view is not compressed
  std::size_t byte_offset = 0;
  std::size_t byte_length = 0;
  std::size_t byte_stride = 0;
  std::size_t count = 0;
  std::string mode;              // ATTRIBUTES, TRIANGLES, INDICES
  std::string filter = "NONE";   // NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL
};

struct BufferView {
  int buffer = -1;
  std::size_t byte_offset = 0;
  std::size_t byte_length = 0;
  std::size_t byte_stride = 0;  // 0: tightly packed
  MeshoptSource meshopt;
};

// A buffer's bytes: decoded from a data URI or read from a file (owned), or a GLB's BIN chunk
// (borrowed from the bytes given to load, which must outlive the model).
struct Buffer {
  std::vector<unsigned char> owned;
  std::span<const unsigned char> borrowed;
  bool is_borrowed = false;

  [[nodiscard]] std::span<const unsigned char> bytes() const {
    return is_borrowed ? borrowed : std::span<const unsigned char>(owned);
  }
};

struct Model {
  std::vector<Node> nodes;
  int scene = -1;                // the default scene ("scene", else the first); -1: the file has none
  std::vector<int> scene_nodes;  // its root nodes
  std::vector<Skin> skins;
  std::vector<Mesh> meshes;
  std::vector<Animation> animations;
  std::vector<Accessor> accessors;
  std::vector<BufferView> buffer_views;
  std::vector<Buffer> buffers;
  std::vector<std::string> external_files;  // the buffer files read, as <folder>/<name>
};

}  // namespace posec::gltf_input
