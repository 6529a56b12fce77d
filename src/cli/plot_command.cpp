// `posec plot INPUT [POSE] --dofs A,B -o OUT.svg|png|pdf`: DoF values over time.
#include "cli/clip_options.hpp"
#include "cli/commands.hpp"
#include "cli/input_options.hpp"
#include "cli/option_checks.hpp"
#include "posec/pipeline/plot.hpp"

namespace posec::cli {

void add_plot_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand("plot", "Plot DoF values, or joints' speeds and velocities, over a clip's time (SVG, PNG or PDF)");
  struct State {
    std::vector<std::string> inputs;
    PlotRunOptions options;
    int width = 900;
    int height = 500;
    std::string quantity;
    InputOptions input;
    ClipEditOptions edits;
  };
  auto state = std::make_shared<State>();
  State& s = *state;
  cmd->add_option("inputs", s.inputs, "SKELETON (posec JSON, BVH, glTF/GLB), then at most one POSE file; `-` reads standard input")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--dofs", s.options.dofs, "The DoFs to plot, named as in Φ (<joint>.<dof>), comma-separated")
      ->delimiter(',');
  cmd->add_option("--quantity", s.quantity,
                  "Instead of DoFs, a kinematic quantity of --joints: speed, velocity, acceleration, angular-velocity "
                  "or angular-acceleration (world frame)")
      ->check(CLI::IsMember({"speed", "velocity", "acceleration", "angular-velocity", "angular-acceleration"}));
  cmd->add_option("--joints", s.options.joints, "The joints whose --quantity is plotted, comma-separated")->delimiter(',');
  cmd->add_option("-o,--output", s.options.input.write.output_path, "The plot: .svg, .png or .pdf")->required();
  cmd->add_option("--to", s.options.input.write.output_format, "The plot's format when the name does not say (needed with -o -)")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  cmd->add_option("--width", s.width, "Pixels (points for SVG and PDF), default 900")->check(whole_number_in(100, 16384));
  cmd->add_option("--height", s.height, "Pixels (points for SVG and PDF), default 500")->check(whole_number_in(100, 16384));
  cmd->add_option("--title", s.options.plot.title, "A title above the plot");
  add_input_options(cmd, s.input);
  add_clip_edit_options(cmd, s.edits);
  cmd->footer(R"(One curve a DoF, in the skeleton's units (its angle unit for angles, its length unit for
lengths), against time in seconds; axes with ticks, a legend. A DoF with limits gets its allowed
band shaded in its colour; where the file's value is outside the limits, the curve is drawn at the
limit (as forward kinematics takes it) and the frame is marked with a cross.

--quantity plots joints' motion instead, from forward kinematics and finite differences (README,
"Kinematic quantities"): speed one curve a joint, the others x, y and z a joint; lengths in the
skeleton's unit, angles in its angle unit, per second.

Examples:
  posec plot samples/arm/arm.skeleton.json samples/arm/wave.pose.csv --dofs shoulder.rz,elbow.angle -o arm.svg
  posec plot take.bvh --dofs Hips.Yrotation,LeftKnee.Xrotation --frames 0:300 -o knee.png
  posec plot take.bvh --quantity speed --joints LeftFoot,RightFoot -o feet.svg

Exit status: 0 success, 2 error (nothing is written).)");
  cmd->callback([state, &global, &run] {
    run = [state, &global] {
      State& st = *state;
      CompileOptions& o = st.options.input;
      o.skeleton_path = st.inputs.front();
      o.pose_paths.assign(st.inputs.begin() + 1, st.inputs.end());
      st.input.apply(o.read);
      st.edits.apply(o.clip);
      o.read.warnings = stderr_warnings(global);
      if (!st.quantity.empty()) st.options.quantity = parse_quantities(st.quantity).front().kind;
      st.options.plot.warnings = o.read.warnings;
      st.options.plot.width = st.width;
      st.options.plot.height = st.height;
      write_plot(st.options);
      return kExitOk;
    };
  });
}

}  // namespace posec::cli
