// Length-unit conversion of a whole scene: every quantity of kind length, and nothing else.
#include "posec/model/length_units.hpp"

namespace posec {

void convert_clip_lengths(const Skeleton& skeleton, Clip& clip, LengthUnit from, LengthUnit to) {
  const double k = metres_per(from) / metres_per(to);
  if (k == 1.0) return;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    std::span<double> phi = clip.frame(f);
    for (std::size_t d = 0; d < skeleton.dofs.size(); ++d) {
      if (skeleton.dofs[d].kind == DofKind::Length) phi[d] *= k;
    }
  }
}

void convert_lengths(Skeleton& skeleton, std::span<Clip> clips, LengthUnit to) {
  for (Clip& clip : clips) convert_clip_lengths(skeleton, clip, skeleton.length_unit, to);
  const double k = metres_per(skeleton.length_unit) / metres_per(to);
  skeleton.length_unit = to;
  if (k == 1.0) return;
  for (Dof& dof : skeleton.dofs) {
    if (dof.kind != DofKind::Length) continue;
    dof.rest *= k;
    if (dof.limits) {
      dof.limits->min *= k;
      dof.limits->max *= k;
    }
  }
  for (Channel& ch : skeleton.channels) {
    if (ch.op != ChannelOp::Translate) continue;
    if (ch.dof < 0) {
      ch.constant *= k;
    } else if (skeleton.dofs[static_cast<std::size_t>(ch.dof)].kind != DofKind::Length) {
      ch.coefficient *= k;  // a screw: advance per radian
    }
  }
  for (Joint& joint : skeleton.joints) {
    joint.offset *= k;
    JointSpec& spec = joint.spec;
    spec.offset *= k;
    spec.pitch *= k;
    if (spec.box) {
      spec.box->min *= k;
      spec.box->max *= k;
    }
    for (ChannelSpec& c : spec.channels) {
      if (c.op == ChannelOp::Translate && c.name.empty()) c.value *= k;
    }
    for (std::uint32_t d = joint.first_dof; d < joint.first_dof + joint.dof_count; ++d) {
      const Dof& dof = skeleton.dofs[d];
      if (dof.kind != DofKind::Length) continue;
      if (auto it = spec.rest.find(dof.name); it != spec.rest.end()) it->second *= k;
      if (auto it = spec.limits.find(dof.name); it != spec.limits.end()) {
        it->second.min *= k;
        it->second.max *= k;
      }
    }
  }
}

}  // namespace posec
