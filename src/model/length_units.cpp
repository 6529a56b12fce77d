// Length-unit conversion: every quantity of kind length, and nothing else. A skeleton is converted
// through its description (the one copy of its lengths) and built again.
#include "posec/model/length_units.hpp"

#include <stdexcept>

namespace posec {

void convert_clip_lengths(const Skeleton& skeleton, Clip& clip, LengthUnit from, LengthUnit to) {
  const double k = metres_per(from) / metres_per(to);
  if (k == 1.0) return;
  const std::vector<Dof>& dofs = skeleton.dofs();
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    std::span<double> phi = clip.frame(f);
    for (std::size_t d = 0; d < dofs.size(); ++d) {
      if (dofs[d].kind == DofKind::Length) phi[d] *= k;
    }
  }
}

Skeleton with_length_unit(const Skeleton& skeleton, LengthUnit to) {
  SkeletonDescription description = skeleton.description();
  const double k = metres_per(description.length_unit) / metres_per(to);
  description.length_unit = to;
  for (std::size_t j = 0; j < description.joints.size() && k != 1.0; ++j) {
    JointSpec& spec = description.joints[j];
    spec.offset *= k;
    spec.pitch *= k;
    if (spec.box) {
      spec.box->min *= k;
      spec.box->max *= k;
    }
    for (ChannelSpec& c : spec.channels) {
      if (c.op == ChannelOp::Translate && c.name.empty()) c.value *= k;
    }
    // Rest values and limits are named by the joint's own DoF names; the built DoFs say which
    // of them are lengths.
    const Joint& joint = skeleton.joints()[j];
    for (std::uint32_t d = joint.first_dof; d < joint.first_dof + joint.dof_count; ++d) {
      const Dof& dof = skeleton.dofs()[d];
      if (dof.kind != DofKind::Length) continue;
      if (auto it = spec.rest.find(dof.name); it != spec.rest.end()) it->second *= k;
      if (auto it = spec.limits.find(dof.name); it != spec.limits.end()) {
        it->second.min *= k;
        it->second.max *= k;
      }
    }
  }
  Skeleton converted;
  if (!build_skeleton(std::move(description), converted).empty()) {
    throw std::logic_error("with_length_unit: a valid skeleton in another unit failed to build");
  }
  return converted;
}

}  // namespace posec
