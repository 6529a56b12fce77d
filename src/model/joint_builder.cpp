// Expands joint specs (named types over primitive channels) into the flat Skeleton FK runs on.
#include <cmath>
#include <numbers>
#include <set>

#include "posec/base/number_format.hpp"
#include "posec/model/fk.hpp"
#include "posec/model/skeleton.hpp"
#include "base/suggest.hpp"

namespace posec {

namespace {

constexpr std::size_t kSuggestedProblems = 20;

struct LocalDof {
  std::string name;
  DofKind kind;
  double rest;  // the default, in the file's units
};

// A joint's DoFs and channels before they are placed in the skeleton's arrays; channel.dof is the
// index into `dofs` here.
struct Expansion {
  std::vector<LocalDof> dofs;
  std::vector<Channel> channels;
  std::vector<std::pair<std::string, std::string>> problems;  // field, message
  std::vector<std::string> dof_fields;  // where each DoF is declared, for messages
  std::string declaring_field;          // set while a custom channel is expanded
  double radians = 1.0;                  // per unit of the file's angles

  int add_dof(std::string name, DofKind kind, double rest = 0.0) {
    dofs.push_back({std::move(name), kind, rest});
    dof_fields.push_back(declaring_field);
    return static_cast<int>(dofs.size()) - 1;
  }
  // A rotation's coefficient brings the DoF's angle (in the file's unit) to radians.
  void add_rotation(const Axis& axis, int dof) { add_channel(ChannelOp::Rotate, axis, dof, radians); }
  void add_channel(ChannelOp op, const Axis& axis, int dof, double coefficient = 1.0) {
    Channel channel;
    channel.op = op;
    channel.axis = axis;
    channel.dof = dof;
    channel.coefficient = coefficient;
    channels.push_back(channel);
  }
  void problem(std::string field, std::string message) {
    problems.emplace_back(std::move(field), std::move(message));
  }
};

int axis_letter_index(char c) { return c >= 'x' && c <= 'z' ? c - 'x' : -1; }

bool is_euler_order(std::string_view order) {
  return order.size() == 3 && axis_letter_index(order[0]) >= 0 &&
         axis_letter_index(order[1]) >= 0 && axis_letter_index(order[2]) >= 0 &&
         order[0] != order[1] && order[1] != order[2] && order[0] != order[2];
}

// Rotation DoFs of a ball or free joint: applied in the letters' order, so the matrices multiply in
// the reverse order (R = R_third · R_second · R_first).
void expand_rotation(Expansion& e, std::string_view rotation) {
  if (rotation == "quaternion") {
    const int first = e.add_dof("qx", DofKind::QuaternionComponent);
    e.add_dof("qy", DofKind::QuaternionComponent);
    e.add_dof("qz", DofKind::QuaternionComponent);
    e.add_dof("qw", DofKind::QuaternionComponent, 1.0);
    e.add_channel(ChannelOp::Quaternion, Axis{}, first);
    return;
  }
  if (!is_euler_order(rotation)) {
    e.problem("/rotation", "unknown rotation \"" + std::string(rotation) +
                               "\": expected an Euler order (xyz, xzy, yxz, yzx, zxy, zyx) or "
                               "\"quaternion\"");
    return;
  }
  int dof[3];
  for (int i = 0; i < 3; ++i) {
    dof[i] = e.add_dof(std::string("r") + rotation[i], DofKind::Angle);
  }
  for (int i = 2; i >= 0; --i) {
    e.add_rotation(Axis::coordinate(axis_letter_index(rotation[i])), dof[i]);
  }
}

void expand_translation(Expansion& e) {
  for (int i = 0; i < 3; ++i) {
    const int dof = e.add_dof(std::string("t") + static_cast<char>('x' + i), DofKind::Length);
    e.add_channel(ChannelOp::Translate, Axis::coordinate(i), dof);
  }
}

void expand_custom_channel(Expansion& e, const ChannelSpec& spec, std::size_t index,
                           AngleUnit angle_unit) {
  const std::string field = "/channels/" + std::to_string(index);
  e.declaring_field = field;
  Channel channel;
  channel.op = spec.op;
  channel.axis = spec.axis;
  const bool constant = spec.name.empty();
  switch (spec.op) {
    case ChannelOp::Translate:
    case ChannelOp::Rotate:
    case ChannelOp::Scale: {
      const DofKind kind = spec.op == ChannelOp::Translate ? DofKind::Length
                           : spec.op == ChannelOp::Rotate  ? DofKind::Angle
                                                           : DofKind::Scale;
      if (constant) {
        channel.constant = spec.op == ChannelOp::Rotate ? spec.value * radians_per(angle_unit) : spec.value;
      } else {
        channel.dof = e.add_dof(spec.name, kind, kind == DofKind::Scale ? 1.0 : 0.0);
        if (spec.op == ChannelOp::Rotate) channel.coefficient = radians_per(angle_unit);
      }
      break;
    }
    case ChannelOp::Shear:
      if (spec.shear_row == spec.shear_column) {
        e.problem(field, "a shear term needs two different axes");
        return;
      }
      channel.shear_term_count = 1;
      channel.shear_terms[0] = static_cast<std::uint8_t>(spec.shear_row * 3 + spec.shear_column);
      if (constant) {
        channel.constant = spec.value;
      } else {
        channel.dof = e.add_dof(spec.name, DofKind::Shear);
      }
      break;
    case ChannelOp::Quaternion:
      if (constant) {
        const auto& q = spec.quat;
        const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        if (!(norm > 0.0)) {
          e.problem(field, "a zero quaternion is not a rotation");
          return;
        }
        for (int i = 0; i < 4; ++i) channel.constant_quat[i] = q[i] / norm;
      } else {
        channel.dof = e.add_dof(spec.name + "x", DofKind::QuaternionComponent);
        e.add_dof(spec.name + "y", DofKind::QuaternionComponent);
        e.add_dof(spec.name + "z", DofKind::QuaternionComponent);
        e.add_dof(spec.name + "w", DofKind::QuaternionComponent, 1.0);
      }
      break;
    case ChannelOp::Volume:
      if (constant) {
        channel.constant = spec.value;
      } else {
        channel.dof = e.add_dof(spec.name, DofKind::Scale, 1.0);
      }
      break;
  }
  e.channels.push_back(channel);
}

Expansion expand(const JointSpec& spec, AngleUnit angle_unit) {
  Expansion e;
  e.radians = radians_per(angle_unit);
  switch (spec.type) {
    case JointType::Fixed:
      break;
    case JointType::Hinge:
      e.add_rotation(spec.axis, e.add_dof("angle", DofKind::Angle));
      break;
    case JointType::Universal: {
      const std::string& axes = spec.axes;
      if (axes.size() != 2 || axis_letter_index(axes[0]) < 0 || axis_letter_index(axes[1]) < 0 ||
          axes[0] == axes[1]) {
        e.problem("/axes", "\"axes\" must be two different letters of x, y, z, e.g. \"xy\"; got \"" +
                               axes + "\"");
        break;
      }
      const int first = e.add_dof(std::string("r") + axes[0], DofKind::Angle);
      const int second = e.add_dof(std::string("r") + axes[1], DofKind::Angle);
      // Applied first about the first axis, then the second, in the parent's frame.
      e.add_rotation(Axis::coordinate(axis_letter_index(axes[1])), second);
      e.add_rotation(Axis::coordinate(axis_letter_index(axes[0])), first);
      break;
    }
    case JointType::Ball:
      expand_rotation(e, spec.rotation);
      break;
    case JointType::Prismatic:
      e.add_channel(ChannelOp::Translate, spec.axis, e.add_dof("t", DofKind::Length));
      break;
    case JointType::Translation:
      expand_translation(e);
      break;
    case JointType::Free:
      expand_translation(e);
      expand_rotation(e, spec.rotation);
      break;
    case JointType::Screw: {
      if (!std::isfinite(spec.pitch)) e.problem("/pitch", "pitch must be a finite number");
      const int angle = e.add_dof("angle", DofKind::Angle);
      // pitch is the advance per full turn, in turns of the file's angle unit.
      const double turn = angle_unit == AngleUnit::Degree ? 360.0 : 2.0 * std::numbers::pi;
      e.add_channel(ChannelOp::Translate, spec.axis, angle, spec.pitch / turn);
      e.add_rotation(spec.axis, angle);
      break;
    }
    case JointType::Planar: {
      const std::string& plane = spec.plane;
      if (plane != "xy" && plane != "yz" && plane != "zx") {
        e.problem("/plane", "\"plane\" must be \"xy\", \"yz\" or \"zx\"; got \"" + plane + "\"");
        break;
      }
      const int a = axis_letter_index(plane[0]);
      const int b = axis_letter_index(plane[1]);
      const int normal = 3 - a - b;
      const int ta = e.add_dof(std::string("t") + plane[0], DofKind::Length);
      const int tb = e.add_dof(std::string("t") + plane[1], DofKind::Length);
      const int r = e.add_dof(std::string("r") + static_cast<char>('x' + normal), DofKind::Angle);
      e.add_channel(ChannelOp::Translate, Axis::coordinate(a), ta);
      e.add_channel(ChannelOp::Translate, Axis::coordinate(b), tb);
      e.add_rotation(Axis::coordinate(normal), r);
      break;
    }
    case JointType::Scale:
      e.add_channel(ChannelOp::Scale, spec.axis, e.add_dof("s", DofKind::Scale, 1.0));
      break;
    case JointType::Scale3:
      for (int i = 0; i < 3; ++i) {
        const int dof = e.add_dof(std::string("s") + static_cast<char>('x' + i), DofKind::Scale, 1.0);
        e.add_channel(ChannelOp::Scale, Axis::coordinate(i), dof);
      }
      break;
    case JointType::Volume:
      e.add_channel(ChannelOp::Volume, spec.axis, e.add_dof("s", DofKind::Scale, 1.0));
      break;
    case JointType::Shear: {
      if (spec.shear_terms.empty() || spec.shear_terms.size() > 6) {
        e.problem("/terms", "\"terms\" must list 1 to 6 shear terms, e.g. [\"xy\", \"zx\"]");
        break;
      }
      Channel channel;
      channel.op = ChannelOp::Shear;
      std::set<int> seen;
      for (std::size_t i = 0; i < spec.shear_terms.size(); ++i) {
        const auto [row, column] = spec.shear_terms[i];
        const std::string term{static_cast<char>('x' + row), static_cast<char>('x' + column)};
        if (row == column) {
          e.problem("/terms/" + std::to_string(i), "shear term \"" + term +
                                                       "\" needs two different axes");
          continue;
        }
        if (!seen.insert(row * 3 + column).second) {
          e.problem("/terms/" + std::to_string(i), "shear term \"" + term + "\" is listed twice");
          continue;
        }
        const int dof = e.add_dof(term, DofKind::Shear);
        if (channel.shear_term_count == 0) channel.dof = dof;
        channel.shear_terms[channel.shear_term_count++] =
            static_cast<std::uint8_t>(row * 3 + column);
      }
      // All terms enter one matrix, so they do not multiply one after another.
      if (channel.shear_term_count > 0) e.channels.push_back(channel);
      break;
    }
    case JointType::Custom:
      if (spec.channels.empty()) e.problem("/channels", "a custom joint needs at least one channel");
      for (std::size_t i = 0; i < spec.channels.size(); ++i) {
        expand_custom_channel(e, spec.channels[i], i, angle_unit);
      }
      break;
  }
  return e;
}

std::optional<std::uint32_t> find(const std::map<std::string, std::uint32_t, std::less<>>& index,
                                  std::string_view name) {
  const auto it = index.find(name);
  if (it == index.end()) return std::nullopt;
  return it->second;
}

std::string range_text(const Limits& limits) {
  return "[" + format_number(limits.min) + ", " + format_number(limits.max) + "]";
}

}  // namespace

std::vector<std::string> dof_names(const JointSpec& spec) {
  std::vector<std::string> names;
  for (const LocalDof& dof : expand(spec, AngleUnit::Degree).dofs) names.push_back(dof.name);
  return names;
}

std::vector<SpecProblem> build_skeleton(SkeletonDescription description, Skeleton& skeleton) {
  std::vector<SpecProblem> problems;
  const std::vector<JointSpec>& specs = description.joints;
  const AngleUnit angle_unit = description.angle_unit;
  auto parts = std::make_shared<Skeleton::Parts>();
  if (specs.empty()) problems.push_back({0, "", "a skeleton needs at least one joint"});
  std::set<std::string, std::less<>> all_names;
  for (const JointSpec& spec : specs) all_names.insert(spec.name);

  for (std::size_t j = 0; j < specs.size(); ++j) {
    const JointSpec& spec = specs[j];
    auto problem = [&](std::string field, std::string message) {
      problems.push_back({j, std::move(field), std::move(message)});
    };

    Joint joint;
    joint.name = spec.name;
    joint.offset = spec.offset;
    if (spec.name.empty()) problem("/name", "a joint name must not be empty");
    const bool duplicate_joint =
        !parts->joint_index.emplace(spec.name, static_cast<std::uint32_t>(j)).second;
    if (duplicate_joint && !spec.name.empty()) {
      problem("/name", "duplicate joint name \"" + spec.name + "\"");
    }
    if (!spec.parent.empty()) {
      if (auto parent = find(parts->joint_index, spec.parent); parent && *parent < j) {
        joint.parent = static_cast<std::int32_t>(*parent);
      } else if (parent) {
        problem("/parent", "parent \"" + spec.parent + "\" is this joint itself");
      } else {
        if (all_names.contains(spec.parent)) {
          problem("/parent", "parent \"" + spec.parent +
                                 "\" is declared after this joint; declare parents first");
        } else if (problems.size() < kSuggestedProblems) {
          // Suggestions cost a pass over every name: only for the first few problems, so that a
          // file with a hundred thousand bad parents stays linear.
          std::vector<std::string> candidates;
          for (std::size_t k = 0; k < j; ++k) candidates.push_back(specs[k].name);
          problem("/parent", "unknown parent \"" + spec.parent + "\"" +
                                 suggestion_suffix(spec.parent, candidates));
        } else {
          problem("/parent", "unknown parent \"" + spec.parent + "\"");
        }
      }
    }

    Expansion e = expand(spec, angle_unit);
    for (auto& [field, message] : e.problems) problem(field, message);
    // Without a well-formed type, its DoF names are unknown: checking rest and limits against
    // them would only add noise.
    const bool type_ok = e.problems.empty();

    std::vector<std::string> local_names;
    std::set<std::string, std::less<>> seen_names;
    bool duplicate_in_joint = false;
    for (std::size_t d = 0; d < e.dofs.size(); ++d) {
      local_names.push_back(e.dofs[d].name);
      if (!seen_names.insert(e.dofs[d].name).second) {
        duplicate_in_joint = true;
        problem(e.dof_fields[d], "DoF name \"" + e.dofs[d].name + "\" is used twice in this joint");
      }
    }
    for (const auto& [name, value] : spec.rest) {
      if (type_ok && !seen_names.contains(name)) {
        problem("/rest/" + name, "unknown DoF \"" + name + "\" for a " +
                                     std::string(to_string(spec.type)) + " joint" +
                                     suggestion_suffix(name, local_names));
      }
    }
    for (const auto& [name, limits] : spec.limits) {
      if (!type_ok) break;
      if (!seen_names.contains(name)) {
        problem("/limits/" + name, "unknown DoF \"" + name + "\" for a " +
                                       std::string(to_string(spec.type)) + " joint" +
                                       suggestion_suffix(name, local_names));
      } else if (!(limits.min <= limits.max)) {
        problem("/limits/" + name, "limits " + range_text(limits) + ": min is greater than max");
      }
    }

    joint.first_dof = static_cast<std::uint32_t>(parts->dofs.size());
    joint.dof_count = static_cast<std::uint32_t>(e.dofs.size());
    for (const LocalDof& local : e.dofs) {
      Dof dof;
      dof.name = local.name;
      dof.full_name = spec.name + "." + local.name;
      dof.kind = local.kind;
      dof.joint = static_cast<std::uint32_t>(j);
      const auto rest_it = spec.rest.find(local.name);
      const double rest_file = rest_it != spec.rest.end() ? rest_it->second : local.rest;
      dof.rest = rest_file;
      if (auto it = spec.limits.find(local.name); it != spec.limits.end()) {
        dof.limits = it->second;
        if (it->second.min <= it->second.max &&
            (rest_file < it->second.min || rest_file > it->second.max)) {
          if (rest_it != spec.rest.end()) {
            problem("/rest/" + local.name, "rest value " + format_number(rest_file) +
                                               " lies outside the limits " +
                                               range_text(it->second));
          } else {
            problem("/limits/" + local.name,
                    "the default rest value " + format_number(rest_file) +
                        " lies outside the limits " + range_text(it->second) +
                        "; give a rest value inside them");
          }
        }
      }
      if (spec.type == JointType::Volume && !(dof.rest > 0.0)) {
        problem("/rest/s", "a volume joint's scale must stay > 0; rest is " +
                               format_number(rest_file));
      }
      if (!parts->dof_index.emplace(dof.full_name, static_cast<std::uint32_t>(parts->dofs.size()))
               .second &&
          !duplicate_in_joint && !duplicate_joint) {
        problem("/name", "DoF name \"" + dof.full_name + "\" is already used by another joint");
      }
      parts->dofs.push_back(std::move(dof));
    }

    joint.first_channel = static_cast<std::uint32_t>(parts->channels.size());
    joint.channel_count = static_cast<std::uint32_t>(e.channels.size());
    for (Channel channel : e.channels) {
      if (channel.dof >= 0) {
        channel.dof += static_cast<std::int32_t>(joint.first_dof);
        if (channel.op == ChannelOp::Quaternion) {
          parts->quaternion_dofs.push_back(static_cast<std::uint32_t>(channel.dof));
        }
      }
      parts->channels.push_back(channel);
    }
    parts->joints.push_back(std::move(joint));
  }
  parts->description = std::move(description);
  skeleton.parts_ = parts;
  // The plan reads the arrays just built; a skeleton with problems is never evaluated.
  if (problems.empty()) parts->fk_plan = std::make_shared<const FkPlan>(skeleton);
  return problems;
}

}  // namespace posec
