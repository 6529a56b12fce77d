// glTF 2.0 writer: nodes for joints (and `.split` helpers for joints that are not T·R·S), a skin, a
// mesh that shows the skeleton, and one animation per clip with every channel sampled per frame.
// The binary data is laid out first, then the JSON names it, then both are written in one pass.
#include <algorithm>
#include <barrier>
#include <cmath>
#include <cstring>
#include <exception>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "model/trs.hpp"
#include "posec/model/fk.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/version.hpp"

namespace posec {

namespace {

using nlohmann::ordered_json;

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

// The joint's local matrix in glTF space: lengths in metres (times --scale), roots turned to +Y up.
struct SceneTransform {
  double length = 1.0;
  bool z_up = false;

  [[nodiscard]] Affine apply(const Affine& local, bool root) const {
    Affine m = local;
    for (int r = 0; r < 3; ++r) m(r, 3) *= length;
    if (!root || !z_up) return m;
    // Z-up to Y-up: (x, y, z) → (x, z, −y), a rotation of −90° about X.
    Affine c;
    c.m[5] = 0;
    c.m[6] = 1;
    c.m[9] = -1;
    c.m[10] = 0;
    return c * m;
  }
  // The same for a block of local transforms already split into T·R·S, frame i of component k at
  // trs[k * stride + i] (local_trs_batch's layout).
  void apply(double* trs, std::size_t stride, std::size_t count, bool root) const {
    if (length != 1.0) {
      for (std::size_t k = 0; k < 3; ++k) {
        for (std::size_t i = 0; i < count; ++i) trs[k * stride + i] *= length;
      }
    }
    if (!root || !z_up) return;
    // The −90° turn about X as a quaternion, applied on the left.
    const double h = std::sqrt(0.5);
    double* const t = trs;
    double* const q = trs + 3 * stride;
    for (std::size_t i = 0; i < count; ++i) {
      const double y = t[stride + i];
      t[stride + i] = t[2 * stride + i];
      t[2 * stride + i] = -y;
      const double x = q[i], qy = q[stride + i], qz = q[2 * stride + i], w = q[3 * stride + i];
      q[i] = h * x - h * w;
      q[stride + i] = h * qy + h * qz;
      q[2 * stride + i] = h * qz - h * qy;
      q[3 * stride + i] = h * w + h * x;
    }
  }
  [[nodiscard]] Trs apply(const Trs& trs, bool root) const {
    double soa[kTrsComponents] = {trs.translation[0], trs.translation[1], trs.translation[2], trs.rotation[0],
                                  trs.rotation[1],    trs.rotation[2],    trs.rotation[3],    trs.scale[0],
                                  trs.scale[1],       trs.scale[2]};
    apply(soa, 1, 1, root);
    return trs_at(soa, 1, 0);
  }
};

// Binary data: pieces appended in order, each padded to 4 bytes; bufferViews point into it.
class BinaryLayout {
 public:
  // Registers `bytes` (kept alive by the caller until written) and returns its bufferView index.
  int add(const void* data, std::size_t bytes, int target, ordered_json& views) {
    ordered_json view = {{"buffer", 0}, {"byteOffset", size_}, {"byteLength", bytes}};
    if (target != 0) view["target"] = target;
    views.push_back(std::move(view));
    pieces_.push_back({static_cast<const char*>(data), bytes});
    size_ += (bytes + 3) & ~std::size_t{3};
    return static_cast<int>(views.size()) - 1;
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  template <typename Sink>
  void write(Sink&& sink) const {
    static const char zeros[4] = {0, 0, 0, 0};
    for (const auto& [data, bytes] : pieces_) {
      sink(std::string_view(data, bytes));
      const std::size_t pad = ((bytes + 3) & ~std::size_t{3}) - bytes;
      if (pad != 0) sink(std::string_view(zeros, pad));
    }
  }

 private:
  std::vector<std::pair<const char*, std::size_t>> pieces_;
  std::size_t size_ = 0;
};

int add_accessor(ordered_json& accessors, int view, int component, std::size_t count, const char* type,
                 const std::vector<float>* min = nullptr, const std::vector<float>* max = nullptr) {
  ordered_json accessor = {{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}};
  if (min != nullptr) {
    accessor["min"] = ordered_json::array();
    accessor["max"] = ordered_json::array();
    for (float v : *min) accessor["min"].push_back(static_cast<double>(v));
    for (float v : *max) accessor["max"].push_back(static_cast<double>(v));
  }
  accessors.push_back(std::move(accessor));
  return static_cast<int>(accessors.size()) - 1;
}

// Whether a joint's local matrix is T·R·S by its channels alone: translations, then rotations, then
// scales along coordinate axes. Other joints are checked frame by frame.
// One animated property of a node; `varying` once it has left the rest value (or always, with
// --keep-constant), and only then are its values stored.
struct Track {
  bool varying = false;
  std::vector<float> values;
};

struct NodeTracks {
  Track translation;  // frames × 3
  Track rotation;     // frames × 4
  Track scale;        // frames × 3
};

void push(std::vector<float>& out, const double* v, int n) {
  for (int i = 0; i < n; ++i) out.push_back(static_cast<float>(v[i]));
}

Affine inverse(const Affine& m, bool& ok) {
  const double a[9] = {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
  const double det = a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
                     a[2] * (a[3] * a[7] - a[4] * a[6]);
  ok = std::abs(det) > 1e-300;
  Affine r;
  if (!ok) return r;
  const double inv[9] = {(a[4] * a[8] - a[5] * a[7]) / det, (a[2] * a[7] - a[1] * a[8]) / det,
                         (a[1] * a[5] - a[2] * a[4]) / det, (a[5] * a[6] - a[3] * a[8]) / det,
                         (a[0] * a[8] - a[2] * a[6]) / det, (a[2] * a[3] - a[0] * a[5]) / det,
                         (a[3] * a[7] - a[4] * a[6]) / det, (a[1] * a[6] - a[0] * a[7]) / det,
                         (a[0] * a[4] - a[1] * a[3]) / det};
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) r(row, c) = inv[row * 3 + c];
    r(row, 3) = -(inv[row * 3] * m(0, 3) + inv[row * 3 + 1] * m(1, 3) + inv[row * 3 + 2] * m(2, 3));
  }
  return r;
}

std::string unique_name(const std::string& wanted, const std::set<std::string>& taken) {
  std::string name = wanted;
  for (int n = 2; taken.contains(name); ++n) name = wanted + std::to_string(n);
  return name;
}

struct MeshData {
  std::vector<float> positions;
  std::vector<std::uint16_t> joints;
  std::vector<float> weights;
  std::vector<std::uint32_t> indices;

