// A skeleton as a file describes it: names, each joint's type and parameters, rest values and limits
// in the file's own units, and the details a writer needs to give the file back as it was (an axis
// as written, a BVH file's channel order). Readers produce one; build_skeleton (skeleton.hpp) turns
// it into the immutable Skeleton that FK runs on, which keeps it for writers and `info` — as
// ozz-animation's RawSkeleton becomes its Skeleton, or a URDF becomes Pinocchio's Model.
//
// Editing a skeleton (renaming, dropping joints, another length unit) edits its description and
// builds again; a Skeleton itself never changes.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "posec/base/units.hpp"

namespace posec {

enum class JointType {
  Fixed, Hinge, Universal, Ball, Prismatic, Translation, Free, Screw, Planar,
  Scale, Scale3, Volume, Shear, Custom
};
[[nodiscard]] std::string_view to_string(JointType type);
[[nodiscard]] std::optional<JointType> parse_joint_type(std::string_view text);
[[nodiscard]] const std::vector<std::string_view>& joint_type_names();

// A direction: one of the coordinate axes (index 0, 1, 2) or a general unit vector (index -1).
struct Axis {
  glm::dvec3 direction{1.0, 0.0, 0.0};
  int index = 0;

  static Axis coordinate(int index);
  // Normalises; returns nothing for a zero (or non-finite) vector.
  static std::optional<Axis> from_vector(const glm::dvec3& v);
  [[nodiscard]] std::string label() const;  // "x", "y", "z" or "[0.6, 0.8, 0]"
};

// An axis as a file wrote it: the vector it gave (not normalised, so that a writer gives back the
// same digits) beside the direction FK uses.
struct AxisSpec : Axis {
  glm::dvec3 given{1.0, 0.0, 0.0};

  AxisSpec() = default;
  // An axis that was never written (a built channel's, a BVH channel's): given as its direction.
  AxisSpec(const Axis& axis) : Axis(axis), given(axis.direction) {}  // NOLINT: implicit on purpose
  static std::optional<AxisSpec> from_vector(const glm::dvec3& v);
};

enum class ChannelOp : std::uint8_t { Translate, Rotate, Scale, Volume, Shear, Quaternion };

struct Limits {
  double min = 0.0;
  double max = 0.0;
};

// A custom joint's channel as written in a file.
struct ChannelSpec {
  ChannelOp op = ChannelOp::Translate;
  AxisSpec axis;
  int shear_row = 0;
  int shear_column = 1;
  std::string name;  // the DoF (a prefix for a quaternion); empty for a constant
  double value = 0.0;
  std::array<double, 4> quat{0.0, 0.0, 0.0, 1.0};
};

struct Box {
  glm::dvec3 min{0.0};
  glm::dvec3 max{0.0};
};

// A joint as a reader produces it: values in the file's units.
struct JointSpec {
  std::string name;
  std::string parent;  // empty: a root
  glm::dvec3 offset{0.0};
  JointType type = JointType::Fixed;
  AxisSpec axis;                    // hinge, prismatic, screw, scale, volume
  std::string rotation = "xyz";     // ball, free: an Euler order or "quaternion"
  std::string axes = "xy";          // universal
  std::string plane = "xy";         // planar
  double pitch = 0.0;               // screw, length per full turn
  std::vector<std::array<int, 2>> shear_terms;  // shear: (row, column)
  std::vector<ChannelSpec> channels;            // custom
  std::map<std::string, double> rest;
  std::map<std::string, Limits> limits;
  std::optional<Box> box;
  // The order a BVH file listed this joint's channels in, when it is not the product's (rotations
  // before positions): column k held the joint's DoF file_columns[k]. The BVH writer lists them so
  // again.
  std::vector<std::uint32_t> file_columns;
};

// The whole description: joints in declaration order (a parent before its children), angles in
// angle_unit and lengths in length_unit.
struct SkeletonDescription {
  std::string name;
  LengthUnit length_unit = LengthUnit::Metre;
  AngleUnit angle_unit = AngleUnit::Degree;
  std::vector<JointSpec> joints;
};

// A problem with one joint spec: the field it concerns (a JSON pointer relative to the joint, such as
// "/axis" or "/limits/angle"; empty for the joint as a whole) and what is wrong.
struct SpecProblem {
  std::size_t joint = 0;
  std::string field;
  std::string message;
};

// The DoF names a joint spec declares, in Φ order (the names rest and limits may use).
[[nodiscard]] std::vector<std::string> dof_names(const JointSpec& spec);

}  // namespace posec
