// BVH writer. A joint whose channels are already BVH channels (axis translations, then axis
// rotations, each driven by one DoF) is written as is; any other rigid joint is written from its
// local matrices per frame, as positions and Euler angles in the chosen order. Scale, shear and
// volume have no BVH form.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/euler.hpp"
#include "posec/formats/bvh.hpp"
#include "posec/model/fk.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

namespace {

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
constexpr std::size_t kMaxIndent = 32;

struct JointPlan {
  bool end_site = false;
  bool direct = false;
  // Direct: the Φ index each written channel reads, whether it is an angle, and its axis.
  std::vector<std::uint32_t> dofs;
  std::vector<bool> angle;
  std::vector<int> axes;
  std::vector<std::string> channel_names;
  // Decomposed: positions written when the joint can translate; angles in `order`.
  bool positions = false;
  std::string order;
  glm::dvec3 offset{0.0};  // the OFFSET line
};

// Whether the joint's translation can change with Φ: a translation driven by a DoF, or a constant
// one after a channel that turns or scales the frame it moves in (as a joint folded into its child
// by joint edits has).
bool can_translate(const Skeleton& skeleton, const Joint& joint) {
  bool frame_moved = false;
  for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
    const Channel& ch = skeleton.channels()[joint.first_channel + c];
    if (ch.op == ChannelOp::Translate && (ch.dof >= 0 || frame_moved)) return true;
    if (ch.op != ChannelOp::Translate) frame_moved = true;
  }
  return false;
}

bool is_end_site(const Skeleton& skeleton, std::size_t j, const std::vector<int>& child_count) {
  const Joint& joint = skeleton.joints()[j];
  if (joint.parent < 0 || joint.channel_count != 0 || child_count[j] != 0) return false;
  const std::string prefix = skeleton.joints()[static_cast<std::size_t>(joint.parent)].name + "_end";
  return joint.name.starts_with(prefix);
}

JointPlan plan_joint(const std::string& output, const Skeleton& skeleton, std::size_t j,
                     const std::string& order, bool reexpress,
                     const std::vector<int>& child_count) {
  const Joint& joint = skeleton.joints()[j];
  JointPlan plan;
  plan.offset = joint.offset;
  plan.end_site = is_end_site(skeleton, j, child_count);
  bool direct = true;
  bool rotations_started = false;
  std::uint8_t seen = 0;
  std::string rotation_letters;  // in multiplication order
  for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
    const Channel& ch = skeleton.channels()[joint.first_channel + c];
    if (ch.op == ChannelOp::Scale || ch.op == ChannelOp::Volume || ch.op == ChannelOp::Shear) {
      throw InputError(in_file(output, "joint \"" + joint.name + "\" (" +
                                               std::string(to_string(skeleton.spec(j).type)) +
                                               ") scales or shears, which BVH cannot represent"));
    }
    const bool axis_channel = (ch.op == ChannelOp::Translate || ch.op == ChannelOp::Rotate) &&
                              ch.axis.index >= 0 && ch.dof >= 0 && ch.coefficient == skeleton.plain_coefficient(ch);
    if (!axis_channel) {
      direct = false;
      continue;
    }
    const bool rotation = ch.op == ChannelOp::Rotate;
    if (rotation) rotation_letters += static_cast<char>('x' + ch.axis.index);
    const auto bit = static_cast<std::uint8_t>(1u << (ch.axis.index + (rotation ? 3 : 0)));
    if ((seen & bit) != 0 || (!rotation && rotations_started)) direct = false;
    seen |= bit;
    rotations_started |= rotation;
  }
  if (reexpress && !rotation_letters.empty() && rotation_letters != order) direct = false;
  if (direct) {
    plan.direct = true;
    // In the source file's order when it had one (rotations before positions), else the product's.
    const std::vector<std::uint32_t>& columns = skeleton.spec(j).file_columns;
    const bool file_order = columns.size() == joint.channel_count;
    for (std::uint32_t k = 0; k < joint.channel_count; ++k) {
      const std::uint32_t c = file_order ? columns[k] : k;
      const Channel& ch = skeleton.channels()[joint.first_channel + c];
      const char axis = static_cast<char>('X' + ch.axis.index);
      const bool rotation = ch.op == ChannelOp::Rotate;
      plan.channel_names.push_back(std::string(1, axis) + (rotation ? "rotation" : "position"));
      plan.dofs.push_back(static_cast<std::uint32_t>(ch.dof));
      plan.angle.push_back(rotation);
      plan.axes.push_back(ch.axis.index);
      // A BVH position channel replaces its OFFSET component; OFFSET shows the rest pose.
      if (!rotation) plan.offset[ch.axis.index] += skeleton.dofs()[static_cast<std::size_t>(ch.dof)].rest;
    }
    return plan;
  }
  plan.order = order;
  plan.positions = can_translate(skeleton, joint);
  if (plan.positions) {
    const Affine rest = local_matrix(skeleton, j, skeleton.rest_pose());
    plan.offset = {rest(0, 3), rest(1, 3), rest(2, 3)};
    for (const char* name : {"Xposition", "Yposition", "Zposition"}) plan.channel_names.push_back(name);
  }
  for (char letter : order) {
    plan.channel_names.push_back(std::string(1, static_cast<char>(letter - 'x' + 'X')) + "rotation");
  }
  return plan;
}

void append_vec(std::string& out, const glm::dvec3& v, int precision) {
  for (int i = 0; i < 3; ++i) {
    out += ' ';
    append_number(out, v[i], precision);
  }
}

}  // namespace

