// The options `compile` and `convert` share: how inputs are read and how the output is written.
#pragma once

#include <memory>

#include "cli/commands.hpp"
#include "cli/clip_options.hpp"
#include "cli/input_options.hpp"
#include "cli/output_options.hpp"
#include "posec/pipeline/compile.hpp"

namespace posec::cli {

struct PipelineState {
  CompileOptions options;
  std::vector<std::string> inputs;
  std::string limits = "clamp";
  OutputOptions output;
  InputOptions input;
  ClipEditOptions edits;
  double fps = 0.0;       // 0: not given
  double resample = 0.0;  // 0: not given
  std::string out_dir;
  bool fail_fast = false;
};

// Declares the options on `command` and, when it is chosen, sets `run` to compile with them.
// `shared_skeleton`: batch inputs are SKELETON POSE… (compile) rather than one source each (convert).
void add_pipeline_options(CLI::App* command, const std::shared_ptr<PipelineState>& state,
                          const GlobalOptions& global, Runner& run, bool shared_skeleton);

}  // namespace posec::cli
