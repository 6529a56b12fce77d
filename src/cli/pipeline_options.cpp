// Options shared by `compile` and `convert`, mapped onto CompileOptions.
#include "cli/pipeline_options.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "cli/option_checks.hpp"
#include "cli/progress.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/input.hpp"
#include "posec/pipeline/batch.hpp"

namespace posec::cli {

namespace {

// Whether a file is a pose file, as its first bytes tell (standard input, which can be read once,
// is taken for one).
bool is_pose_file(const std::string& path) {
  if (path == "-") return true;
  InputStream input(path);
  std::string head;
  try {
    (void)input.read_more(head, kSniffBytes);
  } catch (const InputError&) {
    return true;  // the pose reader says what is wrong with it
  }
  return format_entry(sniff_file(path, head)).open_poses != nullptr;
}

// A batch: one job per input, progress on a terminal, one summary line, exit 2 if any failed.
int run_batch_command(const CLI::App& command, PipelineState& s, const GlobalOptions& global, bool shared_skeleton) {
  CompileOptions& o = s.options;
  if (!o.write.output_path.empty()) throw InputError(in_file(o.write.output_path, "-o and --out-dir exclude each other"));
  std::string format = o.write.output_format;
  if (format.empty() && shared_skeleton) format = "csv";
  if (format.empty()) throw InputError(in_file(s.out_dir, "a batch needs --to FORMAT (" + output_format_list() + ")"));
  if (shared_skeleton && s.inputs.size() < 2) throw InputError(in_file(s.out_dir, "a batch needs a skeleton and at least one pose file"));
  if (!o.write.poses_path.empty()) throw InputError(in_file(o.write.poses_path, "--poses names one file; a batch writes many"));
  if (!o.depfile.empty() && o.depfile != "-") {
    throw InputError(in_file(o.depfile, "in a batch every output gets its own OUTPUT.d: give --depfile without a file"));
  }
  std::vector<BatchJob> jobs = batch_jobs(o, s.inputs, shared_skeleton, s.out_dir, format);
  warn_options_without_effect(command, resolve_output_format("", format), o.write.warnings);
  std::error_code error;
  std::filesystem::create_directories(s.out_dir, error);
  if (error) throw InputError(in_file(s.out_dir, "cannot create the output folder: " + error.message()));
  BatchOptions batch;
  batch.workers = o.write.threads;
  batch.fail_fast = s.fail_fast;
  ProgressBar progress(global.quiet);
  batch.on_result = [&](const BatchResult& result, std::size_t done, std::size_t total) {
    progress.clear();
    if (!global.quiet) {
      for (const std::string& w : result.warnings) std::fprintf(stderr, "posec: warning: %s\n", render_options(w, cli_option).c_str());
    }
    for (const Diagnostic& d : result.errors) std::fprintf(stderr, "posec: error: %s\n", d.to_string(cli_option).c_str());
    progress.update(done, total, result.label);
  };
  const std::vector<BatchResult> results = run_batch(std::move(jobs), batch);
  progress.clear();
  std::size_t written = 0;
  std::size_t failed = 0;
  for (const BatchResult& result : results) {
    written += result.status == BatchStatus::Written ? 1 : 0;
    failed += result.status == BatchStatus::Failed ? 1 : 0;
  }
  const std::size_t skipped = results.size() - written - failed;
  if (!global.quiet || failed > 0) {
    std::string line = "posec: " + std::to_string(written) + " of " + std::to_string(results.size()) +
                       " written to " + s.out_dir + ", " + std::to_string(failed) + " failed";
    if (skipped > 0) line += ", " + std::to_string(skipped) + " not started (--fail-fast)";
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  return failed == 0 ? kExitOk : kExitError;
}

}  // namespace

void add_pipeline_options(CLI::App* cmd, const std::shared_ptr<PipelineState>& state,
                          const GlobalOptions& global, Runner& run, bool shared_skeleton) {
  PipelineState& s = *state;
  cmd->add_option("inputs", s.inputs,
                  "SKELETON (posec JSON, BVH, glTF/GLB), then zero or more POSE files (JSON or CSV); `-` "
                  "reads standard input")
      ->required();
  s.output.add(cmd, s.options.write);
  cmd->add_option("--out-dir", s.out_dir,
                  shared_skeleton ? "Batch: one output per pose file in DIR (name kept, extension from --to, default csv)"
                                  : "Batch: one output per input in DIR (name kept, extension from --to)");
  cmd->add_flag("--fail-fast", s.fail_fast, "Batch: stop at the first input that fails");
  cmd->add_option("--depfile", s.options.depfile,
                  "Write a Make/Ninja depfile of every file read (default FILE: OUTPUT.d; in a batch, each OUTPUT.d)")
      ->expected(0, 1)
      ->default_str("-");
  cmd->add_option("--limits", s.limits, "What to do with values outside a DoF's limits")
      ->check(CLI::IsMember({"clamp", "warn", "error", "ignore"}))
      ->default_str("clamp");
  cmd->add_option("--fps", s.fps,
                  "Relabel: the input's frames, as they are, at this frame rate (so the clip plays faster or slower)")
      ->check(number_in(kMinFps, kMaxFps));
  cmd->add_option("--resample", s.resample,
                  "Resample every clip at this frame rate: slerp for rotations, linear otherwise (a glTF by its "
                  "own samplers); the last frame is kept when it falls on the new grid")
      ->check(number_in(kMinFps, kMaxFps));
  add_input_options(cmd, s.input);
  add_clip_edit_options(cmd, s.edits);
  cmd->add_option("-j,--threads", s.options.write.threads,
                  "Workers for a batch, threads for reading, forward kinematics and writing otherwise (default 0: one per "
                  "core); the output is the same for any number")
      ->check(whole_number_in(0, 4096));

  cmd->callback([cmd, state, &global, &run, shared_skeleton] {
    run = [cmd, state, &global, shared_skeleton] {
      PipelineState& s = *state;
      CompileOptions& o = s.options;
      o.skeleton_path = s.inputs.front();
      // convert takes a skeleton's pose files too (convert SKELETON POSE…), else clips of their own.
      const bool poses = shared_skeleton || (s.inputs.size() > 1 && is_pose_file(s.inputs[1]));
      (poses ? o.pose_paths : o.more_inputs).assign(s.inputs.begin() + 1, s.inputs.end());
      o.clip.limits = *parse_limit_policy(s.limits);
      s.input.apply(o.read);
      s.edits.apply(o.clip);
      s.output.apply(*cmd, o.write, o.read);
      if (s.fps > 0.0) o.clip.fps = s.fps;
      if (s.resample > 0.0) o.clip.resample_fps = s.resample;
      o.read.warnings = stderr_warnings(global);
      o.write.warnings = o.read.warnings;
      if (!s.out_dir.empty()) return run_batch_command(*cmd, s, global, shared_skeleton);
      if (o.write.output_path.empty()) throw InputError(in_options("an output is required: -o FILE, -o -, or --out-dir DIR"));
      const OutputFormat format = resolve_output_format(o.write.output_path, o.write.output_format);
      warn_options_without_effect(*cmd, format, o.write.warnings);
      if (!o.more_inputs.empty() && format_entry(format).make_writer(o.write)->max_clips() == 1) {
        throw InputError(in_file(o.write.output_path, std::string(format_name(format)) + " holds one clip and " +
                                                          std::to_string(s.inputs.size()) + " inputs were given: "
                                                          "give --out-dir DIR (one output each), or convert them "
                                                          "one at a time"));
      }
      refuse_binary_on_terminal(o.write.output_path, format);
      if (o.depfile == "-") o.depfile = o.write.output_path + ".d";
      ProgressBar progress(global.quiet);
      if (progress.enabled()) {
        o.write.progress = [&progress, &o](std::size_t done, std::size_t total) {
          if (total >= 20000) progress.update(done, total, o.write.output_path);
        };
      }
      compile(o);
      return kExitOk;
    };
  });
}

}  // namespace posec::cli
