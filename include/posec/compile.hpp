// The compile pipeline as one library call: skeleton + pose files → FK → world-matrix CSV.
#pragma once

#include <string>
#include <vector>

#include "posec/error.hpp"
#include "posec/limits.hpp"
#include "posec/pose_reader.hpp"
#include "posec/world_csv.hpp"

namespace posec {

enum class OutputFormat { Csv };

struct CompileOptions {
  std::string skeleton_path;
  std::vector<std::string> pose_paths;  // empty: the rest pose, one frame
  std::string output_path;              // "-" for standard output
  std::string output_format;            // empty: from the output's extension
  LimitPolicy limits = LimitPolicy::Clamp;
  PoseReadOptions pose;
  WorldCsvOptions csv;
  unsigned threads = 0;
  Warnings warnings;
};

// Reads, evaluates and writes; throws InputError for bad input or options. Writes nothing on error.
void compile(const CompileOptions& options);

// Loads a skeleton file (posec JSON) by path ("-": standard input).
[[nodiscard]] Skeleton load_skeleton(const std::string& path);

// Picks the output format from an explicit name ("csv") or the path's extension.
[[nodiscard]] OutputFormat resolve_output_format(const std::string& path,
                                                 const std::string& explicit_format);

}  // namespace posec
