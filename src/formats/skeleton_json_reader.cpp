// Reads posec-skeleton JSON into JointSpecs, then builds the Skeleton; every problem is reported at
// its JSON pointer, and reading goes on after a problem so that one run lists them all.
#include <cmath>

#include "base/suggest.hpp"
#include "formats/json_document.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {

namespace {

using json::child;
using json::Json;
using json::Problems;

const std::vector<std::string> kTopKeys = {"format", "version", "name", "units", "joints"};
const std::vector<std::string> kCommonJointKeys = {"name", "parent", "type", "offset",
                                                   "rest", "limits", "box"};

// Keys each type adds to the common ones.
std::vector<std::string> type_keys(JointType type) {
  switch (type) {
    case JointType::Hinge:
    case JointType::Prismatic:
    case JointType::Scale:
    case JointType::Volume: return {"axis"};
    case JointType::Screw: return {"axis", "pitch"};
    case JointType::Universal: return {"axes"};
    case JointType::Ball:
    case JointType::Free: return {"rotation"};
    case JointType::Planar: return {"plane"};
    case JointType::Shear: return {"terms"};
    case JointType::Custom: return {"channels"};
    default: return {};
  }
}

std::optional<AxisSpec> read_axis(Problems& p, const Json& value, const std::string& pointer) {
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    if (text == "x") return Axis::coordinate(0);
    if (text == "y") return Axis::coordinate(1);
    if (text == "z") return Axis::coordinate(2);
    p.add(pointer, "unknown axis \"" + text + "\": expected \"x\", \"y\", \"z\" or [ax, ay, az]");
    return std::nullopt;
  }
  if (!value.is_array()) {
    p.add(pointer, "expected an axis (\"x\", \"y\", \"z\" or [ax, ay, az]), got " +
                       json::type_name(value));
    return std::nullopt;
  }
  const auto v = p.numbers(value, pointer, 3);
  if (!v) return std::nullopt;
  auto axis = AxisSpec::from_vector({(*v)[0], (*v)[1], (*v)[2]});
  if (!axis) p.add(pointer, "the axis is a zero vector");
  return axis;
}

std::optional<std::array<int, 2>> parse_term(std::string_view text) {
  if (text.size() != 2 || text[0] < 'x' || text[0] > 'z' || text[1] < 'x' || text[1] > 'z') {
    return std::nullopt;
  }
  return std::array<int, 2>{text[0] - 'x', text[1] - 'x'};
}

void read_channel(Problems& p, const Json& value, const std::string& pointer, JointSpec& spec) {
  ChannelSpec channel;
  if (value.is_string()) {
    const std::string text = value.get<std::string>();
    const char op = text.size() == 2 ? text[0] : '?';
    const int axis = text.size() == 2 && text[1] >= 'x' && text[1] <= 'z' ? text[1] - 'x' : -1;
    if (axis < 0 || (op != 't' && op != 'r' && op != 's')) {
      p.add(pointer, "unknown channel \"" + text +
                         "\": expected one of tx ty tz rx ry rz sx sy sz, or an object" +
                         suggestion_suffix(text, {"tx", "ty", "tz", "rx", "ry", "rz", "sx", "sy", "sz"}));
      return;
    }
    channel.op = op == 't' ? ChannelOp::Translate : op == 'r' ? ChannelOp::Rotate : ChannelOp::Scale;
    channel.axis = Axis::coordinate(axis);
    channel.name = text;
    spec.channels.push_back(channel);
    return;
  }
  if (!p.expect_object(value, pointer)) return;
  p.check_keys(value, pointer, {"op", "axis", "name", "value"});
  const auto op = p.string_at(value, pointer, "op", true);
  if (!op) return;
  static const std::vector<std::string> ops = {"translate", "rotate", "scale", "shear", "quaternion"};
  if (*op == "translate") {
    channel.op = ChannelOp::Translate;
  } else if (*op == "rotate") {
    channel.op = ChannelOp::Rotate;
  } else if (*op == "scale") {
    channel.op = ChannelOp::Scale;
  } else if (*op == "shear") {
    channel.op = ChannelOp::Shear;
  } else if (*op == "quaternion") {
    channel.op = ChannelOp::Quaternion;
  } else {
    p.add(child(pointer, "op"), "unknown op \"" + *op + "\"" + suggestion_suffix(*op, ops));
    return;
  }
  const bool has_name = value.contains("name");
  const bool has_value = value.contains("value");
  if (has_name == has_value) {
    p.add(pointer, "a channel needs exactly one of \"name\" (a DoF) and \"value\" (a constant)");
    return;
  }
  const auto axis_it = value.find("axis");
  if (channel.op == ChannelOp::Quaternion) {
    if (axis_it != value.end()) p.add(child(pointer, "axis"), "a quaternion channel has no axis");
  } else if (axis_it == value.end()) {
    p.add(pointer, "missing required key \"axis\"");
    return;
  } else if (channel.op == ChannelOp::Shear) {
    const auto term = axis_it->is_string() ? parse_term(axis_it->get<std::string>()) : std::nullopt;
    if (!term || (*term)[0] == (*term)[1]) {
      p.add(child(pointer, "axis"), "a shear channel's axis is a term of two different letters, "
                                    "e.g. \"xy\"");
      return;
    }
    channel.shear_row = (*term)[0];
    channel.shear_column = (*term)[1];
  } else {
    const auto axis = read_axis(p, *axis_it, child(pointer, "axis"));
    if (!axis) return;
    channel.axis = *axis;
  }
  if (has_name) {
    const auto name = p.string_at(value, pointer, "name", true);
    if (!name) return;
    if (name->empty()) {
      p.add(child(pointer, "name"), "a DoF name must not be empty");
      return;
    }
    channel.name = *name;
  } else if (channel.op == ChannelOp::Quaternion) {
    const auto q = p.numbers(value["value"], child(pointer, "value"), 4);
    if (!q) return;
    const double norm = std::sqrt((*q)[0] * (*q)[0] + (*q)[1] * (*q)[1] + (*q)[2] * (*q)[2] +
                                  (*q)[3] * (*q)[3]);
    if (!(norm > 0.0)) {
      p.add(child(pointer, "value"), "a zero quaternion is not a rotation");
      return;
    }
    // Kept as written (writers reproduce it); the builder normalises.
    for (int i = 0; i < 4; ++i) channel.quat[i] = (*q)[i];
  } else {
    const auto x = p.number(value["value"], child(pointer, "value"));
    if (!x) return;
    channel.value = *x;
  }
  spec.channels.push_back(channel);
}

