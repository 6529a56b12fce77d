// Validation of skeleton and pose files, collecting every problem rather than stopping at one.
#pragma once

#include <string>
#include <vector>

#include "posec/formats/bvh.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/base/error.hpp"

namespace posec {

struct ValidateOptions {
  std::vector<std::string> files;
  std::string skeleton_path;  // pose files are checked against it when set (posec JSON, BVH or glTF)
  BvhReadOptions bvh;         // how BVH files are read
  GltfReadOptions gltf;       // and glTF files
  std::size_t max_errors_per_file = 50;  // the rest are counted
  // Threads that parse a long BVH's motion and a pose or world CSV's rows (0: one per core); the
  // errors are the same for any number.
  unsigned threads = 1;
  Warnings warnings;
};

struct ValidateReport {
  std::vector<Diagnostic> diagnostics;
  std::size_t valid_files = 0;
};

// Each file is read as what sniff_file says it is (BVH, glTF, posec skeleton or pose JSON, pose or
// world CSV), going on past every error its reader can recover from (a BVH's motion lines, a pose
// CSV's rows and columns): every file's errors, up to max_errors_per_file each.
[[nodiscard]] ValidateReport validate_files(const ValidateOptions& options);

}  // namespace posec
