#include "cli/quantity_options.hpp"

#include <charconv>

#include "posec/base/error.hpp"

namespace posec::cli {

namespace {

std::size_t whole_number(const std::string& text, const std::string& what) {
  std::size_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    throw InputError(in_options("--smooth: " + what + " \"" + text + "\" is not a whole number"));
  }
  return value;
}

SavitzkyGolay parse_smooth(const std::string& text) {
  const std::size_t first = text.find(':');
  const std::size_t second = first == std::string::npos ? std::string::npos : text.find(':', first + 1);
  if (text.substr(0, first) != "savgol" || second == std::string::npos || text.find(':', second + 1) != std::string::npos) {
    throw InputError(in_options("--smooth \"" + text + "\": expected savgol:WINDOW:ORDER (savgol:9:3, say)"));
  }
  SavitzkyGolay sg;
  sg.window = whole_number(text.substr(first + 1, second - first - 1), "the window");
  sg.order = whole_number(text.substr(second + 1), "the order");
  return sg;
}

}  // namespace

void QuantityOptions::apply(WorldCsvOptions& csv_options) const {
  std::vector<QuantitySpec> quantities;
  try {
    quantities = parse_quantities(csv);
  } catch (const std::invalid_argument& e) {
    throw InputError(in_options(std::string("--csv: ") + e.what()));
  }
  const bool plain = frame == "world" && smooth.empty() && quantities.size() == 1 &&
                     (quantities[0].kind == Quantity::Matrices || quantities[0].kind == Quantity::Positions);
  if (plain) {
    // The world CSV as it always was: its own fast writer.
    csv_options.layout = quantities[0].kind == Quantity::Positions ? CsvLayout::Positions : CsvLayout::Matrices;
    return;
  }
  KinematicsOptions& k = csv_options.kinematics;
  k.quantities = std::move(quantities);
  k.frame = frame == "parent" ? ReferenceFrame::Parent : frame == "local" ? ReferenceFrame::Local : ReferenceFrame::World;
  k.rate_unit = angle_unit == "deg" ? AngleUnit::Degree : AngleUnit::Radian;
  if (!smooth.empty()) {
    k.smooth = parse_smooth(smooth);
    try {
      check_savitzky_golay(*k.smooth);  // refused before any input is read
    } catch (const std::invalid_argument& e) {
      throw InputError(in_options(e.what()));
    }
  }
}

void add_quantity_options(CLI::App* command, QuantityOptions& options) {
  command->add_option("--csv", options.csv,
                      "CSV: `matrices` (world matrices), or a list of quantities, in column order: positions, "
                      "quaternions, euler:ORDER (degrees), velocity, acceleration, angular-velocity, "
                      "angular-acceleration, speed, matrices")
      ->default_str("matrices");
  command->add_option("--frame", options.frame,
                      "CSV quantities: in world axes, relative to each joint's parent, or (local) velocities in the "
                      "joint's own axes")
      ->check(CLI::IsMember({"world", "parent", "local"}))
      ->default_str("world");
  command->add_option("--angle-unit", options.angle_unit, "CSV angular velocity and acceleration: rad/s (default) or deg/s")
      ->check(CLI::IsMember({"rad", "deg"}))
      ->default_str("rad");
  command->add_option("--smooth", options.smooth,
                      "CSV derivatives: smooth positions and orientations first, savgol:WINDOW:ORDER (Savitzky-Golay)");
}

}  // namespace posec::cli