void read_type_fields(Problems& p, const Json& joint, const std::string& pointer, JointSpec& spec) {
  auto required = [&](std::string_view key) -> const Json* {
    const auto it = joint.find(key);
    if (it == joint.end()) {
      p.add(pointer, "a " + std::string(to_string(spec.type)) + " joint needs \"" +
                         std::string(key) + "\"");
      return nullptr;
    }
    return &*it;
  };
  auto letters = [&](std::string_view key, std::string& out) {
    if (const Json* v = required(key)) {
      if (v->is_string()) {
        out = v->get<std::string>();
      } else {
        p.add(child(pointer, key), "expected a string, got " + json::type_name(*v));
      }
    }
  };
  for (const std::string& key : type_keys(spec.type)) {
    if (key == "axis") {
      if (const Json* v = required("axis")) {
        if (auto axis = read_axis(p, *v, child(pointer, "axis"))) spec.axis = *axis;
      }
    } else if (key == "pitch") {
      if (const Json* v = required("pitch")) {
        if (auto x = p.number(*v, child(pointer, "pitch"))) spec.pitch = *x;
      }
    } else if (key == "axes") {
      letters("axes", spec.axes);
    } else if (key == "rotation") {
      letters("rotation", spec.rotation);
    } else if (key == "plane") {
      letters("plane", spec.plane);
    } else if (key == "terms") {
      const Json* v = required("terms");
      if (v == nullptr) continue;
      if (!v->is_array() || v->empty()) {
        p.add(child(pointer, "terms"), "expected a non-empty array of shear terms such as \"xy\"");
        continue;
      }
      for (std::size_t i = 0; i < v->size(); ++i) {
        const Json& t = (*v)[i];
        const auto term = t.is_string() ? parse_term(t.get<std::string>()) : std::nullopt;
        if (!term) {
          p.add(child(child(pointer, "terms"), i),
                "a shear term is two letters of x, y, z, e.g. \"xy\"; got " +
                    (t.is_string() ? "\"" + t.get<std::string>() + "\"" : json::type_name(t)));
          continue;
        }
        spec.shear_terms.push_back(*term);
      }
    } else if (key == "channels") {
      const Json* v = required("channels");
      if (v == nullptr) continue;
      if (!v->is_array()) {
        p.add(child(pointer, "channels"), "expected an array of channels, got " +
                                              json::type_name(*v));
        continue;
      }
      for (std::size_t i = 0; i < v->size(); ++i) {
        read_channel(p, (*v)[i], child(child(pointer, "channels"), i), spec);
      }
    }
  }
}

void read_values(Problems& p, const Json& joint, const std::string& pointer, JointSpec& spec) {
  if (const auto it = joint.find("rest"); it != joint.end()) {
    const std::string at = child(pointer, "rest");
    if (p.expect_object(*it, at)) {
      for (const auto& [name, value] : it->items()) {
        if (auto x = p.number(value, child(at, name))) spec.rest[name] = *x;
      }
    }
  }
  if (const auto it = joint.find("limits"); it != joint.end()) {
    const std::string at = child(pointer, "limits");
    if (p.expect_object(*it, at)) {
      for (const auto& [name, value] : it->items()) {
        if (auto range = p.numbers(value, child(at, name), 2)) {
          spec.limits[name] = Limits{(*range)[0], (*range)[1]};
        }
      }
    }
  }
  if (const auto it = joint.find("box"); it != joint.end()) {
    const std::string at = child(pointer, "box");
    if (p.expect_object(*it, at)) {
      p.check_keys(*it, at, {"min", "max"});
      Box box;
      bool ok = true;
      for (const char* corner : {"min", "max"}) {
        const auto c = it->find(corner);
        if (c == it->end()) {
          p.add(at, std::string("missing required key \"") + corner + "\"");
          ok = false;
          continue;
        }
        const auto v = p.numbers(*c, child(at, corner), 3);
        if (!v) {
          ok = false;
          continue;
        }
        (std::string_view(corner) == "min" ? box.min : box.max) = {(*v)[0], (*v)[1], (*v)[2]};
      }
      if (ok) spec.box = box;
    }
  }
}