  void vertex(const Vec3& p, std::uint16_t joint) {
    push_pos(p);
    // One influence; unused ones are joint 0 with weight 0, as glTF asks.
    joints.insert(joints.end(), {joint, 0, 0, 0});
    weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
  }
  void push_pos(const Vec3& p) {
    for (double v : p) positions.push_back(static_cast<float>(v));
  }
  [[nodiscard]] std::uint32_t count() const { return static_cast<std::uint32_t>(positions.size() / 3); }
};

Vec3 transform_point(const Affine& m, const Vec3& p) {
  return {m(0, 0) * p[0] + m(0, 1) * p[1] + m(0, 2) * p[2] + m(0, 3),
          m(1, 0) * p[0] + m(1, 1) * p[1] + m(1, 2) * p[2] + m(1, 3),
          m(2, 0) * p[0] + m(2, 1) * p[1] + m(2, 2) * p[2] + m(2, 3)};
}

// A thin double pyramid from each joint to each child, weighted to the parent.
void bone_mesh(const Skeleton& skeleton, const std::vector<Affine>& world, MeshData& mesh) {
  const std::size_t n = skeleton.joints.size();
  for (std::size_t j = 0; j < n; ++j) {
    const auto parent = skeleton.joints[j].parent;
    if (parent < 0) continue;
    const Affine& pw = world[static_cast<std::size_t>(parent)];
    const Vec3 a = {pw(0, 3), pw(1, 3), pw(2, 3)};
    const Vec3 b = {world[j](0, 3), world[j](1, 3), world[j](2, 3)};
    const Vec3 d = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(length > 1e-9)) continue;
    const Vec3 dir = {d[0] / length, d[1] / length, d[2] / length};
    const Vec3 helper = std::abs(dir[1]) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
    Vec3 u = {dir[1] * helper[2] - dir[2] * helper[1], dir[2] * helper[0] - dir[0] * helper[2],
              dir[0] * helper[1] - dir[1] * helper[0]};
    const double un = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    u = {u[0] / un, u[1] / un, u[2] / un};
    const Vec3 v = {dir[1] * u[2] - dir[2] * u[1], dir[2] * u[0] - dir[0] * u[2], dir[0] * u[1] - dir[1] * u[0]};
    const double w = 0.08 * length;
    const std::uint32_t base = mesh.count();
    const auto joint = static_cast<std::uint16_t>(parent);
    mesh.vertex(a, joint);
    mesh.vertex(b, joint);
    const double ring[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
    for (const auto& r : ring) {
      const Vec3 p = {a[0] + 0.2 * d[0] + w * (r[0] * u[0] + r[1] * v[0]),
                      a[1] + 0.2 * d[1] + w * (r[0] * u[1] + r[1] * v[1]),
                      a[2] + 0.2 * d[2] + w * (r[0] * u[2] + r[1] * v[2])};
      mesh.vertex(p, joint);
    }
    for (std::uint32_t k = 0; k < 4; ++k) {
      const std::uint32_t r0 = base + 2 + k;
      const std::uint32_t r1 = base + 2 + (k + 1) % 4;
      mesh.indices.insert(mesh.indices.end(), {base, r1, r0, base + 1, r0, r1});
    }
  }
}

// Each joint's "box" (in its own frame), weighted to the joint.
void box_mesh(const Skeleton& skeleton, const std::vector<Affine>& world, double length, MeshData& mesh) {
  static const std::uint32_t faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const auto& box = skeleton.joints[j].spec.box;
    if (!box) continue;
    const std::uint32_t base = mesh.count();
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3 local = {((corner & 1) ? box->max.x : box->min.x) * length,
                          ((corner & 2) ? box->max.y : box->min.y) * length,
                          ((corner & 4) ? box->max.z : box->min.z) * length};
      mesh.vertex(transform_point(world[j], local), static_cast<std::uint16_t>(j));
    }
    for (const auto& f : faces) mesh.indices.insert(mesh.indices.end(), {base + f[0], base + f[1], base + f[2]});
  }
}

