// `posec info`: the joint tree, the Φ layout and each joint's local product, in words or JSON.
#include "posec/pipeline/describe.hpp"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "posec/base/number_format.hpp"

namespace posec {

namespace {

std::string dof_label(const Skeleton& skeleton, std::int32_t dof) {
  return skeleton.dofs()[static_cast<std::size_t>(dof)].name;
}

std::string axis_suffix(const Axis& axis) {
  return axis.index >= 0 ? std::string(1, static_cast<char>('x' + axis.index)) : axis.label();
}

std::string channel_words(const Skeleton& skeleton, const Channel& ch) {
  const bool driven = ch.dof >= 0;
  auto value = [&](double constant) {
    if (!driven) return format_number(constant);
    std::string name = dof_label(skeleton, ch.dof);
    const double plain = skeleton.plain_coefficient(ch);
    if (ch.coefficient != plain) name = format_number(ch.coefficient / plain) + "·" + name;
    return name;
  };
  switch (ch.op) {
    case ChannelOp::Translate:
      return "T" + axis_suffix(ch.axis) + "(" + value(ch.constant) + ")";
    case ChannelOp::Rotate: {
      const double degrees = ch.constant * 180.0 / 3.14159265358979323846;
      return "R" + axis_suffix(ch.axis) + "(" +
             (driven ? value(0) : format_number(degrees) + "°") + ")";
    }
    case ChannelOp::Scale:
      return "S" + axis_suffix(ch.axis) + "(" + value(ch.constant) + ")";
    case ChannelOp::Volume:
      return "V" + axis_suffix(ch.axis) + "(" + value(ch.constant) + ")";
    case ChannelOp::Shear: {
      std::string text = "H(";
      for (int t = 0; t < ch.shear_term_count; ++t) {
        if (t > 0) text += ", ";
        const int row = ch.shear_terms[t] / 3;
        const int column = ch.shear_terms[t] % 3;
        text += std::string{static_cast<char>('x' + row), static_cast<char>('x' + column)} + "=";
        text += driven ? dof_label(skeleton, ch.dof + t) : format_number(ch.constant);
      }
      return text + ")";
    }
    case ChannelOp::Quaternion: {
      if (!driven) {
        const auto& q = ch.constant_quat;
        return "R(q=[" + format_number(q[0]) + ", " + format_number(q[1]) + ", " +
               format_number(q[2]) + ", " + format_number(q[3]) + "])";
      }
      return "R(" + dof_label(skeleton, ch.dof) + ", " + dof_label(skeleton, ch.dof + 1) + ", " +
             dof_label(skeleton, ch.dof + 2) + ", " + dof_label(skeleton, ch.dof + 3) + ")";
    }
  }
  return "?";
}

std::string joint_type_words(const JointSpec& spec) {
  std::string text(to_string(spec.type));
  switch (spec.type) {
    case JointType::Hinge:
    case JointType::Prismatic:
    case JointType::Scale:
    case JointType::Volume:
      text += " " + spec.axis.label();
      break;
    case JointType::Screw:
      text += " " + spec.axis.label() + " pitch " + format_number(spec.pitch);
      break;
    case JointType::Universal: text += " " + spec.axes; break;
    case JointType::Ball:
    case JointType::Free: text += " " + spec.rotation; break;
    case JointType::Planar: text += " " + spec.plane; break;
    default: break;
  }
  return text;
}

std::string vec_text(const glm::dvec3& v) {
  return "[" + format_number(v.x) + ", " + format_number(v.y) + ", " + format_number(v.z) + "]";
}

std::string dof_unit(const Skeleton& skeleton, const Dof& dof) {
  switch (dof.kind) {
    case DofKind::Angle: return std::string(to_string(skeleton.angle_unit()));
    case DofKind::Length: return std::string(to_string(skeleton.length_unit()));
    default: return "";
  }
}

std::vector<std::size_t> depths(const Skeleton& skeleton) {
  std::vector<std::size_t> depth(skeleton.joints().size(), 0);
  for (std::size_t j = 0; j < skeleton.joints().size(); ++j) {
    const auto parent = skeleton.joints()[j].parent;
    if (parent >= 0) depth[j] = depth[static_cast<std::size_t>(parent)] + 1;
  }
  return depth;
}

// Children listed right after their parent, in declaration order, without recursion.
std::vector<std::size_t> tree_order(const Skeleton& skeleton) {
  const std::size_t n = skeleton.joints().size();
  std::vector<std::vector<std::size_t>> children(n);
  std::vector<std::size_t> stack;
  for (std::size_t j = n; j-- > 0;) {
    const auto parent = skeleton.joints()[j].parent;
    if (parent >= 0) {
      children[static_cast<std::size_t>(parent)].push_back(j);
    } else {
      stack.push_back(j);
    }
  }
  std::vector<std::size_t> order;
  while (!stack.empty()) {
    const std::size_t j = stack.back();
    stack.pop_back();
    order.push_back(j);
    // children were collected in reverse declaration order, so pushing them keeps the first on top
    for (std::size_t c : children[j]) stack.push_back(c);
  }
  return order;
}

}  // namespace

std::string describe_local_product(const Skeleton& skeleton, std::size_t joint_index) {
  const Joint& joint = skeleton.joints()[joint_index];
  std::string text = "L = T(offset)";
  for (std::uint32_t i = 0; i < joint.channel_count; ++i) {
    text += "·" + channel_words(skeleton, skeleton.channels()[joint.first_channel + i]);
  }
  return text;
}

namespace {
std::string plural(std::size_t count, const char* word) {
  return std::to_string(count) + " " + word + (count == 1 ? "" : "s");
}

std::string facts_text(const InputFacts& facts) {
  std::string out;
  if (facts.clip) {
    const ClipFacts& clip = *facts.clip;
    out += "clip " + clip.name + ": " + plural(clip.frames, "frame") + " at " + format_number(clip.rate.fps(), 9) +
           " fps (" + format_number(clip.rate.seconds_per_frame(), 9) + " s a frame), " +
           format_number(clip.duration(), 9) + " s from the first frame to the last\n";
  }
  if (facts.gltf) {
    const GltfFacts& gltf = *facts.gltf;
    out += "glTF: " + plural(gltf.nodes, "node") + ", " + plural(gltf.skins.size(), "skin") + ", " +
           plural(gltf.animations.size(), "animation") + "\n";
    for (const GltfSkinFacts& skin : gltf.skins) {
      out += "  skin " + std::to_string(skin.index) + " \"" + skin.name + "\": " + plural(skin.joints, "joint") + "\n";
    }
    if (gltf.skins.empty() && gltf.nodes > 0) {
      out += "  no skin: every node of the default scene is a joint (--root NODE reads one node's tree)\n";
    }
    for (const GltfAnimationFacts& animation : gltf.animations) {
      out += "  animation " + std::to_string(animation.index) + " \"" + animation.name + "\": " +
             format_number(animation.duration, 9) + " s, " + plural(animation.channels, "channel") + "\n";
    }
  }
  return out;
}

void add_facts(nlohmann::ordered_json& doc, const InputFacts& facts) {
  using nlohmann::ordered_json;
  if (facts.clip) {
    const ClipFacts& clip = *facts.clip;
    doc["clip"] = {{"name", clip.name},
                   {"frames", clip.frames},
                   {"fps", clip.rate.fps()},
                   {"frame_time", clip.rate.seconds_per_frame()},
                   {"duration", clip.duration()}};
  }
  if (facts.gltf) {
    ordered_json skins = ordered_json::array();
    for (const GltfSkinFacts& skin : facts.gltf->skins) {
      skins.push_back({{"index", skin.index}, {"name", skin.name}, {"joints", skin.joints}});
    }
    ordered_json animations = ordered_json::array();
    for (const GltfAnimationFacts& animation : facts.gltf->animations) {
      animations.push_back({{"index", animation.index},
                            {"name", animation.name},
                            {"duration", animation.duration},
                            {"channels", animation.channels}});
    }
    // Where the joints come from without --root: the first skin, or the default scene's nodes.
    const char* joints = facts.gltf->skins.empty() ? "scene nodes" : "skin 0";
    doc["gltf"] = {{"nodes", facts.gltf->nodes}, {"skins", std::move(skins)}, {"animations", std::move(animations)},
                   {"joints_from", joints}};
  }
}
}  // namespace

std::string describe_skeleton_text(const Skeleton& skeleton, const std::string& source, const InputFacts& facts) {
  std::string out;
  out += "skeleton " + (skeleton.name().empty() ? std::string("(unnamed)") : skeleton.name()) + " (" +
         source + "): " + std::to_string(skeleton.joints().size()) + " joints, " +
         std::to_string(skeleton.dofs().size()) + " DoFs, lengths in " +
         std::string(to_string(skeleton.length_unit())) + ", angles in " +
         std::string(to_string(skeleton.angle_unit())) + "\n" + facts_text(facts) + "\njoints:\n";
  const auto depth = depths(skeleton);
  for (std::size_t j : tree_order(skeleton)) {
    const Joint& joint = skeleton.joints()[j];
    // Deeper than 32 levels the indentation stops growing and the depth is written instead.
    const std::size_t shown = std::min<std::size_t>(depth[j], 32);
    out += std::string(2 + 2 * shown, ' ') + (depth[j] > shown ? "(depth " + std::to_string(depth[j]) + ") " : "") +
           joint.name + "  " + joint_type_words(skeleton.spec(j)) +
           "  offset " + vec_text(joint.offset) + "\n";
  }
  out += "\npose vector (Φ):\n  index  name  kind  rest  limits\n";
  for (std::size_t d = 0; d < skeleton.dofs().size(); ++d) {
    const Dof& dof = skeleton.dofs()[d];
    const std::string unit = dof_unit(skeleton, dof);
    out += "  " + std::to_string(d) + "  " + dof.full_name + "  " + std::string(to_string(dof.kind)) +
           "  " + format_number(dof.rest) + (unit.empty() ? "" : " " + unit) + "  ";
    if (dof.limits) {
      out += "[" + format_number(dof.limits->min) + ", " +
             format_number(dof.limits->max) + "]";
    } else {
      out += "none";
    }
    out += "\n";
  }
  out += "\nlocal matrices:\n";
  for (std::size_t j = 0; j < skeleton.joints().size(); ++j) {
    out += "  " + skeleton.joints()[j].name + ": " + describe_local_product(skeleton, j) + "\n";
  }
  return out;
}

std::string describe_skeleton_json(const Skeleton& skeleton, const std::string& source, const InputFacts& facts) {
  using nlohmann::ordered_json;
  ordered_json doc;
  doc["file"] = source;
  doc["name"] = skeleton.name();
  doc["units"] = {{"length", to_string(skeleton.length_unit())},
                  {"angle", to_string(skeleton.angle_unit())}};
  doc["joint_count"] = skeleton.joints().size();
  doc["dof_count"] = skeleton.dofs().size();
  add_facts(doc, facts);
  ordered_json joints = ordered_json::array();
  for (std::size_t j = 0; j < skeleton.joints().size(); ++j) {
    const Joint& joint = skeleton.joints()[j];
    ordered_json item;
    item["index"] = j;
    item["name"] = joint.name;
    item["parent"] = joint.parent < 0 ? ordered_json(nullptr)
                                      : ordered_json(skeleton.joints()[static_cast<std::size_t>(
                                                                         joint.parent)].name);
    item["type"] = to_string(skeleton.spec(j).type);
    item["description"] = joint_type_words(skeleton.spec(j));
    item["offset"] = {joint.offset.x, joint.offset.y, joint.offset.z};
    item["first_dof"] = joint.first_dof;
    item["dof_count"] = joint.dof_count;
    item["local_matrix"] = describe_local_product(skeleton, j);
    joints.push_back(std::move(item));
  }
  doc["joints"] = std::move(joints);
  ordered_json dofs = ordered_json::array();
  for (std::size_t d = 0; d < skeleton.dofs().size(); ++d) {
    const Dof& dof = skeleton.dofs()[d];
    ordered_json item;
    item["index"] = d;
    item["name"] = dof.full_name;
    item["kind"] = to_string(dof.kind);
    item["rest"] = dof.rest;
    item["limits"] = dof.limits ? ordered_json::array({dof.limits->min, dof.limits->max})
                                : ordered_json(nullptr);
    dofs.push_back(std::move(item));
  }
  doc["dofs"] = std::move(dofs);
  return doc.dump(2) + "\n";
}

}  // namespace posec
