// The options that edit a clip on its way through (a frame range, joint edits), shared by every
// command that reads clips.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "posec/pipeline/compile.hpp"

namespace posec::cli {

struct ClipEditOptions {
  std::string frames;  // "A:B"
  std::string time;    // "T0:T1"
  std::vector<std::string> renames;  // OLD=NEW
  std::string rename_map;            // a CSV of old,new
  std::string strip_prefix;
  std::vector<std::string> drop;
  std::vector<std::string> keep;

  // Sets clip's range and joint edits from these (reading the rename map); errors name the options.
  void apply(ClipOptions& clip) const;
};

void add_clip_edit_options(CLI::App* command, ClipEditOptions& options);

}  // namespace posec::cli
