// `posec info FILE`: the joint tree, the Φ layout and each joint's local product.
#include <cstdio>

#include "cli/commands.hpp"
#include "cli/clip_options.hpp"
#include "cli/input_options.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/pipeline/describe.hpp"

namespace posec::cli {

void add_info_command(CLI::App& app, const GlobalOptions& /*global*/, Runner& run) {
  CLI::App* cmd = app.add_subcommand("info", "Describe a skeleton and its clip: joint tree, pose vector, matrices, frames, a glTF's animations");
  struct State {
    std::string path;
    bool json = false;
    InputOptions input;
    ClipEditOptions edits;
  };
  auto state = std::make_shared<State>();
  cmd->add_option("file", state->path, "Skeleton file (posec JSON, BVH or glTF/GLB); `-` reads standard input")
      ->required();
  cmd->add_flag("--json", state->json, "Print the description as JSON");
  add_input_options(cmd, state->input);
  add_clip_edit_options(cmd, state->edits);
  cmd->footer(R"(Examples:
  posec info samples/arm/arm.skeleton.json
  posec info samples/showcase/showcase.skeleton.json --json
  posec info samples/bvh/odd_forms.bvh

Exit status: 0 success, 2 error.)");
  cmd->callback([state, &run] {
    run = [state] {
      CompileOptions options;
      options.skeleton_path = state->path;
      state->input.apply(options.read);
      // info reports the lines a motion has, with a warning when its Frames: count says otherwise.
      options.read.bvh.trust_frame_data = true;
      state->edits.apply(options.clip);
      options.clip.limits = LimitPolicy::Ignore;  // info describes the clip as the file has it
      const std::string name = state->path == "-" ? "<stdin>" : state->path;
      const InputDescription described = describe_input(options);
      const std::string text = state->json ? describe_skeleton_json(described.skeleton, name, described.facts)
                                           : describe_skeleton_text(described.skeleton, name, described.facts);
      std::fwrite(text.data(), 1, text.size(), stdout);
      return std::fflush(stdout) == 0 ? kExitOk : kExitError;
    };
  });
}

}  // namespace posec::cli
