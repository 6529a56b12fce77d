// Batch runs: one output per input, on a pool of workers; a failing input does not stop the others.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "posec/pipeline/compile.hpp"

namespace posec {

struct BatchJob {
  CompileOptions options;  // a whole single-file run
  std::string label;       // the input it stands for, for messages
};

enum class BatchStatus {
  NotStarted,  // --fail-fast stopped the batch before this job began
  Written,
  Failed,
};

struct BatchResult {
  std::string label;
  BatchStatus status = BatchStatus::NotStarted;
  std::vector<std::string> warnings;
  std::vector<Diagnostic> errors;
};

struct BatchOptions {
  unsigned workers = 0;    // 0: one per core
  bool fail_fast = false;  // start no more jobs after the first failure (those running finish)
  // Called once for each job that ran, in input order, from one thread at a time: a job is
  // reported when every job before it has been reported or will never start. `done` counts the
  // jobs reported so far, this one included.
  std::function<void(const BatchResult&, std::size_t done, std::size_t total)> on_result;
};

// The jobs for `compile SKELETON POSE… --out-dir DIR` (one per pose file) or `convert IN… --out-dir
// DIR` (one per input): the output keeps the input's name with the format's extension.
[[nodiscard]] std::vector<BatchJob> batch_jobs(const CompileOptions& base, const std::vector<std::string>& inputs,
                                               bool shared_skeleton, const std::string& out_dir,
                                               const std::string& format);

// Runs every job (with several workers, the largest inputs start first). Returns one result per
// job, in input order; after a --fail-fast stop, the jobs that never began are NotStarted.
std::vector<BatchResult> run_batch(std::vector<BatchJob> jobs, const BatchOptions& options);

}  // namespace posec
