// Validation of skeleton and pose files, collecting every problem rather than stopping at one.
#pragma once

#include <string>
#include <vector>

#include "posec/error.hpp"

namespace posec {

struct ValidateOptions {
  std::vector<std::string> files;
  std::string skeleton_path;  // pose files are checked against it when set
  Warnings warnings;
};

struct ValidateReport {
  std::vector<Diagnostic> diagnostics;
  std::size_t valid_files = 0;
};

// A JSON file is a skeleton or a pose file by its "format"; a CSV file is a pose file.
[[nodiscard]] ValidateReport validate_files(const ValidateOptions& options);

}  // namespace posec
