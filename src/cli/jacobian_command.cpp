// `posec jacobian SKELETON [POSE] --joint NAME`: one joint's analytic Jacobian, frame by frame.
#include <cmath>
#include <cstdlib>

#include "cli/clip_options.hpp"
#include "cli/option_checks.hpp"
#include "cli/commands.hpp"
#include "cli/input_options.hpp"
#include "posec/pipeline/jacobian.hpp"

namespace posec::cli {

void add_jacobian_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand("jacobian", "One joint's Jacobian with respect to every DoF of Φ, frame by frame (CSV)");
  struct State {
    std::vector<std::string> inputs;
    std::string joint;
    std::string point;
    std::string quaternions = "components";
    std::string output = "-";
    int precision = 0;
    std::string limits = "clamp";
    InputOptions input;
    ClipEditOptions edits;
  };
  auto state = std::make_shared<State>();
  cmd->add_option("inputs", state->inputs, "SKELETON (posec JSON, BVH or glTF/GLB), then at most one POSE file; "
                                           "without one, the skeleton's own clip or its rest pose; `-` reads standard input")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--joint", state->joint, "The joint whose frame the Jacobian is of")->required();
  cmd->add_option("--point", state->point, "A point fixed in the joint's frame, x,y,z in the skeleton's length unit "
                                           "(an effector's offset); default its origin");
  cmd->add_option("--quaternions", state->quaternions,
                  "A quaternion's columns: its four components (through the normalisation), or three of a rotation "
                  "increment about the axes of the frame it turns in")
      ->check(CLI::IsMember({"components", "increment"}))
      ->default_str("components");
  cmd->add_option("-o,--output", state->output, "Output CSV; `-` (the default) for standard output");
  cmd->add_option("--precision", state->precision, "Significant digits (default: shortest text that reads back exactly)")
      ->check(CLI::Range(1, 17));
  cmd->add_option("--limits", state->limits, "What to do with values outside a DoF's limits, before differentiating")
      ->check(CLI::IsMember({"clamp", "warn", "error", "ignore"}))
      ->default_str("clamp");
  add_input_options(cmd, state->input);
  add_clip_edit_options(cmd, state->edits);
  cmd->footer(R"(The CSV: a header frame,time,row, then one column per DoF named <joint>.<dof> as in Φ (with
--quaternions increment, a quaternion's three as <joint>.<prefix>.rx, .ry, .rz); six rows per frame:
x, y, z, the point's linear velocity per unit of each DoF (in the skeleton's length unit), then
wx, wy, wz, the frame's angular velocity (radians), both in world axes. A column is the derivative
per radian for an angle DoF (whatever unit the file stores angles in), per length unit for a
translation, per unit for a scale, a shear or a quaternion component. Columns of DoFs that do not
move the joint are 0.

Examples:
  posec jacobian samples/arm/arm.skeleton.json samples/arm/wave.pose.csv --joint hand -o J.csv
  posec jacobian samples/arm/arm.skeleton.json --joint hand --point 0,0.1,0
  posec jacobian take.bvh --joint RightHand --frames 0:10 --quaternions increment

Exit status: 0 success, 2 error.)");
  cmd->callback([state, &global, &run] {
    run = [state, &global] {
      const State& s = *state;
      JacobianRunOptions options;
      options.input.skeleton_path = s.inputs.front();
      options.input.pose_paths.assign(s.inputs.begin() + 1, s.inputs.end());
      s.input.apply(options.input.read);
      options.input.read.warnings = stderr_warnings(global);
      s.edits.apply(options.input.clip);
      options.input.clip.limits = *parse_limit_policy(s.limits);
      options.joint = s.joint;
      if (!s.point.empty()) options.point = parse_point(s.point, "--point");
      options.jacobian.quaternion_increments = s.quaternions == "increment";
      options.output_path = s.output;
      options.precision = s.precision;
      write_jacobian(options);
      return kExitOk;
    };
  });
}

}  // namespace posec::cli
