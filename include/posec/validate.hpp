// Validation of skeleton and pose files, collecting every problem rather than stopping at one.
#pragma once

#include <string>
#include <vector>

#include "posec/bvh.hpp"
#include "posec/error.hpp"

namespace posec {

struct ValidateOptions {
  std::vector<std::string> files;
  std::string skeleton_path;  // pose files are checked against it when set
  BvhReadOptions bvh;         // how BVH files are read
  Warnings warnings;
};

struct ValidateReport {
  std::vector<Diagnostic> diagnostics;
  std::size_t valid_files = 0;
};

// A JSON file is a skeleton or a pose file by its "format"; a .bvh file (or one that starts with
// HIERARCHY) is BVH; anything else is a pose CSV.
[[nodiscard]] ValidateReport validate_files(const ValidateOptions& options);

}  // namespace posec
