// Writes a built joint's channels back as custom channel specs. Works from the channels FK runs
// rather than from each joint type's layout, so that it cannot drift from joint_builder.cpp: a
// channel has a custom form exactly when a custom channel would expand to it.
#include "model/joint_channels.hpp"

#include <array>

#include "posec/base/number_format.hpp"

namespace posec {

namespace {

std::string term_name(int row, int column) {
  return {static_cast<char>('x' + row), static_cast<char>('x' + column)};
}

// The terms of a shear channel in an order whose one-term shears multiply to the channel's matrix
// H = I + Σ k·E(row, column). The product of (I + k_i·E_i) in order is I + Σ k_i·E_i plus products
// E_i·E_j (i before j), and E_i·E_j = 0 unless column_i = row_j: so every term whose column is a
// later term's row must come after it. Returns the order, or an empty vector when the terms need
// each other first (e.g. "xy" and "yx").
std::vector<int> shear_order(const Channel& channel) {
  const int n = channel.shear_term_count;
  std::array<bool, 6> placed{};
  std::vector<int> order;
  while (static_cast<int>(order.size()) < n) {
    int next = -1;
    for (int i = 0; i < n && next < 0; ++i) {
      if (placed[i]) continue;
      const int column = channel.shear_terms[i] % 3;
      bool free = true;
      for (int j = 0; j < n && free; ++j) {
        if (j != i && !placed[j] && channel.shear_terms[j] / 3 == column) free = false;
      }
      if (free) next = i;
    }
    if (next < 0) return {};
    placed[next] = true;
    order.push_back(next);
  }
  return order;
}

std::string shear_terms_text(const Channel& channel) {
  std::string text;
  for (int t = 0; t < channel.shear_term_count; ++t) {
    text += (t == 0 ? "\"" : ", \"") +
            term_name(channel.shear_terms[t] / 3, channel.shear_terms[t] % 3) + "\"";
  }
  return text;
}

// A constant channel: only custom joints have them, so the spec's own channel gives its value as
// written (a rotation's constant is stored in radians; the spec keeps the file's unit exactly).
ChannelSpec constant_spec(const Skeleton& skeleton, std::size_t joint_index, std::uint32_t c) {
  const Joint& joint = skeleton.joints()[joint_index];
  const JointSpec& declared = skeleton.spec(joint_index);
  if (declared.type == JointType::Custom && declared.channels.size() == joint.channel_count) {
    return declared.channels[c];
  }
  const Channel& ch = skeleton.channels()[joint.first_channel + c];
  ChannelSpec spec;
  spec.op = ch.op;
  spec.axis = ch.axis;
  spec.value = ch.op == ChannelOp::Rotate ? ch.constant / radians_per(skeleton.angle_unit()) : ch.constant;
  spec.quat = ch.constant_quat;
  if (ch.op == ChannelOp::Shear) {
    spec.shear_row = ch.shear_terms[0] / 3;
    spec.shear_column = ch.shear_terms[0] % 3;
  }
  return spec;
}

}  // namespace

std::vector<std::string> declared_dof_names(const ChannelSpec& channel) {
  if (channel.name.empty()) return {};
  if (channel.op != ChannelOp::Quaternion) return {channel.name};
  return {channel.name + "x", channel.name + "y", channel.name + "z", channel.name + "w"};
}

double default_rest(const ChannelSpec& channel, std::size_t index) {
  switch (channel.op) {
    case ChannelOp::Scale:
    case ChannelOp::Volume: return 1.0;
    case ChannelOp::Quaternion: return index == 3 ? 1.0 : 0.0;
    default: return 0.0;
  }
}

std::string as_custom_channels(const Skeleton& skeleton, std::size_t joint_index, CustomChannels& out) {
  const Joint& joint = skeleton.joints()[joint_index];
  const JointSpec& declared = skeleton.spec(joint_index);
  out = {};
  if (declared.type == JointType::Screw && declared.pitch != 0.0) {
    return "it is a screw joint of pitch " + format_number(declared.pitch) +
           ", whose one DoF drives both its turn and its advance along the axis, which custom "
           "channels cannot express";
  }
  std::vector<int> readers(joint.dof_count, 0);
  auto read = [&](std::uint32_t dof) {
    out.dofs.push_back(dof);
    return ++readers[dof - joint.first_dof] == 1;
  };
  const auto twice = [&](std::uint32_t dof) {
    return "its DoF \"" + skeleton.dofs()[dof].name + "\" drives more than one channel";
  };
  for (std::uint32_t c = 0; c < joint.channel_count; ++c) {
    const Channel& ch = skeleton.channels()[joint.first_channel + c];
    if (ch.dof < 0) {
      out.channels.push_back(constant_spec(skeleton, joint_index, c));
      continue;
    }
    const auto dof = static_cast<std::uint32_t>(ch.dof);
    // A translation read with factor 0 (a screw of pitch 0) adds nothing to any pose.
    if (ch.op == ChannelOp::Translate && ch.coefficient == 0.0) continue;
    if (ch.coefficient != skeleton.plain_coefficient(ch)) {
      return "its DoF \"" + skeleton.dofs()[dof].name + "\" drives a channel with a factor (" +
             format_number(ch.coefficient) + ") that custom channels cannot express";
    }
    ChannelSpec spec;
    spec.op = ch.op;
    spec.axis = ch.axis;
    if (ch.op == ChannelOp::Quaternion) {
      const std::string& first = skeleton.dofs()[dof].name;
      spec.name = first.substr(0, first.size() - 1);  // "qx" → "q", as its four DoFs were named
      for (std::uint32_t k = 0; k < 4; ++k) {
        if (!read(dof + k)) return twice(dof + k);
      }
      out.channels.push_back(spec);
      continue;
    }
    if (ch.op == ChannelOp::Shear) {
      const std::vector<int> order = shear_order(ch);
      if (order.empty()) {
        return "its shear terms " + shear_terms_text(ch) +
               " form one shear that no product of one-term shears equals";
      }
      for (const int t : order) {
        ChannelSpec term = spec;
        term.shear_row = ch.shear_terms[static_cast<std::size_t>(t)] / 3;
        term.shear_column = ch.shear_terms[static_cast<std::size_t>(t)] % 3;
        const auto term_dof = dof + static_cast<std::uint32_t>(t);
        term.name = skeleton.dofs()[term_dof].name;
        if (!read(term_dof)) return twice(term_dof);
        out.channels.push_back(term);
      }
      continue;
    }
    spec.name = skeleton.dofs()[dof].name;
    if (!read(dof)) return twice(dof);
    out.channels.push_back(spec);
  }
  return {};
}

}  // namespace posec
