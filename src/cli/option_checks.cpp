// Numeric option checks, with messages in posec's own number format.
#include "cli/option_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>

#include "posec/base/error.hpp"
#include "posec/base/units.hpp"
#include "posec/base/number_format.hpp"

namespace posec::cli {

namespace {
// The text as a whole finite number, or an error message.
std::string parse(const std::string& text, double& value) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  if (end == begin || *end != '\0') return "expected a number, got \"" + text + "\"";
  if (!std::isfinite(value) || errno == ERANGE) return "\"" + text + "\" is not a finite number";
  return "";
}
}  // namespace

CLI::Validator number_in(double min, double max) {
  const std::string range = format_number(min) + " to " + format_number(max);
  return {[min, max, range](std::string& text) {
            double value = 0.0;
            std::string error = parse(text, value);
            if (error.empty() && !(value >= min && value <= max)) error = text + " is outside " + range;
            return error;
          },
          "NUMBER in " + range};
}

CLI::Validator non_negative_number() {
  return {[](std::string& text) {
            double value = 0.0;
            std::string error = parse(text, value);
            if (error.empty() && value < 0) error = text + " is negative; a number ≥ 0 is expected";
            return error;
          },
          "NUMBER ≥ 0"};
}

CLI::Validator whole_number_in(long long min, long long max) {
  const std::string range = std::to_string(min) + " to " + std::to_string(max);
  return {[min, max, range](std::string& text) {
            double value = 0.0;
            std::string error = parse(text, value);
            if (error.empty() && value != std::floor(value)) error = text + " is not a whole number";
            if (error.empty() && !(value >= static_cast<double>(min) && value <= static_cast<double>(max))) {
              error = text + " is outside " + range;
            }
            return error;
          },
          "INTEGER in " + range};
}

std::pair<int, int> parse_size(const std::string& text, const char* option, int most) {
  const std::size_t x = text.find('x');
  if (x != std::string::npos) {
    char* end = nullptr;
    const long w = std::strtol(text.c_str(), &end, 10);
    const bool w_ok = end == text.c_str() + x && x > 0;
    const long h = std::strtol(text.c_str() + x + 1, &end, 10);
    const bool h_ok = end == text.c_str() + text.size() && x + 1 < text.size();
    if (w_ok && h_ok && w >= 1 && h >= 1 && w <= most && h <= most) return {static_cast<int>(w), static_cast<int>(h)};
  }
  throw InputError(in_options(std::string(option) + " \"" + text + "\": expected WxH, two whole numbers from 1 to " +
                              std::to_string(most)));
}

double parse_length_in_metres(const std::string& text, const char* option) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  std::string unit = text.substr(static_cast<std::size_t>(end - text.c_str()));
  unit.erase(0, unit.find_first_not_of(' '));
  const std::optional<LengthUnit> parsed = unit.empty() ? std::optional<LengthUnit>(LengthUnit::Metre) : parse_length_unit(unit);
  if (end == text.c_str() || !parsed || !std::isfinite(value) || !(value > 0.0)) {
    throw InputError(in_options(std::string(option) + " \"" + text +
                                "\": expected a length above 0: a number of metres, or with a unit (1mm, 0.5cm, 2in)"));
  }
  return value * metres_per(*parsed);
}

glm::dvec3 parse_point(const std::string& text, const std::string& option) {
  glm::dvec3 point{0.0};
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    if ((comma == std::string::npos) != (i == 2)) break;
    const std::string field = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    char* end = nullptr;
    const double value = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(value)) break;
    point[i] = value;
    if (i == 2) return point;
    start = comma + 1;
  }
  throw InputError(in_options(option + " \"" + text + "\": expected three numbers x,y,z"));
}

}  // namespace posec::cli
