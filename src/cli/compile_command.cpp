// `posec compile SKELETON [POSE…] -o OUT`: options onto CompileOptions, then posec::compile.
#include "cli/commands.hpp"
#include "posec/compile.hpp"

namespace posec::cli {

void add_compile_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand(
      "compile", "Evaluate a skeleton's poses with forward kinematics and write world matrices");
  struct State {
    CompileOptions options;
    std::vector<std::string> inputs;
    std::string limits = "clamp";
    std::string layout = "matrices";
    double fps = 0.0;
  };
  auto state = std::make_shared<State>();
  cmd->add_option("inputs", state->inputs,
                  "SKELETON (posec JSON) then zero or more POSE files (JSON or CSV); `-` reads "
                  "standard input")
      ->required();
  cmd->add_option("-o,--output", state->options.output_path, "Output file; `-` for standard output")
      ->required();
  cmd->add_option("--to", state->options.output_format,
                  "Output format when the file name does not say (needed with -o -)")
      ->check(CLI::IsMember({"csv"}));
  cmd->add_option("--csv", state->layout, "CSV layout: world matrices, or world positions only")
      ->check(CLI::IsMember({"matrices", "positions"}))
      ->default_str("matrices");
  cmd->add_option("--precision", state->options.csv.precision,
                  "Significant digits for numbers (default: shortest text that reads back exactly)")
      ->check(CLI::Range(1, 17));
  cmd->add_option("--limits", state->limits,
                  "What to do with values outside a DoF's limits")
      ->check(CLI::IsMember({"clamp", "warn", "error", "ignore"}))
      ->default_str("clamp");
  cmd->add_option("--fps", state->fps,
                  "Frame rate, overriding the pose file's (default: the file's, else 30)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-j,--threads", state->options.threads,
                  "Threads for forward kinematics (default 0: one per core)");
  cmd->footer(R"(Examples:
  posec compile arm.skeleton.json wave.pose.csv -o arm.csv
  posec compile arm.skeleton.json -o rest.csv                  # the rest pose, one frame
  posec compile arm.skeleton.json wave.pose.json -o - --to csv --csv positions
  cat wave.pose.csv | posec compile arm.skeleton.json - -o arm.csv --limits error

Exit status: 0 success, 2 error (nothing is written on error).)");

  cmd->callback([cmd, state, &global, &run] {
    (void)cmd;
    run = [state, &global] {
      CompileOptions& o = state->options;
      o.skeleton_path = state->inputs.front();
      o.pose_paths.assign(state->inputs.begin() + 1, state->inputs.end());
      o.limits = *parse_limit_policy(state->limits);
      o.csv.layout = state->layout == "positions" ? CsvLayout::Positions : CsvLayout::Matrices;
      if (state->fps > 0.0) o.pose.fps_override = state->fps;
      o.warnings = stderr_warnings(global);
      compile(o);
      return kExitOk;
    };
  });
}

}  // namespace posec::cli
