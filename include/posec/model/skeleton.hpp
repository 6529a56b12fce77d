// The skeleton model: joints in topological order, their primitive channels, and the DoFs of Φ.
//
// Two faces, as in most animation runtimes: JointSpec is what a reader produces (names, a joint type
// and its parameters, values in the file's units); Skeleton is the validated, flat form FK runs on
// (parents as indices that always precede their children, channels and DoFs in contiguous arrays).
//
// Φ, rest values and limits stay in the skeleton's own units (its angle_unit and length_unit, as
// the file gave them), so that what passes through posec unchanged comes back with the same
// digits; each channel's coefficient brings its DoF's value to radians where FK needs them.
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
  glm::dvec3 given{1.0, 0.0, 0.0};  // as written in the file, so that writers reproduce it exactly

  static Axis coordinate(int index);
  // Normalises; returns nothing for a zero (or non-finite) vector.
  static std::optional<Axis> from_vector(const glm::dvec3& v);
  [[nodiscard]] std::string label() const;  // "x", "y", "z" or "[0.6, 0.8, 0]"
};

enum class ChannelOp : std::uint8_t { Translate, Rotate, Scale, Volume, Shear, Quaternion };
enum class DofKind : std::uint8_t { Angle, Length, Scale, Shear, QuaternionComponent };
[[nodiscard]] std::string_view to_string(DofKind kind);

struct Limits {
  double min = 0.0;
  double max = 0.0;
};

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

// A custom joint's channel as written in a file.
struct ChannelSpec {
  ChannelOp op = ChannelOp::Translate;
  Axis axis;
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
  Axis axis;                        // hinge, prismatic, screw, scale, volume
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

struct Joint {
  std::string name;
  std::int32_t parent = -1;
  glm::dvec3 offset{0.0};
  std::uint32_t first_channel = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t first_dof = 0;
  std::uint32_t dof_count = 0;
  JointSpec spec;  // the joint as declared, for writers and `info`
};

struct Skeleton {
  std::string name;
  LengthUnit length_unit = LengthUnit::Metre;
  AngleUnit angle_unit = AngleUnit::Degree;
  std::vector<Joint> joints;
  std::vector<Dof> dofs;
  std::vector<Channel> channels;
  // First DoF of every quaternion (four consecutive DoFs), for normalisation.
  std::vector<std::uint32_t> quaternion_dofs;

  [[nodiscard]] std::size_t joint_count() const { return joints.size(); }
  [[nodiscard]] std::size_t dof_count() const { return dofs.size(); }
  [[nodiscard]] std::optional<std::uint32_t> find_joint(std::string_view name) const;
  [[nodiscard]] std::optional<std::uint32_t> find_dof(std::string_view full_name) const;
  // Φ at rest, in internal units.
  [[nodiscard]] std::vector<double> rest_pose() const;

  // The coefficient of a channel that reads its DoF as it is (no factor of the file's own): the
  // angle unit's radians for a rotation, 1 otherwise. `describe` and the BVH writer compare with it.
  [[nodiscard]] double plain_coefficient(const Channel& channel) const;

  std::map<std::string, std::uint32_t, std::less<>> joint_index;
  std::map<std::string, std::uint32_t, std::less<>> dof_index;
};

// A problem with one joint spec: the field it concerns (a JSON pointer relative to the joint, such as
// "/axis" or "/limits/angle"; empty for the joint as a whole) and what is wrong.
struct SpecProblem {
  std::size_t joint = 0;
  std::string field;
  std::string message;
};

// Builds a Skeleton from specs in declaration order. A parent must be declared before its child.
// Angles in the specs are in angle_unit. Returns the problems found; the skeleton is usable only
// when there are none.
[[nodiscard]] std::vector<SpecProblem> build_skeleton(const std::vector<JointSpec>& specs,
                                                      AngleUnit angle_unit, Skeleton& skeleton);

// The DoF names a joint spec declares, in Φ order (the names rest and limits may use).
[[nodiscard]] std::vector<std::string> dof_names(const JointSpec& spec);

}  // namespace posec
