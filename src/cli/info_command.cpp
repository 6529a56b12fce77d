// `posec info FILE`: the joint tree, the Φ layout and each joint's local product.
#include <cstdio>

#include "cli/commands.hpp"
#include "cli/input_options.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/pipeline/describe.hpp"

namespace posec::cli {

void add_info_command(CLI::App& app, const GlobalOptions& /*global*/, Runner& run) {
  CLI::App* cmd = app.add_subcommand("info", "Describe a skeleton: joint tree, pose vector, matrices");
  struct State {
    std::string path;
    bool json = false;
    InputOptions input;
  };
  auto state = std::make_shared<State>();
  cmd->add_option("file", state->path, "Skeleton file (posec JSON, BVH or glTF/GLB); `-` reads standard input")
      ->required();
  cmd->add_flag("--json", state->json, "Print the description as JSON");
  add_input_options(cmd, state->input);
  cmd->footer(R"(Examples:
  posec info samples/arm/arm.skeleton.json
  posec info samples/showcase/showcase.skeleton.json --json
  posec info samples/bvh/odd_forms.bvh

Exit status: 0 success, 2 error.)");
  cmd->callback([state, &run] {
    run = [state] {
      ReadOptions read;
      state->input.apply(read);
      read.bvh.trust_frame_data = true;  // info describes the skeleton; the motion is not its business
      const Skeleton skeleton = load_skeleton(state->path, read);
      const std::string name = state->path == "-" ? "<stdin>" : state->path;
      const std::string text = state->json ? describe_skeleton_json(skeleton, name)
                                           : describe_skeleton_text(skeleton, name);
      std::fwrite(text.data(), 1, text.size(), stdout);
      return std::fflush(stdout) == 0 ? kExitOk : kExitError;
    };
  });
}

}  // namespace posec::cli
