// The runtime skeleton FK runs on: joints in topological order, their primitive channels, and the
// DoFs of Φ, in flat arrays (parents as indices that always precede their children), built once
// from a SkeletonDescription (skeleton_description.hpp) and immutable after. It keeps the
// description it was built from, for writers and `info`, and its FK plan, prepared once.
//
// Φ, rest values and limits stay in the skeleton's own units (its angle_unit and length_unit, as
// the file gave them), so that what passes through posec unchanged comes back with the same
// digits; each channel's coefficient brings its DoF's value to radians where FK needs them.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/base/units.hpp"
#include "posec/model/skeleton_description.hpp"

namespace posec {

class FkPlan;

enum class DofKind : std::uint8_t { Angle, Length, Scale, Shear, QuaternionComponent };
[[nodiscard]] std::string_view to_string(DofKind kind);

// One entry of Φ. Values (rest, limits, and Φ itself) are in the skeleton's units: its angle unit
// for angles, its length unit for lengths.
struct Dof {
  std::string name;       // within its joint: "angle", "rx", "qw", …
  std::string full_name;  // "<joint>.<dof>"
  DofKind kind = DofKind::Angle;
  std::uint32_t joint = 0;
  double rest = 0.0;
  std::optional<Limits> limits;
};

// A primitive factor of a joint's local matrix. Its value is coefficient · Φ[dof] when it drives a
// DoF, else the constant; values are radians for rotations and the skeleton's length unit for
// translations, so the coefficient of a rotation includes the angle unit's radians. A quaternion
// reads four consecutive DoFs (x, y, z, w) or constant_quat; a shear reads one DoF per term,
// consecutive from dof.
struct Channel {
  ChannelOp op = ChannelOp::Translate;
  Axis axis;
  std::int32_t dof = -1;
  double coefficient = 1.0;
  double constant = 0.0;
  std::array<double, 4> constant_quat{0.0, 0.0, 0.0, 1.0};
  std::uint8_t shear_term_count = 0;
  std::array<std::uint8_t, 6> shear_terms{};  // row * 3 + column
};

struct Joint {
  std::string name;
  std::int32_t parent = -1;
  glm::dvec3 offset{0.0};
  std::uint32_t first_channel = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t first_dof = 0;
  std::uint32_t dof_count = 0;
};

class Skeleton;

// Builds a Skeleton from a description (joints in declaration order: a parent must be declared
// before its child). Returns the problems found; the skeleton is usable only when there are none.
[[nodiscard]] std::vector<SpecProblem> build_skeleton(SkeletonDescription description,
                                                      Skeleton& skeleton);

// Copies are cheap and share everything: nothing of a Skeleton changes once it is built. A
// default-constructed Skeleton has no joints.
class Skeleton {
 public:
  Skeleton();

  [[nodiscard]] const std::string& name() const { return parts_->description.name; }
  [[nodiscard]] LengthUnit length_unit() const { return parts_->description.length_unit; }
  [[nodiscard]] AngleUnit angle_unit() const { return parts_->description.angle_unit; }
  [[nodiscard]] const std::vector<Joint>& joints() const { return parts_->joints; }
  [[nodiscard]] const std::vector<Dof>& dofs() const { return parts_->dofs; }
  [[nodiscard]] const std::vector<Channel>& channels() const { return parts_->channels; }
  // First DoF of every quaternion (four consecutive DoFs), for normalisation.
  [[nodiscard]] const std::vector<std::uint32_t>& quaternion_dofs() const { return parts_->quaternion_dofs; }

  // What the skeleton was built from; joint j is description().joints[j].
  [[nodiscard]] const SkeletonDescription& description() const { return parts_->description; }
  [[nodiscard]] const JointSpec& spec(std::size_t joint) const { return parts_->description.joints[joint]; }
  // The batched FK path's program, prepared once when the skeleton was built (fk.hpp).
  [[nodiscard]] const FkPlan& fk_plan() const { return *parts_->fk_plan; }

  [[nodiscard]] std::size_t joint_count() const { return parts_->joints.size(); }
  [[nodiscard]] std::size_t dof_count() const { return parts_->dofs.size(); }
  [[nodiscard]] std::optional<std::uint32_t> find_joint(std::string_view name) const;
  [[nodiscard]] std::optional<std::uint32_t> find_dof(std::string_view full_name) const;
  // Φ at rest, in internal units.
  [[nodiscard]] std::vector<double> rest_pose() const;

  // The coefficient of a channel that reads its DoF as it is (no factor of the file's own): the
  // angle unit's radians for a rotation, 1 otherwise. `describe` and the BVH writer compare with it.
  [[nodiscard]] double plain_coefficient(const Channel& channel) const;

 private:
  friend std::vector<SpecProblem> build_skeleton(SkeletonDescription description, Skeleton& skeleton);
  struct Parts {
    SkeletonDescription description;
    std::vector<Joint> joints;
    std::vector<Dof> dofs;
    std::vector<Channel> channels;
    std::vector<std::uint32_t> quaternion_dofs;
    std::map<std::string, std::uint32_t, std::less<>> joint_index;
    std::map<std::string, std::uint32_t, std::less<>> dof_index;
    std::shared_ptr<const FkPlan> fk_plan;
  };
  std::shared_ptr<const Parts> parts_;
};

}  // namespace posec
