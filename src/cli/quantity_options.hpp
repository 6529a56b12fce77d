// The options that say what a world CSV holds: --csv (a layout, or a list of kinematic quantities),
// --frame, --angle-unit and --smooth.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "posec/formats/world_csv.hpp"

namespace posec::cli {

struct QuantityOptions {
  std::string csv = "matrices";
  std::string frame = "world";
  std::string angle_unit = "rad";
  std::string smooth;  // "savgol:WINDOW:ORDER"
  // Sets csv's layout, or its quantities; errors name the options.
  void apply(WorldCsvOptions& csv_options) const;
};

void add_quantity_options(CLI::App* command, QuantityOptions& options);

}  // namespace posec::cli
