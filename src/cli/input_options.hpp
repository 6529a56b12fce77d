// The options that say how inputs are read (BVH's conventions, which glTF node tree and animation),
// shared by every command that reads them, so that an option a message suggests exists wherever
// that message can appear.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "posec/pipeline/compile.hpp"

namespace posec::cli {

struct InputOptions {
  std::string bvh_position = "replace";
  std::string bvh_units = "cm";
  bool no_end_sites = false;
  bool trust_frame_data = false;
  std::string root;
  std::string animation;

  // Sets read's BVH and glTF options from these.
  void apply(ReadOptions& read) const;
};

// Declares the input options on `command`.
void add_input_options(CLI::App* command, InputOptions& options);

}  // namespace posec::cli