void write_bvh(OutputFile& out, const Skeleton& skeleton, const Clip& clip,
               const BvhWriteOptions& options) {
  const std::string order = options.euler_order.empty() ? "zxy" : options.euler_order;
  const std::size_t n = skeleton.joints().size();
  std::vector<int> child_count(n, 0);
  std::vector<std::vector<std::size_t>> children(n);
  for (std::size_t j = 0; j < n; ++j) {
    if (skeleton.joints()[j].parent >= 0) {
      ++child_count[static_cast<std::size_t>(skeleton.joints()[j].parent)];
      children[static_cast<std::size_t>(skeleton.joints()[j].parent)].push_back(j);
    }
  }
  std::vector<JointPlan> plans;
  plans.reserve(n);
  for (std::size_t j = 0; j < n; ++j) {
    JointPlan plan = plan_joint(out.path(), skeleton, j, order, options.reexpress, child_count);
    // An End Site at OFFSET 0 0 0, alone under a joint without channels, reads back as the leaf
    // marker posec writes under such joints (nothing of its own), so that one is written as the
    // JOINT it is, with the marker under it.
    if (plan.end_site && plan.offset == glm::dvec3(0.0)) {
      const auto parent = static_cast<std::size_t>(skeleton.joints()[j].parent);
      if (plans[parent].channel_names.empty() && child_count[parent] == 1) plan.end_site = false;
    }
    plans.push_back(std::move(plan));
  }

  // HIERARCHY, depth first in declaration order, with an explicit stack. BVH lists joints in that
  // order, which is also the order of the motion columns below.
  std::string text = "HIERARCHY\n";
  std::vector<std::size_t> column_joints;  // joints in the order their channels appear
  struct Frame {
    std::size_t joint;
    std::size_t next_child;
  };
  std::vector<Frame> stack;
  const int p = options.precision;
  for (std::size_t root = 0; root < n; ++root) {
    if (skeleton.joints()[root].parent >= 0) continue;
    stack.push_back({root, 0});
    bool opened = false;
    while (!stack.empty()) {
      Frame& top = stack.back();
      const std::size_t j = top.joint;
      // Indentation shows nesting; past a depth nobody reads it would only make a deep file's
      // size grow with the square of its depth.
      const std::string indent(std::min<std::size_t>(stack.size() - 1, kMaxIndent), '\t');
      if (!opened) {
        const JointPlan& plan = plans[j];
        if (plan.end_site) {
          text += indent + "End Site\n";
        } else {
          text += indent + (stack.size() == 1 ? "ROOT " : "JOINT ") + skeleton.joints()[j].name + "\n";
        }
        text += indent + "{\n" + indent + "\tOFFSET";
        append_vec(text, plan.offset, p);
        text += "\n";
        if (!plan.end_site) {
          text += indent + "\tCHANNELS " + std::to_string(plan.channel_names.size());
          for (const std::string& name : plan.channel_names) text += " " + name;
          text += "\n";
          column_joints.push_back(j);
          // A leaf without channels gets the End Site many readers want under every leaf; posec
          // reads it back as nothing new.
          if (plan.channel_names.empty() && children[j].empty()) {
            text += indent + "\tEnd Site\n" + indent + "\t{\n" + indent + "\t\tOFFSET 0 0 0\n" + indent + "\t}\n";
          }
        }
      }
      if (top.next_child < children[j].size()) {
        const std::size_t child = children[j][top.next_child++];
        stack.push_back({child, 0});
        opened = false;
        continue;
      }
      text += indent + "}\n";
      stack.pop_back();
      opened = true;
    }
  }
  const std::size_t frames = clip.frame_count();
  text += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: ";
  append_number(text, clip.rate.seconds_per_frame(), 0);
  text += "\n";
  out.write(text);

  // Direct channels copy the DoF's value, in degrees (exactly 1 for a skeleton in degrees).
  const double to_degrees = angle_factor(skeleton.angle_unit(), AngleUnit::Degree);
  // Decomposed joints keep their angles continuous from frame to frame.
  std::vector<std::array<double, 3>> previous(n, {0.0, 0.0, 0.0});
  for (std::size_t f = 0; f < frames; ++f) {
    text.clear();
    const std::span<const double> phi = clip.frame(f);
    bool first = true;
    auto put = [&](double value) {
      if (!first) text += ' ';
      first = false;
      append_number(text, value, p);
    };
    for (std::size_t j : column_joints) {
      const JointPlan& plan = plans[j];
      if (plan.direct) {
        const Joint& joint = skeleton.joints()[j];
        for (std::size_t c = 0; c < plan.dofs.size(); ++c) {
          const double v = phi[plan.dofs[c]];
          put(plan.angle[c] ? v * to_degrees : joint.offset[plan.axes[c]] + v);
        }
        continue;
      }
      const Affine local = local_matrix(skeleton, j, phi);
      if (plan.positions) {
        put(local(0, 3));
        put(local(1, 3));
        put(local(2, 3));
      }
      if (rotation_defect(local) > 1e-6) {
        throw InputError(in_file(out.path(),
                                 "joint \"" + skeleton.joints()[j].name + "\" is not a rotation at frame " +
                                     std::to_string(f) + "; BVH cannot represent it"));
      }
      std::array<double, 3> angles = euler_from_matrix(local, plan.order);
      for (int a = 0; a < 3; ++a) {
        if (f > 0) angles[a] = nearest_turn(angles[a], previous[j][a]);
        put(angles[a] * kDegreesPerRadian);
      }
      previous[j] = angles;
    }
    text += '\n';
    out.write(text);
    if (options.progress && (f + 1) % 4096 == 0) options.progress(f + 1, frames);
  }
}

}  // namespace posec
