// The glTF reader's joints (gltf_joint_chains.hpp).
#include "formats/gltf_joint_chains.hpp"

#include <algorithm>
#include <set>

#include "formats/gltf_read_fault.hpp"
#include "model/trs.hpp"

namespace posec::gltf_read {

namespace {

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

std::string node_name(const gltf_input::Model& model, int n) {
  const std::string& name = model.nodes[static_cast<std::size_t>(n)].name;
  return name.empty() ? "node" + std::to_string(n) : name;
}

// One joint's channels, link by link of its chain, and the DoF groups they animate.
class ChainBuilder {
 public:
  ChainBuilder(JointSpec& spec, std::vector<DofSource>& sources, std::size_t& dof_cursor)
      : spec_(spec), sources_(sources), dof_cursor_(dof_cursor) {}

  // Link c of the chain: `prefix` names its DoFs (empty for the joint's own node); the chain's
  // first link puts its constant translation in the joint's offset.
  void add_link(int c, const NodeTrs& t, const std::string& prefix, bool first, const AnimationChannels& channels) {
    const bool animated_t = channels.samplers.contains({c, "translation"});
    const bool animated_r = channels.samplers.contains({c, "rotation"});
    const bool animated_s = channels.samplers.contains({c, "scale"});
    if (t.matrix) {
      add_matrix(t.m);
      return;
    }
    if (animated_t) {
      dof_channels(c, ChannelOp::Translate, prefix + "t", t.trs.translation.data(), "translation");
    } else if (first) {
      spec_.offset = {t.trs.translation[0], t.trs.translation[1], t.trs.translation[2]};
    } else {
      for (int i = 0; i < 3; ++i) {
        if (t.trs.translation[static_cast<std::size_t>(i)] != 0) constant(ChannelOp::Translate, i, t.trs.translation[static_cast<std::size_t>(i)]);
      }
    }
    if (animated_r) {
      quaternion_dofs(c, prefix + "q", t.trs.rotation);
    } else {
      constant_quat(t.trs.rotation);
    }
    if (animated_s) {
      dof_channels(c, ChannelOp::Scale, prefix + "s", t.trs.scale.data(), "scale");
    } else {
      for (int i = 0; i < 3; ++i) {
        if (t.trs.scale[static_cast<std::size_t>(i)] != 1) constant(ChannelOp::Scale, i, t.trs.scale[static_cast<std::size_t>(i)]);
      }
    }
  }

 private:
  void constant(ChannelOp op, int axis, double value) {
    ChannelSpec ch;
    ch.op = op;
    ch.axis = Axis::coordinate(axis);
    ch.value = value;
    spec_.channels.push_back(ch);
  }
  void constant_quat(const Quat& q) {
    if (q == Quat{0, 0, 0, 1}) return;
    ChannelSpec ch;
    ch.op = ChannelOp::Quaternion;
    ch.quat = q;
    spec_.channels.push_back(ch);
  }
  // A static matrix, written exactly as constants: T · U · Σ · Vᵀ.
  void add_matrix(const Affine& m) {
    const Split s = split_matrix(m, nullptr);
    for (int i = 0; i < 3; ++i) {
      if (s.outer.translation[static_cast<std::size_t>(i)] != 0) constant(ChannelOp::Translate, i, s.outer.translation[static_cast<std::size_t>(i)]);
    }
    constant_quat(s.outer.rotation);
    for (int i = 0; i < 3; ++i) {
      if (s.outer.scale[static_cast<std::size_t>(i)] != 1) constant(ChannelOp::Scale, i, s.outer.scale[static_cast<std::size_t>(i)]);
    }
    constant_quat(s.inner);
  }
  // Three DoFs `<name>x`, `<name>y`, `<name>z`, resting at `rest`.
  void dof_channels(int c, ChannelOp op, const std::string& name, const double* rest, const char* target) {
    sources_.push_back({c, target, dof_cursor_});
    for (int i = 0; i < 3; ++i) {
      ChannelSpec ch;
      ch.op = op;
      ch.axis = Axis::coordinate(i);
      ch.name = name + static_cast<char>('x' + i);
      spec_.rest[ch.name] = rest[i];
      spec_.channels.push_back(ch);
    }
    dof_cursor_ += 3;
  }
  // A quaternion DoF `<name>` (x, y, z, w), resting at `rest`.
  void quaternion_dofs(int c, const std::string& name, const Quat& rest) {
    sources_.push_back({c, "rotation", dof_cursor_});
    ChannelSpec ch;
    ch.op = ChannelOp::Quaternion;
    ch.name = name;
    spec_.rest[ch.name + "x"] = rest[0];
    spec_.rest[ch.name + "y"] = rest[1];
    spec_.rest[ch.name + "z"] = rest[2];
    spec_.rest[ch.name + "w"] = rest[3];
    spec_.channels.push_back(ch);
    dof_cursor_ += 4;
  }

  JointSpec& spec_;
  std::vector<DofSource>& sources_;
  std::size_t& dof_cursor_;
};

// glTF forbids animating a node that has a matrix.
void check_not_animated(int c, const NodeTrs& t, const AnimationChannels& channels, const std::string& path) {
  if (!t.matrix) return;
  for (const char* animated_path : {"translation", "rotation", "scale"}) {
    const auto it = channels.samplers.find({c, animated_path});
    if (it == channels.samplers.end()) continue;
    fail_at(path, item("nodes", static_cast<std::size_t>(c)) + "/matrix",
            "node " + std::to_string(c) + " has a matrix and is animated (by " + it->second.channel_pointer +
                "), which glTF forbids");
  }
}

}  // namespace

JointChains build_joint_chains(const gltf_input::Model& model, const NodeForest& forest,
                               const std::vector<bool>& is_joint, const AnimationChannels& channels,
                               const std::string& path) {
  JointChains out;
  std::size_t dof_cursor = 0;
  std::vector<int> joint_of_node(model.nodes.size(), -1);
  std::set<std::string> names;
  for (int n : forest.order) {
    if (!is_joint[static_cast<std::size_t>(n)]) continue;
    JointSpec spec;
    spec.type = JointType::Custom;
    spec.name = node_name(model, n);
    for (int k = 2; names.contains(spec.name); ++k) spec.name = node_name(model, n) + "_" + std::to_string(k);
    names.insert(spec.name);
    // The chain: the joint's node and the non-joint nodes above it, up to its parent joint.
    std::vector<int> chain;
    int a = n;
    for (; a >= 0 && (a == n || !is_joint[static_cast<std::size_t>(a)]); a = forest.parent[static_cast<std::size_t>(a)]) chain.push_back(a);
    if (a >= 0) spec.parent = out.specs[static_cast<std::size_t>(joint_of_node[static_cast<std::size_t>(a)])].name;
    std::reverse(chain.begin(), chain.end());
    ChainBuilder builder(spec, out.sources, dof_cursor);
    for (int c : chain) {
      const NodeTrs t = node_transform(model.nodes[static_cast<std::size_t>(c)]);
      check_not_animated(c, t, channels, path);
      builder.add_link(c, t, c == n ? "" : node_name(model, c) + ":", c == chain.front(), channels);
    }
    if (spec.channels.empty()) spec.type = JointType::Fixed;
    joint_of_node[static_cast<std::size_t>(n)] = static_cast<int>(out.specs.size());
    out.specs.push_back(std::move(spec));
    out.spec_node.push_back(static_cast<std::size_t>(n));
  }
  if (out.specs.empty()) fail(path, "no joints to read");
  return out;
}

}  // namespace posec::gltf_read
