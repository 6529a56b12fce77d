// Names of enums, axes and units, and Skeleton's look-ups.
#include "posec/model/skeleton.hpp"

#include <cmath>
#include <numbers>

#include "posec/base/number_format.hpp"

namespace posec {

namespace {
constexpr std::string_view kJointTypeNames[] = {
    "fixed", "hinge", "universal", "ball", "prismatic", "translation", "free",
    "screw", "planar", "scale", "scale3", "volume", "shear", "custom"};
}  // namespace

std::string_view to_string(JointType type) { return kJointTypeNames[static_cast<int>(type)]; }

std::optional<JointType> parse_joint_type(std::string_view text) {
  for (std::size_t i = 0; i < std::size(kJointTypeNames); ++i) {
    if (kJointTypeNames[i] == text) return static_cast<JointType>(i);
  }
  return std::nullopt;
}

const std::vector<std::string_view>& joint_type_names() {
  static const std::vector<std::string_view> names(std::begin(kJointTypeNames),
                                                   std::end(kJointTypeNames));
  return names;
}

std::string_view to_string(DofKind kind) {
  switch (kind) {
    case DofKind::Angle: return "angle";
    case DofKind::Length: return "length";
    case DofKind::Scale: return "scale";
    case DofKind::Shear: return "shear";
    case DofKind::QuaternionComponent: return "quaternion";
  }
  return "?";
}

Axis Axis::coordinate(int index) {
  Axis axis;
  axis.index = index;
  axis.direction = glm::dvec3(0.0);
  axis.direction[index] = 1.0;
  return axis;
}

std::optional<Axis> Axis::from_vector(const glm::dvec3& v) {
  const double length = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
  if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
  // Exact coordinate axes keep their fast, exact matrices.
  for (int i = 0; i < 3; ++i) {
    if (v[i] > 0.0 && v[(i + 1) % 3] == 0.0 && v[(i + 2) % 3] == 0.0) return coordinate(i);
  }
  Axis axis;
  axis.index = -1;
  axis.direction = v / length;
  return axis;
}

std::optional<AxisSpec> AxisSpec::from_vector(const glm::dvec3& v) {
  std::optional<Axis> axis = Axis::from_vector(v);
  if (!axis) return std::nullopt;
  AxisSpec spec(*axis);
  spec.given = v;
  return spec;
}

std::string Axis::label() const {
  if (index >= 0) return std::string(1, static_cast<char>('x' + index));
  return "[" + format_number(direction.x) + ", " + format_number(direction.y) + ", " +
         format_number(direction.z) + "]";
}

std::string_view to_string(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Metre: return "m";
    case LengthUnit::Centimetre: return "cm";
    case LengthUnit::Millimetre: return "mm";
    case LengthUnit::Inch: return "in";
    case LengthUnit::Foot: return "ft";
  }
  return "?";
}

std::string_view to_string(AngleUnit unit) { return unit == AngleUnit::Degree ? "deg" : "rad"; }

std::optional<LengthUnit> parse_length_unit(std::string_view text) {
  for (auto unit : {LengthUnit::Metre, LengthUnit::Centimetre, LengthUnit::Millimetre,
                    LengthUnit::Inch, LengthUnit::Foot}) {
    if (to_string(unit) == text) return unit;
  }
  return std::nullopt;
}

std::optional<AngleUnit> parse_angle_unit(std::string_view text) {
  if (text == "deg") return AngleUnit::Degree;
  if (text == "rad") return AngleUnit::Radian;
  return std::nullopt;
}

double metres_per(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::Metre: return 1.0;
    case LengthUnit::Centimetre: return 0.01;
    case LengthUnit::Millimetre: return 0.001;
    case LengthUnit::Inch: return 0.0254;
    case LengthUnit::Foot: return 0.3048;
  }
  return 1.0;
}

double radians_per(AngleUnit unit) {
  return unit == AngleUnit::Degree ? std::numbers::pi / 180.0 : 1.0;
}

double angle_factor(AngleUnit from, AngleUnit to) {
  if (from == to) return 1.0;
  return from == AngleUnit::Degree ? std::numbers::pi / 180.0 : 180.0 / std::numbers::pi;
}

Skeleton::Skeleton() {
  static const auto empty = std::make_shared<const Parts>();
  parts_ = empty;
}

double Skeleton::plain_coefficient(const Channel& channel) const {
  return channel.op == ChannelOp::Rotate ? radians_per(angle_unit()) : 1.0;
}

std::optional<std::uint32_t> Skeleton::find_joint(std::string_view name) const {
  auto it = parts_->joint_index.find(name);
  if (it == parts_->joint_index.end()) return std::nullopt;
  return it->second;
}

std::optional<std::uint32_t> Skeleton::find_dof(std::string_view full_name) const {
  auto it = parts_->dof_index.find(full_name);
  if (it == parts_->dof_index.end()) return std::nullopt;
  return it->second;
}

std::vector<double> Skeleton::rest_pose() const {
  const std::vector<Dof>& all = dofs();
  std::vector<double> phi(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) phi[i] = all[i].rest;
  return phi;
}

}  // namespace posec
