// `posec validate FILE…`: every error of every file, exit 0 only when all are valid.
#include <cstdio>

#include "cli/commands.hpp"
#include "cli/input_options.hpp"
#include "cli/option_checks.hpp"
#include "posec/pipeline/validate.hpp"

namespace posec::cli {

void add_validate_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check skeleton and pose files; print every error found");
  struct State {
    std::vector<std::string> files;
    std::string skeleton;
    InputOptions input;
    unsigned threads = 0;
  };
  auto state = std::make_shared<State>();
  cmd->add_option("files", state->files,
                  "Files of any kind posec reads: skeletons (posec JSON), BVH, glTF/GLB, pose files (JSON, CSV), "
                  "world CSV; `-` reads standard input")
      ->required();
  cmd->add_option("-s,--skeleton", state->skeleton,
                  "Skeleton (posec JSON, BVH or glTF) to check pose files against (without it, only their "
                  "structure is checked)");
  add_input_options(cmd, state->input);
  cmd->add_option("-j,--threads", state->threads,
                  "Threads that parse a BVH's motion and a pose or world CSV's rows (default 0: one per core); the "
                  "errors are the same for any number")
      ->check(whole_number_in(0, 4096));
  cmd->footer(R"(Examples:
  posec validate samples/arm/arm.skeleton.json
  posec validate --skeleton arm.skeleton.json wave.pose.json wave.pose.csv
  posec validate mocap/*.bvh character.glb
  posec validate -j 1 big.bvh

Exit status: 0 every file is valid, 2 otherwise.)");
  cmd->callback([state, &global, &run] {
    run = [state, &global] {
      ValidateOptions options;
      options.files = state->files;
      options.skeleton_path = state->skeleton;
      ReadOptions read;
      state->input.apply(read);
      options.bvh = read.bvh;
      options.threads = state->threads;
      options.gltf = read.gltf;
      options.warnings = stderr_warnings(global);
      const ValidateReport report = validate_files(options);
      for (const Diagnostic& d : report.diagnostics) {
        std::fprintf(stderr, "posec: error: %s\n", d.to_string(cli_option).c_str());
      }
      if (!global.quiet) {
        std::fprintf(stderr, "posec: %zu of %zu file%s valid\n", report.valid_files,
                     options.files.size(), options.files.size() == 1 ? "" : "s");
      }
      return report.diagnostics.empty() ? kExitOk : kExitError;
    };
  });
}

}  // namespace posec::cli