std::string base64(std::string_view bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void append_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

std::string stem_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = base.find_last_of('.');
  return dot == std::string::npos ? base : base.substr(0, dot);
}

}  // namespace

bool gltf_streamable(const Skeleton& skeleton) {
  return std::all_of(skeleton.joints.begin(), skeleton.joints.end(),
                     [&](const Joint& joint) { return trs_by_construction(skeleton, joint); });
}

void write_gltf(const std::string& path, const Skeleton& skeleton, std::span<const GltfClip> clips,
                const GltfWriteOptions& options) {
  const std::size_t n = skeleton.joints.size();
  if (n > 65535 && options.mesh != GltfMesh::None) {
    throw InputError(in_file(path, "a glTF skinned mesh addresses at most 65535 joints; this skeleton has " +
                                       std::to_string(n) + " (use --mesh none)"));
  }
  SceneTransform space;
  space.length = metres_per(skeleton.length_unit) * options.scale;
  space.z_up = options.up == UpAxis::Z;

  auto local = [&](std::size_t j, std::span<const double> phi) {
    return space.apply(local_matrix(skeleton, j, phi), skeleton.joints[j].parent < 0);
  };
  // A joint that is T·R·S by construction gets its TRS from its channels, without the matrix and its
  // decomposition: most of the cost of a long clip.
  std::vector<bool> direct(n);
  for (std::size_t j = 0; j < n; ++j) direct[j] = trs_by_construction(skeleton, skeleton.joints[j]);
  // The batched kernel even for one frame, so that the rest pose and the frames compare exactly.
  auto local_node_trs = [&](std::size_t j, std::span<const double> phi) {
    if (!direct[j]) return *decompose_trs(local(j, phi), 1.0);
    return space.apply(local_trs_one(skeleton, j, phi), skeleton.joints[j].parent < 0);
  };
  // A joint no DoF drives (a BVH End Site, a fixed joint) has its rest transform at every frame, so
  // its channels are all left out, unless constants are kept. Likewise a T·R·S joint that no DoF
  // translates (scales) keeps its rest translation (scale): those tracks are not even compared.
  std::vector<bool> still(n);
  std::vector<bool> fixed_translation(n);
  std::vector<bool> fixed_scale(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    const auto first = skeleton.channels.begin() + joint.first_channel;
    const auto last = first + joint.channel_count;
    const auto driven = [&](auto op_matches) {
      return std::any_of(first, last, [&](const Channel& ch) { return ch.dof >= 0 && op_matches(ch.op); });
    };
    still[j] = !options.keep_constant && !driven([](ChannelOp) { return true; });
    fixed_translation[j] = !options.keep_constant && !driven([](ChannelOp op) { return op == ChannelOp::Translate; });
    fixed_scale[j] = !options.keep_constant &&
                     !driven([](ChannelOp op) { return op == ChannelOp::Scale || op == ChannelOp::Volume; });
  }

  // The bind pose: the rest pose, or a frame of the first clip.
  std::vector<double> bind_phi = skeleton.rest_pose();
  if (options.bind_frame) {
    if (!clips.empty() && clips.front().clip == nullptr) {
      throw InputError(in_file(path, "--bind-frame needs the whole clip; this one is streamed"));
    }
    if (clips.empty() || *options.bind_frame >= clips.front().clip->frame_count()) {
      const std::size_t frames = clips.empty() ? 0 : clips.front().clip->frame_count();
      throw InputError(in_file(path, "--bind-frame " + std::to_string(*options.bind_frame) +
                                         " is past the first clip's last frame (it has " + std::to_string(frames) +
                                         " frame" + (frames == 1 ? "" : "s") + ", 0 to " +
                                         std::to_string(frames == 0 ? 0 : frames - 1) + ")"));
    }
    const auto frame = clips.front().clip->frame(*options.bind_frame);
    bind_phi.assign(frame.begin(), frame.end());
  }

  // Which joints need a helper node: those whose local matrix is not T·R·S at some frame.
  std::vector<bool> split(n, false);
  for (std::size_t j = 0; j < n; ++j) {
    if (direct[j]) continue;
    auto check = [&](std::span<const double> phi, const std::string& where) {
      const Affine m = local(j, phi);
      const double residual = trs_residual(m);
      if (residual <= 1e-9 && decompose_trs(m)) return;
      if (!options.split) {
        throw InputError(in_file(path, "joint \"" + skeleton.joints[j].name + "\" is not translation·rotation·scale at " +
                                           where + " (columns off orthogonal by " + format_number(residual, 3) +
                                           "); without --no-split posec writes it exactly over two nodes"));
      }
      split[j] = true;
    };
    check(bind_phi, "the bind pose");
    for (const GltfClip& c : clips) {
      if (c.clip == nullptr) {
        throw InputError(in_file(path, "joint \"" + skeleton.joints[j].name +
                                           "\" is not T·R·S by construction, so its clip cannot be streamed"));
      }
      for (std::size_t f = 0; f < c.clip->frame_count() && !split[j]; ++f) {
        check(c.clip->frame(f), "frame " + std::to_string(f) + " of " + c.name);
      }
    }
  }

  // Nodes: per joint, an optional `.split` helper and the joint's own node.
  std::set<std::string> taken;
  for (const Joint& joint : skeleton.joints) taken.insert(joint.name);
  std::vector<int> joint_node(n), outer_node(n);  // outer: the helper, or the joint's node
  std::vector<std::string> node_names;
  std::vector<int> node_parent;
  std::size_t roots = 0;
  for (std::size_t j = 0; j < n; ++j) roots += skeleton.joints[j].parent < 0 ? 1 : 0;
  int common_root = -1;
  if (roots > 1) {
    // glTF wants every joint of a skin under one common root.
    common_root = 0;
    node_names.push_back(unique_name("posec.root", taken));
    node_parent.push_back(-1);
  }
  for (std::size_t j = 0; j < n; ++j) {
    const auto parent = skeleton.joints[j].parent;
    const int parent_node = parent < 0 ? common_root : joint_node[static_cast<std::size_t>(parent)];
    if (split[j]) {
      outer_node[j] = static_cast<int>(node_names.size());
      node_names.push_back(unique_name(skeleton.joints[j].name + ".split", taken));
      taken.insert(node_names.back());
      node_parent.push_back(parent_node);
      joint_node[j] = static_cast<int>(node_names.size());
      node_names.push_back(skeleton.joints[j].name);
      node_parent.push_back(outer_node[j]);
    } else {
      outer_node[j] = joint_node[j] = static_cast<int>(node_names.size());
      node_names.push_back(skeleton.joints[j].name);
      node_parent.push_back(parent_node);
    }
  }
  const std::size_t node_count = node_names.size();

  // Rest TRS of every node, from the bind pose.
  std::vector<Trs> rest(node_count);
  std::vector<Split> rest_split(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (split[j]) {
      rest_split[j] = split_matrix(local(j, bind_phi), nullptr);
      rest[static_cast<std::size_t>(outer_node[j])] = rest_split[j].outer;
      rest[static_cast<std::size_t>(joint_node[j])].rotation = rest_split[j].inner;
    } else {
      rest[static_cast<std::size_t>(joint_node[j])] = local_node_trs(j, bind_phi);
    }
  }
  // World matrices of the bind pose in glTF space, from the same local matrices as the nodes.
  std::vector<Affine> bind_world(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Affine l = local(j, bind_phi);
    const auto parent = skeleton.joints[j].parent;
    bind_world[j] = parent < 0 ? l : bind_world[static_cast<std::size_t>(parent)] * l;
  }

  ordered_json views = ordered_json::array();
  ordered_json accessors = ordered_json::array();
  BinaryLayout layout;

  // Skin: inverse bind matrices, column-major.
  std::vector<float> ibm(n * 16);
  for (std::size_t j = 0; j < n; ++j) {
    bool ok = false;
    const Affine inv = inverse(bind_world[j], ok);
    if (!ok) {
      throw InputError(in_file(path, "joint \"" + skeleton.joints[j].name +
                                         "\" has a singular bind matrix (a zero scale at the bind pose)"));
    }
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) {
        ibm[j * 16 + static_cast<std::size_t>(c) * 4 + static_cast<std::size_t>(r)] =
            r == 3 ? (c == 3 ? 1.0f : 0.0f) : static_cast<float>(inv(r, c));
      }
    }
  }
  const int ibm_accessor = add_accessor(accessors, layout.add(ibm.data(), ibm.size() * 4, 0, views), kFloat, n, "MAT4");

  MeshData mesh;
  if (options.mesh == GltfMesh::Bones) bone_mesh(skeleton, bind_world, mesh);
  if (options.mesh == GltfMesh::Boxes) box_mesh(skeleton, bind_world, space.length, mesh);
  ordered_json meshes = ordered_json::array();
  if (!mesh.indices.empty()) {
    std::vector<float> lo(3, INFINITY), hi(3, -INFINITY);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], mesh.positions[i]);
      hi[i % 3] = std::max(hi[i % 3], mesh.positions[i]);
    }
    const std::size_t vertices = mesh.count();
    const int position = add_accessor(
        accessors, layout.add(mesh.positions.data(), mesh.positions.size() * 4, kArrayBuffer, views), kFloat,
        vertices, "VEC3", &lo, &hi);
    const int joints = add_accessor(
        accessors, layout.add(mesh.joints.data(), mesh.joints.size() * 2, kArrayBuffer, views), kUnsignedShort,
        vertices, "VEC4");
    const int weights = add_accessor(
        accessors, layout.add(mesh.weights.data(), mesh.weights.size() * 4, kArrayBuffer, views), kFloat,
        vertices, "VEC4");
    const int indices = add_accessor(
        accessors, layout.add(mesh.indices.data(), mesh.indices.size() * 4, kElementArrayBuffer, views),
        kUnsignedInt, mesh.indices.size(), "SCALAR");
    meshes.push_back({{"name", node_names.empty() ? "skeleton" : skeleton.name.empty() ? "skeleton" : skeleton.name},
                      {"primitives", ordered_json::array({{{"attributes", {{"POSITION", position}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}},
                                                          {"indices", indices},
                                                          {"mode", 4}}})}});
  }

  // Animations: every node's channels sampled at every frame. A track stores nothing while it stays
  // at its node's rest value; the first frame that leaves it fills in the frames before. So memory
  // goes to the channels that are written, and nothing else.
  std::vector<std::vector<NodeTracks>> tracks(clips.size());
  std::vector<std::vector<float>> times(clips.size());
  ordered_json animations = ordered_json::array();
  unsigned workers = options.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : options.threads;
  workers = static_cast<unsigned>(std::min<std::size_t>(workers, n));
  for (std::size_t a = 0; a < clips.size(); ++a) {
    const Clip* const whole = clips[a].clip;
    const std::size_t expected = whole != nullptr ? whole->frame_count() : clips[a].feed->expected_frames();
    auto& node_tracks = tracks[a];
    node_tracks.resize(node_count);
    // Frames f0 … f0 + count − 1 of a track, component k of frame i at columns[k * stride + i],
    // compared with the rest value as the floats they become.
    auto record_block = [&]<int Width>(Track& track, std::size_t count, const double* rest_value, std::size_t f0,
                                       const double* columns, std::size_t stride) {
      std::size_t i = 0;
      if (!track.varying) {
        for (; i < count && !options.keep_constant; ++i) {
          bool same = true;
          for (int k = 0; k < Width; ++k) {
            same &= static_cast<float>(columns[k * stride + i]) == static_cast<float>(rest_value[k]);
          }
          if (!same) break;
        }
        if (i == count) return;
        track.varying = true;
        track.values.reserve(std::max(expected, f0 + count) * static_cast<std::size_t>(Width));
        for (std::size_t k = 0; k < f0 + i; ++k) push(track.values, rest_value, Width);
      }
      const std::size_t filled = track.values.size();
      track.values.resize(filled + (count - i) * static_cast<std::size_t>(Width));
      float* out = track.values.data() + filled;
      for (; i < count; ++i) {
        for (int k = 0; k < Width; ++k) *out++ = static_cast<float>(columns[k * stride + i]);
      }
    };
    // One frame f, its components at v.
    auto record3 = [&](Track& track, const double* v, const double* rest_value, std::size_t f) {
      record_block.template operator()<3>(track, 1, rest_value, f, v, 1);
    };
    auto record4 = [&](Track& track, const double* v, const double* rest_value, std::size_t f) {
      record_block.template operator()<4>(track, 1, rest_value, f, v, 1);
    };
    // Joints are independent of each other over a clip, so workers take joints; each joint's frames
    // run in order, which continuity needs. The clip goes a block of frames at a time, all workers
    // on each block while it is in cache (going joint by joint over the whole clip would read the
    // whole motion array once per joint). The result does not depend on the number of workers.
    constexpr std::size_t kBlockFrames = 256;
    std::vector<Split> previous_split(rest_split.begin(), rest_split.end());
    std::vector<Quat> previous(n);
    for (std::size_t j = 0; j < n; ++j) previous[j] = rest[static_cast<std::size_t>(joint_node[j])].rotation;
    // The block in hand: frames [block_first, block_first + block_count), Φ rows from block_values.
    const double* block_values = nullptr;
    std::size_t block_first = 0;
    std::size_t block_count = 0;
    const std::size_t dofs = skeleton.dof_count();
    // Per worker, the block's TRS of the joint in hand, for joints that get it from their channels.
    std::vector<std::vector<double>> block_trs(workers, std::vector<double>(kTrsComponents * kBlockFrames));
    auto animate_joint = [&](std::size_t j, std::vector<double>& direct_trs) {
      static const double zero[3] = {0, 0, 0};
      static const double one[3] = {1, 1, 1};
      if (still[j]) return;
      const std::size_t node = static_cast<std::size_t>(joint_node[j]);
      NodeTracks& own = node_tracks[node];
      if (direct[j]) {
        const std::size_t stride = direct_trs.size() / kTrsComponents;
        double* const trs = direct_trs.data();
        local_trs_batch(skeleton, j, block_values, dofs, block_count, trs, stride);
        space.apply(trs, stride, block_count, skeleton.joints[j].parent < 0);
        double* const q = trs + 3 * stride;
        Quat last = previous[j];
        for (std::size_t i = 0; i < block_count; ++i) {
          Quat r = {q[i], q[stride + i], q[2 * stride + i], q[3 * stride + i]};
          r = continuous(r, last);
          for (std::size_t k = 0; k < 4; ++k) q[k * stride + i] = r[k];
          last = r;
        }
        previous[j] = last;
        const Trs& node_rest = rest[node];
        if (!fixed_translation[j]) {
          record_block.template operator()<3>(own.translation, block_count, node_rest.translation.data(),
                                              block_first, trs, stride);
        }
        record_block.template operator()<4>(own.rotation, block_count, node_rest.rotation.data(), block_first, q,
                                            stride);
        if (!fixed_scale[j]) {
          record_block.template operator()<3>(own.scale, block_count, node_rest.scale.data(), block_first,
                                              trs + 7 * stride, stride);
        }
        return;
      }
      for (std::size_t i = 0; i < block_count; ++i) {
        const std::size_t f = block_first + i;
        const std::span<const double> phi(block_values + i * dofs, dofs);
        if (split[j]) {
          const Split s = split_matrix(local(j, phi), &previous_split[j]);
          previous_split[j] = s;
          const Trs& outer_rest = rest[static_cast<std::size_t>(outer_node[j])];
          NodeTracks& outer = node_tracks[static_cast<std::size_t>(outer_node[j])];
          record3(outer.translation, s.outer.translation.data(), outer_rest.translation.data(), f);
          record4(outer.rotation, s.outer.rotation.data(), outer_rest.rotation.data(), f);
          record3(outer.scale, s.outer.scale.data(), outer_rest.scale.data(), f);
          record3(own.translation, zero, zero, f);
          record4(own.rotation, s.inner.data(), rest[node].rotation.data(), f);
          record3(own.scale, one, one, f);
          continue;
        }
        Trs trs = local_node_trs(j, phi);
        trs.rotation = continuous(trs.rotation, previous[j]);
        previous[j] = trs.rotation;
        record3(own.translation, trs.translation.data(), rest[node].translation.data(), f);
        record4(own.rotation, trs.rotation.data(), rest[node].rotation.data(), f);
        record3(own.scale, trs.scale.data(), rest[node].scale.data(), f);
      }
    };
    auto animate_block = [&](unsigned w) {
      for (std::size_t j = w; j < n; j += workers) animate_joint(j, block_trs[w]);
    };
    // Blocks come one after another, each done by all workers together: a whole clip a cache-sized
    // block at a time, or a feed as its frames arrive.
    std::vector<double> fed;
    auto next_block = [&]() -> bool {
      block_first += block_count;
      if (whole != nullptr) {
        block_count = std::min(kBlockFrames, whole->frame_count() - block_first);
        block_values = whole->values.data() + block_first * dofs;
      } else {
        block_count = clips[a].feed->next(fed);
        block_values = fed.data();
      }
      for (auto& buffer : block_trs) buffer.resize(std::max(buffer.size(), kTrsComponents * block_count));
      return block_count > 0;
    };
    {
      // Workers wait at the barrier for each block; `finished` tells them there is none left. An
      // exception anywhere ends the loop only after every worker is out of it.
      bool finished = false;
      std::vector<std::exception_ptr> errors(workers);
      std::barrier sync(static_cast<std::ptrdiff_t>(workers));
      auto guarded_block = [&](unsigned w) {
        try {
          animate_block(w);
        } catch (...) {
          errors[w] = std::current_exception();
        }
      };
      {
        std::vector<std::jthread> pool;
        for (unsigned w = 1; w < workers; ++w) {
          pool.emplace_back([&, w] {
            while (true) {
              sync.arrive_and_wait();
              if (finished) return;
              guarded_block(w);
              sync.arrive_and_wait();
            }
          });
        }
        while (true) {
          bool more = false;
          try {
            more = next_block();
          } catch (...) {
            errors[0] = std::current_exception();
          }
          if (!more) break;
          sync.arrive_and_wait();
          guarded_block(0);
          sync.arrive_and_wait();
          if (std::any_of(errors.begin(), errors.end(), [](const auto& e) { return e != nullptr; })) break;
          if (options.progress) options.progress(block_first + block_count, std::max(expected, block_first + block_count));
        }
        finished = true;
        sync.arrive_and_wait();
      }
      for (const auto& error : errors) {
        if (error) std::rethrow_exception(error);
      }
    }
    const std::size_t frames = block_first;
    const FrameRate rate = whole != nullptr ? whole->rate : clips[a].feed->rate();
    times[a].resize(frames);
    for (std::size_t f = 0; f < frames; ++f) times[a][f] = static_cast<float>(rate.time(f));
    std::vector<float> tmin = {times[a].front()}, tmax = {times[a].back()};
    const int input = add_accessor(accessors, layout.add(times[a].data(), frames * 4, 0, views), kFloat, frames,
                                   "SCALAR", &tmin, &tmax);
    ordered_json samplers = ordered_json::array();
    ordered_json channels = ordered_json::array();
    auto add_channel = [&](std::size_t node, const char* target, const std::vector<float>& values, const char* type) {
      const int output = add_accessor(accessors, layout.add(values.data(), values.size() * 4, 0, views), kFloat,
                                      frames, type);
      samplers.push_back({{"input", input}, {"interpolation", "LINEAR"}, {"output", output}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", target}}}});
    };
    for (std::size_t node = 0; node < node_count; ++node) {
      if (static_cast<int>(node) == common_root) continue;
      const NodeTracks& t = node_tracks[node];
      if (t.translation.varying) add_channel(node, "translation", t.translation.values, "VEC3");
      if (t.rotation.varying) add_channel(node, "rotation", t.rotation.values, "VEC4");
      if (t.scale.varying) add_channel(node, "scale", t.scale.values, "VEC3");
    }
    if (channels.empty()) {
      // A glTF animation needs a channel: keep the first joint's rotation, constant as it is.
      const std::size_t node = static_cast<std::size_t>(joint_node[0]);
      Track& track = node_tracks[node].rotation;
      for (std::size_t f = 0; f < frames; ++f) push(track.values, rest[node].rotation.data(), 4);
      add_channel(node, "rotation", track.values, "VEC4");
    }
    animations.push_back({{"name", clips[a].name}, {"channels", channels}, {"samplers", samplers}});
  }

  // The document.
  ordered_json doc;
  doc["asset"] = {{"generator", std::string("posec ") + kVersion}, {"version", "2.0"}};
  doc["scene"] = 0;
  ordered_json scene_nodes = ordered_json::array();
  std::vector<std::vector<int>> children(node_count);
  for (std::size_t i = 0; i < node_count; ++i) {
    if (node_parent[i] < 0) {
      scene_nodes.push_back(i);
    } else {
      children[static_cast<std::size_t>(node_parent[i])].push_back(static_cast<int>(i));
    }
  }
  ordered_json nodes = ordered_json::array();
  for (std::size_t i = 0; i < node_count; ++i) {
    ordered_json node;
    node["name"] = node_names[i];
    if (!children[i].empty()) node["children"] = children[i];
    const Trs& r = rest[i];
    if (r.translation != Vec3{0, 0, 0}) node["translation"] = r.translation;
    if (r.rotation != Quat{0, 0, 0, 1}) node["rotation"] = r.rotation;
    if (r.scale != Vec3{1, 1, 1}) node["scale"] = r.scale;
    nodes.push_back(std::move(node));
  }
  ordered_json skin_joints = ordered_json::array();
  for (std::size_t j = 0; j < n; ++j) skin_joints.push_back(joint_node[j]);
  if (!meshes.empty()) {
    scene_nodes.push_back(node_count);
    nodes.push_back({{"name", unique_name("posec.mesh", taken)}, {"mesh", 0}, {"skin", 0}});
  }
  doc["scenes"] = ordered_json::array({{{"nodes", scene_nodes}}});
  doc["nodes"] = std::move(nodes);
  doc["skins"] = ordered_json::array({{{"inverseBindMatrices", ibm_accessor}, {"joints", skin_joints}}});
  if (!meshes.empty()) doc["meshes"] = std::move(meshes);
  if (!animations.empty()) doc["animations"] = std::move(animations);
  doc["accessors"] = std::move(accessors);
  doc["bufferViews"] = std::move(views);

  const std::size_t bin_size = layout.size();
  ordered_json buffer = {{"byteLength", bin_size}};
  if (options.binary) {
    doc["buffers"] = ordered_json::array({buffer});
    std::string json = doc.dump();
    while (json.size() % 4 != 0) json += ' ';
    std::string header = "glTF";
    append_u32(header, 2);
    append_u32(header, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin_size));
    append_u32(header, static_cast<std::uint32_t>(json.size()));
    header += "JSON";
    OutputFile out(path);
    out.write(header);
    out.write(json);
    std::string bin_header;
    append_u32(bin_header, static_cast<std::uint32_t>(bin_size));
    bin_header += std::string("BIN\0", 4);
    out.write(bin_header);
    layout.write([&](std::string_view bytes) { out.write(bytes); });
    out.commit();
    return;
  }
  if (options.buffers == GltfBuffers::Embed) {
    std::string bin;
    bin.reserve(bin_size);
    layout.write([&](std::string_view bytes) { bin.append(bytes); });
    buffer["uri"] = "data:application/octet-stream;base64," + base64(bin);
    doc["buffers"] = ordered_json::array({buffer});
    OutputFile out(path);
    out.write(doc.dump(1) + "\n");
    out.commit();
    return;
  }
  const std::string bin_name = stem_of(path) + ".bin";
  const auto slash = path.find_last_of('/');
  const std::string bin_path = slash == std::string::npos ? bin_name : path.substr(0, slash + 1) + bin_name;
  buffer["uri"] = bin_name;
  doc["buffers"] = ordered_json::array({buffer});
  OutputFile bin(bin_path);
  layout.write([&](std::string_view bytes) { bin.write(bytes); });
  OutputFile out(path);
  out.write(doc.dump(1) + "\n");
  bin.commit();
  out.commit();
}

}  // namespace posec
