// posec-skeleton JSON out, from the specs the skeleton keeps. Numbers go through append_number so
// that they read back to the same doubles.
#include <nlohmann/json.hpp>

#include "posec/base/number_format.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {

namespace {

using nlohmann::ordered_json;

ordered_json vec(const glm::dvec3& v) { return ordered_json::array({v.x, v.y, v.z}); }

ordered_json axis_json(const AxisSpec& axis) {
  if (axis.index >= 0) return std::string(1, static_cast<char>('x' + axis.index));
  return vec(axis.given);
}

ordered_json channel_json(const ChannelSpec& c) {
  const bool simple = !c.name.empty() && c.axis.index >= 0 && c.op != ChannelOp::Shear &&
                      c.op != ChannelOp::Quaternion && c.op != ChannelOp::Volume && c.name.size() == 2 &&
                      c.name[1] == static_cast<char>('x' + c.axis.index) &&
                      c.name[0] == (c.op == ChannelOp::Translate ? 't' : c.op == ChannelOp::Rotate ? 'r' : 's');
  if (simple) return c.name;
  ordered_json object;
  const char* ops[] = {"translate", "rotate", "scale", "volume", "shear", "quaternion"};
  object["op"] = ops[static_cast<int>(c.op)];
  if (c.op == ChannelOp::Shear) {
    object["axis"] = std::string{static_cast<char>('x' + c.shear_row), static_cast<char>('x' + c.shear_column)};
  } else if (c.op != ChannelOp::Quaternion) {
    object["axis"] = axis_json(c.axis);
  }
  if (!c.name.empty()) {
    object["name"] = c.name;
  } else if (c.op == ChannelOp::Quaternion) {
    object["value"] = ordered_json::array({c.quat[0], c.quat[1], c.quat[2], c.quat[3]});
  } else {
    object["value"] = c.value;
  }
  return object;
}

// Like dump(2), but arrays of scalars stay on one line and numbers use append_number, so that the
// file reads well and its numbers are formatted as in every other posec output.
void dump(const ordered_json& value, int depth, std::string& out) {
  const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
  const std::string inner(static_cast<std::size_t>(2 * depth + 2), ' ');
  if (value.is_number_float()) {
    append_number(out, value.get<double>());
  } else if (value.is_object()) {
    if (value.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (const auto& [key, item] : value.items()) {
      if (!first) out += ",\n";
      first = false;
      out += inner + ordered_json(key).dump() + ": ";
      dump(item, depth + 1, out);
    }
    out += "\n" + indent + "}";
  } else if (value.is_array()) {
    bool scalars = true;
    for (const auto& item : value) scalars &= !item.is_structured();
    if (scalars) {
      out += "[";
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (i > 0) out += ", ";
        dump(value[i], depth + 1, out);
      }
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < value.size(); ++i) {
      if (i > 0) out += ",\n";
      out += inner;
      dump(value[i], depth + 1, out);
    }
    out += "\n" + indent + "]";
  } else {
    out += value.dump();
  }
}

}  // namespace

std::string write_skeleton_json(const Skeleton& skeleton) {
  ordered_json doc;
  doc["format"] = "posec-skeleton";
  doc["version"] = 1;
  if (!skeleton.name().empty()) doc["name"] = skeleton.name();
  doc["units"] = {{"length", to_string(skeleton.length_unit())}, {"angle", to_string(skeleton.angle_unit())}};
  ordered_json joints = ordered_json::array();
  for (std::size_t index = 0; index < skeleton.joint_count(); ++index) {
    const Joint& joint = skeleton.joints()[index];
    const JointSpec& spec = skeleton.spec(index);
    ordered_json j;
    j["name"] = joint.name;
    if (joint.parent >= 0) j["parent"] = skeleton.joints()[static_cast<std::size_t>(joint.parent)].name;
    j["type"] = to_string(spec.type);
    j["offset"] = vec(joint.offset);
    switch (spec.type) {
      case JointType::Hinge:
      case JointType::Prismatic:
      case JointType::Scale:
      case JointType::Volume: j["axis"] = axis_json(spec.axis); break;
      case JointType::Screw:
        j["axis"] = axis_json(spec.axis);
        j["pitch"] = spec.pitch;
        break;
      case JointType::Universal: j["axes"] = spec.axes; break;
      case JointType::Ball:
      case JointType::Free: j["rotation"] = spec.rotation; break;
      case JointType::Planar: j["plane"] = spec.plane; break;
      case JointType::Shear: {
        ordered_json terms = ordered_json::array();
        for (const auto& [row, column] : spec.shear_terms) {
          terms.push_back(std::string{static_cast<char>('x' + row), static_cast<char>('x' + column)});
        }
        j["terms"] = terms;
        break;
      }
      case JointType::Custom: {
        ordered_json channels = ordered_json::array();
        for (const ChannelSpec& c : spec.channels) channels.push_back(channel_json(c));
        j["channels"] = channels;
        break;
      }
      default: break;
    }
    // Rest values from the built DoFs (the spec's numbers, with the defaults filled in), limits from
    // the spec; both in the skeleton's units, as read.
    ordered_json rest = ordered_json::object();
    ordered_json limits = ordered_json::object();
    for (std::uint32_t d = joint.first_dof; d < joint.first_dof + joint.dof_count; ++d) {
      const Dof& dof = skeleton.dofs()[d];
      const bool unit_default = dof.kind == DofKind::Scale || (dof.kind == DofKind::QuaternionComponent && dof.name.back() == 'w');
      const double default_rest = unit_default ? 1.0 : 0.0;
      if (spec.rest.contains(dof.name) || dof.rest != default_rest) {
        rest[dof.name] = dof.rest;
      }
      if (auto it = spec.limits.find(dof.name); it != spec.limits.end()) {
        limits[dof.name] = ordered_json::array({it->second.min, it->second.max});
      }
    }
    if (!rest.empty()) j["rest"] = rest;
    if (!limits.empty()) j["limits"] = limits;
    if (spec.box) j["box"] = {{"min", vec(spec.box->min)}, {"max", vec(spec.box->max)}};
    joints.push_back(std::move(j));
  }
  doc["joints"] = std::move(joints);
  std::string out;
  dump(doc, 0, out);
  return out + "\n";
}

}  // namespace posec
