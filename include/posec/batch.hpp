// Batch runs: one output per input, on a pool of workers; a failing input does not stop the others.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "posec/compile.hpp"

namespace posec {

struct BatchJob {
  CompileOptions options;  // a whole single-file run
  std::string label;       // the input it stands for, for messages
};

struct BatchResult {
  std::string label;
  bool ok = true;
  std::vector<std::string> warnings;
  std::vector<Diagnostic> errors;
};

struct BatchOptions {
  unsigned workers = 0;    // 0: one per core
  bool fail_fast = false;  // stop starting jobs after the first failure
  // Called for each finished job, in input order, from one thread at a time.
  std::function<void(const BatchResult&, std::size_t done, std::size_t total)> on_result;
};

// The jobs for `compile SKELETON POSE… --out-dir DIR` (one per pose file) or `convert IN… --out-dir
// DIR` (one per input): the output keeps the input's name with the format's extension.
[[nodiscard]] std::vector<BatchJob> batch_jobs(const CompileOptions& base, const std::vector<std::string>& inputs,
                                               bool shared_skeleton, const std::string& out_dir,
                                               const std::string& format);

// Runs every job (with several workers, the largest inputs start first); results in input order
// (jobs not started after a --fail-fast stop are left out).
std::vector<BatchResult> run_batch(std::vector<BatchJob> jobs, const BatchOptions& options);

}  // namespace posec
