// Batch runs over a pool of threads. Each job is the same call as a single-file run, so its output
// is byte for byte what that run writes, whatever the number of workers.
#include "posec/pipeline/batch.hpp"

#include "posec/base/parallel.hpp"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <numeric>

namespace posec {

namespace {
std::string output_name(const std::string& input, const std::string& format) {
  const auto slash = input.find_last_of('/');
  std::string name = slash == std::string::npos ? input : input.substr(slash + 1);
  const auto dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name = name.substr(0, dot);
  return name + "." + format;
}

void collect_warning(void* context, const std::string& message) {
  static_cast<std::vector<std::string>*>(context)->push_back(message);
}
}  // namespace

std::vector<BatchJob> batch_jobs(const CompileOptions& base, const std::vector<std::string>& inputs,
                                 bool shared_skeleton, const std::string& out_dir, const std::string& format) {
  std::vector<BatchJob> jobs;
  const std::string dir = out_dir.empty() || out_dir.back() == '/' ? out_dir : out_dir + "/";
  for (std::size_t i = shared_skeleton ? 1 : 0; i < inputs.size(); ++i) {
    BatchJob job;
    job.options = base;
    job.label = inputs[i];
    job.options.more_inputs.clear();
    if (inputs[i] == "-") throw InputError(in_file("<stdin>", "a batch reads files, not standard input"));
    if (shared_skeleton) {
      job.options.skeleton_path = inputs.front();
      job.options.pose_paths = {inputs[i]};
    } else {
      job.options.skeleton_path = inputs[i];
      job.options.pose_paths.clear();
    }
    job.options.write.output_path = dir + output_name(inputs[i], format);
    job.options.write.output_format = format;
    if (!base.depfile.empty()) job.options.depfile = job.options.write.output_path + ".d";
    jobs.push_back(std::move(job));
  }
  // Two inputs with the same name would race for one output.
  std::vector<std::string> outputs;
  for (const BatchJob& job : jobs) outputs.push_back(job.options.write.output_path);
  std::sort(outputs.begin(), outputs.end());
  const auto twin = std::adjacent_find(outputs.begin(), outputs.end());
  if (twin != outputs.end()) throw InputError(in_file(*twin, "two inputs would write this same output"));
  return jobs;
}

namespace {
// The order jobs start in. One worker goes in input order. Several start the largest inputs first,
// so that no long clip is left to run alone at the end while the other workers idle.
std::vector<std::size_t> start_order(const std::vector<BatchJob>& jobs, unsigned workers) {
  std::vector<std::size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (workers <= 1) return order;
  std::vector<std::uintmax_t> bytes(jobs.size(), 0);
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    std::vector<std::string> inputs = jobs[i].options.pose_paths;
    inputs.push_back(jobs[i].options.skeleton_path);
    for (const std::string& input : inputs) {
      std::error_code error;
      const std::uintmax_t size = input == "-" ? 0 : std::filesystem::file_size(input, error);
      if (!error) bytes[i] += size;
    }
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return bytes[a] > bytes[b]; });
  return order;
}
}  // namespace

std::vector<BatchResult> run_batch(std::vector<BatchJob> jobs, const BatchOptions& options) {
  const std::size_t total = jobs.size();
  std::vector<BatchResult> results(total);
  for (std::size_t i = 0; i < total; ++i) results[i].label = jobs[i].label;
  unsigned workers = resolve_threads(options.workers);
  workers = static_cast<unsigned>(std::min<std::size_t>(workers, std::max<std::size_t>(total, 1)));
  const std::vector<std::size_t> order = start_order(jobs, workers);

  // Guarded by `mutex`: which job starts next (an index into `order`; `total` once a --fail-fast
  // stop has ruled out the rest), which jobs are settled (finished, or never to start), and how
  // many of them, in input order, have been reported.
  std::mutex mutex;
  std::size_t next = 0;
  std::vector<bool> settled(total, false);
  std::size_t reported = 0;
  std::size_t reported_run = 0;
  auto stop_starting = [&] {
    for (std::size_t k = next; k < total; ++k) settled[order[k]] = true;
    next = total;
  };
  auto report_settled = [&] {
    for (; reported < total && settled[reported]; ++reported) {
      if (results[reported].status == BatchStatus::NotStarted) continue;
      ++reported_run;
      if (options.on_result) options.on_result(results[reported], reported_run, total);
    }
  };
  auto work = [&] {
    std::unique_lock lock(mutex);
    while (next < total) {
      const std::size_t i = order[next++];
      lock.unlock();
      BatchResult& result = results[i];
      CompileOptions o = jobs[i].options;
      // The workers already use the cores (-j counts workers here): each job stays on its worker's
      // thread, without a reader thread or writer threads of its own to oversubscribe the cores.
      if (workers > 1) o.write.threads = 1;
      o.read.warnings = Warnings{&collect_warning, &result.warnings};
      o.write.warnings = o.read.warnings;
      result.status = BatchStatus::Written;
      try {
        compile(o);
      } catch (const InputError& e) {
        result.status = BatchStatus::Failed;
        result.errors = e.diagnostics();
      } catch (const std::exception& e) {
        result.status = BatchStatus::Failed;
        result.errors.push_back(in_file(jobs[i].label, e.what()));
      }
      lock.lock();
      settled[i] = true;
      if (result.status == BatchStatus::Failed && options.fail_fast) stop_starting();
      report_settled();
    }
  };
  parallel_for(workers, workers, [&](std::size_t) { work(); });
  return results;
}

}  // namespace posec
