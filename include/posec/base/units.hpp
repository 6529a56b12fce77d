// Length and angle units as the file formats name them.
#pragma once

#include <optional>
#include <string_view>

namespace posec {

enum class LengthUnit { Metre, Centimetre, Millimetre, Inch, Foot };
enum class AngleUnit { Degree, Radian };

[[nodiscard]] std::string_view to_string(LengthUnit unit);
[[nodiscard]] std::string_view to_string(AngleUnit unit);
[[nodiscard]] std::optional<LengthUnit> parse_length_unit(std::string_view text);
[[nodiscard]] std::optional<AngleUnit> parse_angle_unit(std::string_view text);

// Metres per unit.
[[nodiscard]] double metres_per(LengthUnit unit);
// Radians per unit.
[[nodiscard]] double radians_per(AngleUnit unit);
// Units of `to` per unit of `from`: exactly 1 when they are the same.
[[nodiscard]] double angle_factor(AngleUnit from, AngleUnit to);

}  // namespace posec
