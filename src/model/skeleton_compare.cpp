#include "posec/model/skeleton_compare.hpp"

#include "posec/base/number_format.hpp"

namespace posec {

namespace {
std::string vector_text(const glm::dvec3& v) {
  return "[" + format_number(v.x) + ", " + format_number(v.y) + ", " + format_number(v.z) + "]";
}

std::string quoted(const std::string& name) { return "\"" + name + "\""; }

std::optional<std::string> joint_difference(const Skeleton& a, const Skeleton& b, std::size_t j) {
  const Joint& x = a.joints()[j];
  const Joint& y = b.joints()[j];
  const std::string which = "joint " + std::to_string(j) + " ";
  if (x.name != y.name) return which + "is " + quoted(x.name) + " in one and " + quoted(y.name) + " in the other";
  const std::string named = quoted(x.name) + " ";
  auto parent = [](const Skeleton& s, const Joint& joint) {
    return joint.parent < 0 ? std::string("a root") : "a child of " + quoted(s.joints()[static_cast<std::size_t>(joint.parent)].name);
  };
  if (x.parent != y.parent) return named + "is " + parent(a, x) + " in one and " + parent(b, y) + " in the other";
  if (x.offset != y.offset) {
    return named + "has offset " + vector_text(x.offset) + " in one and " + vector_text(y.offset) + " in the other";
  }
  if (x.channel_count != y.channel_count || x.dof_count != y.dof_count) {
    return named + "has " + std::to_string(x.dof_count) + " DoFs in one and " + std::to_string(y.dof_count) + " in the other";
  }
  for (std::uint32_t k = 0; k < x.channel_count; ++k) {
    const Channel& p = a.channels()[x.first_channel + k];
    const Channel& q = b.channels()[y.first_channel + k];
    if (p.op != q.op || p.axis.direction != q.axis.direction || p.dof != q.dof || p.coefficient != q.coefficient ||
        p.constant != q.constant || p.constant_quat != q.constant_quat || p.shear_terms != q.shear_terms) {
      return named + "has different channels (channel " + std::to_string(k + 1) + " differs)";
    }
  }
  for (std::uint32_t d = 0; d < x.dof_count; ++d) {
    const Dof& p = a.dofs()[x.first_dof + d];
    const Dof& q = b.dofs()[y.first_dof + d];
    if (p.name != q.name) return named + "has DoF " + quoted(p.name) + " in one where the other has " + quoted(q.name);
  }
  return std::nullopt;
}
}  // namespace

std::optional<std::string> first_difference(const Skeleton& a, const Skeleton& b) {
  if (a.length_unit() != b.length_unit()) {
    return "lengths in " + std::string(to_string(a.length_unit())) + " in one and " +
           std::string(to_string(b.length_unit())) + " in the other";
  }
  if (a.angle_unit() != b.angle_unit()) return "angles in different units";
  const std::size_t common = std::min(a.joint_count(), b.joint_count());
  for (std::size_t j = 0; j < common; ++j) {
    if (auto difference = joint_difference(a, b, j)) return difference;
  }
  if (a.joint_count() != b.joint_count()) {
    const Skeleton& longer = a.joint_count() > b.joint_count() ? a : b;
    return std::to_string(a.joint_count()) + " joints in one and " + std::to_string(b.joint_count()) +
           " in the other (the first extra one: " + quoted(longer.joints()[common].name) + ")";
  }
  return std::nullopt;
}

}  // namespace posec