std::optional<JointSpec> read_joint(Problems& p, const Json& joint, const std::string& pointer) {
  if (!p.expect_object(joint, pointer)) return std::nullopt;
  const std::size_t before = p.size();
  JointSpec spec;
  if (auto name = p.string_at(joint, pointer, "name", true)) spec.name = *name;
  if (auto parent = p.string_at(joint, pointer, "parent", false)) {
    if (parent->empty()) p.add(child(pointer, "parent"), "a parent name must not be empty");
    spec.parent = *parent;
  }
  if (const auto it = joint.find("offset"); it != joint.end()) {
    if (auto v = p.numbers(*it, child(pointer, "offset"), 3)) spec.offset = {(*v)[0], (*v)[1], (*v)[2]};
  }
  std::vector<std::string> allowed = kCommonJointKeys;
  const auto type_text = p.string_at(joint, pointer, "type", true);
  std::optional<JointType> type;
  if (type_text) {
    type = parse_joint_type(*type_text);
    if (!type) {
      std::vector<std::string> names(joint_type_names().begin(), joint_type_names().end());
      p.add(child(pointer, "type"), "unknown joint type \"" + *type_text + "\"" +
                                        suggestion_suffix(*type_text, names));
    }
  }
  if (type) {
    spec.type = *type;
    for (const std::string& key : type_keys(*type)) allowed.push_back(key);
    // A key another type uses is named as such, which says more than "unknown".
    for (const auto& [key, value] : joint.items()) {
      bool known = false;
      for (const std::string& name : allowed) known |= name == key;
      bool other_type = false;
      for (JointType t = JointType::Fixed; t <= JointType::Custom;
           t = static_cast<JointType>(static_cast<int>(t) + 1)) {
        for (const std::string& name : type_keys(t)) other_type |= name == key;
      }
      if (!known && other_type) {
        p.add(child(pointer, key), "\"" + key + "\" does not apply to a " +
                                       std::string(to_string(*type)) + " joint");
      } else if (!known) {
        p.add(child(pointer, key), "unknown key \"" + key + "\"" + suggestion_suffix(key, allowed));
      }
    }
    read_type_fields(p, joint, pointer, spec);
  }
  read_values(p, joint, pointer, spec);
  if (p.size() != before) return std::nullopt;
  return spec;
}

}  // namespace

Skeleton read_skeleton_json(std::string_view text, const std::string& source) {
  const Json document = json::parse_document(text, source);
  Problems p(source);
  if (!p.expect_object(document, "")) p.throw_if_any();
  p.check_keys(document, "", kTopKeys);
  p.check_header(document, "posec-skeleton", 1);

  SkeletonDescription description;
  if (auto name = p.string_at(document, "", "name", false)) description.name = *name;
  if (const auto it = document.find("units"); it != document.end()) {
    if (p.expect_object(*it, "/units")) {
      p.check_keys(*it, "/units", {"length", "angle"});
      if (auto length = p.string_at(*it, "/units", "length", false)) {
        if (auto unit = parse_length_unit(*length)) {
          description.length_unit = *unit;
        } else {
          p.add("/units/length", "unknown length unit \"" + *length +
                                     "\": expected m, cm, mm, in or ft");
        }
      }
      if (auto angle = p.string_at(*it, "/units", "angle", false)) {
        if (auto unit = parse_angle_unit(*angle)) {
          description.angle_unit = *unit;
        } else {
          p.add("/units/angle", "unknown angle unit \"" + *angle + "\": expected deg or rad");
        }
      }
    }
  }

  std::vector<JointSpec>& specs = description.joints;
  std::vector<std::size_t> spec_index;  // position in the file of each spec read
  const auto joints = document.find("joints");
  if (joints == document.end()) {
    p.add("", "missing required key \"joints\"");
  } else if (!joints->is_array()) {
    p.add("/joints", "expected an array of joints, got " + json::type_name(*joints));
  } else if (joints->empty()) {
    p.add("/joints", "a skeleton needs at least one joint");
  } else {
    for (std::size_t i = 0; i < joints->size(); ++i) {
      if (auto spec = read_joint(p, (*joints)[i], child("/joints", i))) {
        specs.push_back(std::move(*spec));
        spec_index.push_back(i);
      }
    }
  }
  // Cross-joint checks only make sense once every joint could be read.
  Skeleton skeleton;
  if (p.empty()) {
    for (const SpecProblem& problem : build_skeleton(std::move(description), skeleton)) {
      p.add(child("/joints", spec_index[problem.joint]) + problem.field, problem.message);
    }
  }
  p.throw_if_any();
  return skeleton;
}

}  // namespace posec
