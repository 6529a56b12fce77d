// `posec diff A B`: exit 0 same, 1 different, 2 error, as diff(1).
#include <cstdio>

#include "cli/commands.hpp"
#include "cli/clip_options.hpp"
#include "cli/input_options.hpp"
#include "cli/option_checks.hpp"
#include "posec/formats/picture.hpp"
#include "posec/pipeline/diff.hpp"

namespace posec::cli {

void add_diff_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand("diff", "Compare the world matrices of two inputs, joint by joint and frame by frame");
  struct State {
    std::string a, b, pose_a, pose_b, units_a, units_b;
    InputOptions input;
    ClipEditOptions edits;
    double pos_tol = -1, rot_tol = 1e-4, scale_tol = 1e-6, time_tol = -1;
    std::size_t max_report = 10;
    bool json = false;
    bool resample = false;
    std::string picture, picture_size = "800x900", picture_view = "persp", picture_up = "y";
    bool picture_always = false;
  };
  auto state = std::make_shared<State>();
  cmd->add_option("a", state->a, "First input: world CSV, glTF/GLB, BVH, or posec skeleton (with --pose-a)")->required();
  cmd->add_option("b", state->b, "Second input, as A; `-` reads standard input")->required();
  cmd->add_option("--pose-a", state->pose_a, "Pose file for a posec skeleton A (default its rest pose)");
  cmd->add_option("--pose-b", state->pose_b, "Pose file for a posec skeleton B");
  cmd->add_option("--pos-tol", state->pos_tol,
                  "Position tolerance, in A's length unit (default 1e-6 × A's skeleton height; with a glTF side a "
                  "point also passes within 4 float32 steps of its distance from the origin, as glTF stores float32)")
      ->check(non_negative_number());
  cmd->add_option("--rot-tol", state->rot_tol, "Rotation tolerance in degrees")->check(number_in(0, 180))->default_str("1e-4");
  cmd->add_option("--scale-tol", state->scale_tol, "Scale tolerance, relative")->check(non_negative_number())->default_str("1e-6");
  cmd->add_option("--time-tol", state->time_tol,
                  "Frame time tolerance in seconds (default 1e-3 × A's frame time; with a glTF side, one float32 "
                  "step of the time on top)")
      ->check(non_negative_number());
  cmd->add_flag("--resample", state->resample,
                "When the frame times differ, evaluate B at A's times (slerp for rotations, linear otherwise); a "
                "glTF side is evaluated at the other's times without it, by its own samplers");
  cmd->add_option("--max-report", state->max_report, "Report at most N worst differences")
      ->check(whole_number_in(0, 1000000))->default_str("10");
  cmd->add_flag("--json", state->json, "Write the report as JSON");
  cmd->add_option("--picture", state->picture,
                  "When A and B differ, draw the worst frame (A and B overlaid, the joints that differ circled) and "
                  "each frame's largest position difference to this .png, .svg or .pdf");
  cmd->add_flag("--picture-always", state->picture_always, "Draw --picture even when A and B are the same");
  cmd->add_option("--picture-size", state->picture_size, "The picture's WxH, each 1 to 16384")->default_str("800x900");
  cmd->add_option("--picture-view", state->picture_view, "The picture's view: front, back, left, right, top or persp")
      ->check(CLI::IsMember({"front", "back", "left", "right", "top", "persp"}))
      ->default_str("persp");
  cmd->add_option("--picture-up", state->picture_up, "The world's up axis for the picture: y or z")
      ->check(CLI::IsMember({"y", "z"}))
      ->default_str("y");
  add_input_options(cmd, state->input);
  add_clip_edit_options(cmd, state->edits);
  cmd->add_option("--units-a", state->units_a,
                  "A's length unit when A is a BVH (instead of --bvh-units) or a world CSV (which carries none)")
      ->check(CLI::IsMember({"cm", "m", "mm", "in", "ft"}));
  cmd->add_option("--units-b", state->units_b, "B's length unit, as --units-a")
      ->check(CLI::IsMember({"cm", "m", "mm", "in", "ft"}));
  cmd->footer(R"(Examples:
  posec diff golden.csv out.csv
  posec compile arm.skeleton.json wave.pose.csv -o - --to csv | posec diff golden.csv -
  posec diff clip.bvh clip.glb --pos-tol 1e-4 --json
  posec diff arm.skeleton.json clip.glb --pose-a wave.pose.csv
  posec diff clip.bvh clip.pack.glb          # a 30 fps glTF evaluated at the BVH's 120 fps times
  posec diff clip.bvh clip60.bvh --resample  # B's frames interpolated at A's times
  posec diff clip.bvh clip.csv --units-b m   # a world CSV written with --length-unit m
  posec diff golden.glb out.glb --picture diff.png   # a picture for the CI job to attach, when they differ

Frames are matched by time: frame times that differ by more than --time-tol are a difference,
unless one side is a glTF animation (or --resample is given), which is then evaluated at the other
side's times; the report says so. Joints are matched by name.

With --picture, the picture is written only when A and B differ (always with --picture-always).

Exit status: 0 same, 1 different, 2 error.)");
  cmd->callback([state, &global, &run] {
    run = [state, &global] {
      auto side = [&](const std::string& path, const std::string& pose, const std::string& units) {
        DiffInput input;
        input.path = path;
        input.pose_path = pose;
        input.read.warnings = stderr_warnings(global);
        input.clip.limits = LimitPolicy::Ignore;  // compare what the files say
        state->input.apply(input.read);
        state->edits.apply(input.clip);
        if (!units.empty()) {
          input.unit = parse_length_unit(units);
          input.read.bvh.units = *input.unit;
        }
        return input;
      };
      // The picture's options checked before anything is read, whether or not it is drawn.
      DiffPictureOptions picture;
      if (!state->picture.empty()) (void)diff_picture_format(state->picture, "");
      std::tie(picture.width, picture.height) = parse_size(state->picture_size, "--picture-size", kMaxPictureSide);
      picture.view = *parse_view(state->picture_view);
      picture.up = state->picture_up == "z" ? WorldUp::Z : WorldUp::Y;
      picture.warnings = stderr_warnings(global);
      DiffOptions options;
      if (state->pos_tol >= 0) options.pos_tol = state->pos_tol;
      if (state->time_tol >= 0) options.time_tol = state->time_tol;
      options.rot_tol = state->rot_tol;
      options.scale_tol = state->scale_tol;
      options.resample = state->resample;
      options.max_report = state->max_report;
      const DiffReport report = diff_inputs(side(state->a, state->pose_a, state->units_a),
                                            side(state->b, state->pose_b, state->units_b), options);
      if (!state->picture.empty() && (!report.same || state->picture_always)) {
        write_diff_picture(report, state->picture, "", picture);
      }
      const std::string text = state->json ? report.json() : report.text();
      std::fwrite(text.data(), 1, text.size(), stdout);
      if (std::fflush(stdout) != 0) return kExitError;
      return report.same ? kExitOk : kExitDifferent;
    };
  });
}

}  // namespace posec::cli
