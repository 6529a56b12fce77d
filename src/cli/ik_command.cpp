// `posec ik SKELETON TARGETS -o OUT`: Φ that reaches the targets, frame by frame, written in any
// output format.
#include <cstdio>

#include "cli/clip_options.hpp"
#include "cli/commands.hpp"
#include "cli/input_options.hpp"
#include "cli/option_checks.hpp"
#include "cli/output_options.hpp"
#include "posec/base/number_format.hpp"
#include "posec/pipeline/ik.hpp"

namespace posec::cli {

namespace {

std::vector<std::string> split_names(const std::vector<std::string>& lists) {
  std::vector<std::string> names;
  for (const std::string& list : lists) {
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t comma = list.find(',', start);
      const std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!name.empty()) names.push_back(name);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return names;
}

std::vector<TwoBoneRequest> two_bone_requests(const std::vector<std::string>& chains, const std::vector<std::string>& poles) {
  if (chains.size() != poles.size()) {
    throw InputError(in_options("--two-bone and --pole go in pairs: " + std::to_string(chains.size()) + " chain(s), " +
                                std::to_string(poles.size()) + " pole(s)"));
  }
  std::vector<TwoBoneRequest> requests;
  for (std::size_t i = 0; i < chains.size(); ++i) {
    const std::vector<std::string> joints = split_names({chains[i]});
    if (joints.size() != 3) throw InputError(in_options("--two-bone \"" + chains[i] + "\": expected three joints ROOT,MID,TIP"));
    requests.push_back({joints[0], joints[1], joints[2], parse_point(poles[i], "--pole")});
  }
  return requests;
}

// The warning when some targets were not reached: how many, and the worst and where.
std::string missed_warning(const IkSummary& summary) {
  std::string text = std::to_string(summary.missed) + " target(s) in " + std::to_string(summary.frames_missed) + " of " +
                     std::to_string(summary.frames) + " frame(s) not reached; the worst: joint \"" + summary.worst_joint +
                     "\" at frame " + std::to_string(summary.worst_frame) + ", " + format_number(summary.worst_position, 6) +
                     " from its position target";
  if (summary.worst_orientation > 0.0) text += " and " + format_number(summary.worst_orientation, 6) + " rad from its orientation";
  return text + " (the closest poses found are written)";
}

}  // namespace

void add_ik_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand("ik", "Inverse kinematics: the poses that bring joints to targets, frame by frame");
  struct State {
    std::vector<std::string> inputs;
    std::string init = "rest";
    std::vector<std::string> effectors, free, lock, two_bone, poles;
    std::string limits = "clamp";
    double tolerance = 0.0, angle_tolerance = 0.0, length = 0.0;
    int max_iterations = 100;
    int restarts = 0;
    std::string report;
    IkRunOptions options;
    OutputOptions output;
    InputOptions input;
    ClipEditOptions edits;
  };
  auto state = std::make_shared<State>();
  State& s = *state;
  cmd->add_option("inputs", s.inputs, "SKELETON (posec JSON, BVH or glTF/GLB), then TARGETS (a world CSV of positions or "
                                      "matrices, or posec-ik-targets JSON); `-` reads standard input")
      ->required()
      ->expected(2);
  cmd->add_option("--init", s.init,
                  "Where each frame starts: rest (the rest pose, then each frame from the one before), source (the "
                  "SKELETON file's own motion, frame by frame), or a POSE file (one frame: the first frame's start; "
                  "one per target frame: each frame's)")
      ->default_str("rest");
  cmd->add_option("--effectors", s.effectors, "Only these of the targets' joints (comma-separated)")->delimiter(',');
  cmd->add_option("--free", s.free, "Only these joints' DoFs move (comma-separated; default all, the root's translation included)")
      ->delimiter(',');
  cmd->add_option("--lock", s.lock, "These joints' DoFs do not move (comma-separated)")->delimiter(',');
  cmd->add_option("--two-bone", s.two_bone, "ROOT,MID,TIP: solve this chain in closed form, its TIP's position target "
                                            "reached exactly when within reach (repeatable, one --pole each)");
  cmd->add_option("--pole", s.poles, "x,y,z in world space: the side the chain's middle joint bends towards");
  cmd->add_option("--limits", s.limits, "clamp (default): the solver keeps every DoF within its limits, the start "
                                        "clamped into them; warn or error: also say when the start is outside; ignore: "
                                        "the limits are not used")
      ->check(CLI::IsMember({"clamp", "warn", "error", "ignore"}))
      ->default_str("clamp");
  cmd->add_option("--tolerance", s.tolerance, "A position target is reached within this distance (the skeleton's length "
                                              "unit; default 1e-7 × its height)")
      ->check(number_in(1e-300, 1e300));
  cmd->add_option("--angle-tolerance", s.angle_tolerance, "An orientation target is reached within this angle (radians; "
                                                          "default 1e-7)")
      ->check(number_in(1e-300, 10.0));
  cmd->add_option("--max-iterations", s.max_iterations, "Solver iterations per frame at most (default 100)")
      ->check(whole_number_in(1, 100000));
  cmd->add_option("--restarts", s.restarts, "When a frame's targets are not reached, try again from up to N pseudo-random "
                                            "starts within the limits and keep the best (default 0; the same for any -j)")
      ->check(whole_number_in(0, 10000));
  cmd->add_option("--length-scale", s.length, "The characteristic length that weighs a position error against an "
                                              "orientation error of 1 rad (default: the skeleton's height)")
      ->check(number_in(1e-300, 1e300));
  cmd->add_option("--report", s.report, "Write per frame and effector the residuals, the iterations and whether it was "
                                        "reached (CSV, or JSON for a .json name)");
  s.output.add(cmd, s.options.input.write);
  cmd->add_option("--depfile", s.options.input.depfile, "Write a Make/Ninja depfile of every file read (default FILE: OUTPUT.d)")
      ->expected(0, 1)
      ->default_str("-");
  add_input_options(cmd, s.input);
  add_clip_edit_options(cmd, s.edits);
  cmd->add_option("-j,--threads", s.options.input.write.threads,
                  "Threads (default 0: one per core); frames are solved in parallel only when each has a start of its "
                  "own (--init source or a pose file), and the output is the same for any number")
      ->check(whole_number_in(0, 4096));
  cmd->footer(R"(TARGETS is a world CSV as `posec compile --csv positions` (position targets) or the matrices
form (position and orientation targets) writes it, one row per frame and joint, or posec JSON
("format": "posec-ik-targets", see docs/formats.md): per effector a joint, a point in its frame,
positions and/or orientations per frame, weights, tolerances and a two-bone chain. A pose file
comes out as -o OUT.skeleton.json --poses OUT.pose.csv (or .json).

The solver is damped least squares with Levenberg–Marquardt damping on the analytic Jacobian;
limits are kept by an active set. Position rows are divided by the skeleton's height, so that a
position error of one height weighs as an orientation error of one radian.

Examples:
  posec compile take.bvh --csv positions -o P.csv && posec ik take.bvh P.csv -o fit.bvh
  posec ik samples/humanoid/humanoid.skeleton.json samples/humanoid/reach.ik.json -o reach.glb --report r.csv
  posec ik arm.skeleton.json hand.csv -o arm.skeleton.json --poses arm.pose.csv --free shoulder,elbow,wrist
  posec ik humanoid.skeleton.json feet.csv -o walk.bvh --two-bone upperleg_l,lowerleg_l,foot_l --pole 0.1,0.5,1
  posec ik take.bvh P.csv -o fit.csv --init source -j 4 --csv positions

Exit status: 0 every target of every frame reached within its tolerance; 1 some not (the closest
poses are still written, and a warning says how many and the worst); 2 error (nothing written).)");
  cmd->callback([cmd, state, &global, &run] {
    run = [cmd, state, &global] {
      State& s = *state;
      IkRunOptions& options = s.options;
      CompileOptions& input = options.input;
      input.skeleton_path = s.inputs[0];
      options.targets_path = s.inputs[1];
      if (s.init == "source") {
        options.start = IkStart::Source;
      } else if (s.init != "rest") {
        options.start = IkStart::Source;
        input.pose_paths = {s.init};
      }
      s.input.apply(input.read);
      s.edits.apply(input.clip);
      input.clip.limits = *parse_limit_policy(s.limits);
      input.read.warnings = stderr_warnings(global);
      input.write.warnings = input.read.warnings;
      s.output.apply(*cmd, input.write, input.read);
      if (input.write.output_path.empty()) throw InputError(in_options("an output is required: -o FILE or -o -"));
      const OutputFormat format = resolve_output_format(input.write.output_path, input.write.output_format);
      warn_options_without_effect(*cmd, format, input.write.warnings);
      refuse_binary_on_terminal(input.write.output_path, format);
      if (input.depfile == "-") input.depfile = input.write.output_path + ".d";
      options.effectors = s.effectors;
      options.free = s.free;
      options.lock = s.lock;
      options.two_bone = two_bone_requests(s.two_bone, s.poles);
      options.settings.respect_limits = input.clip.limits != LimitPolicy::Ignore;
      options.settings.max_iterations = s.max_iterations;
      options.settings.restarts = s.restarts;
      if (s.tolerance > 0.0) options.settings.position_tolerance = s.tolerance;
      if (s.angle_tolerance > 0.0) options.settings.orientation_tolerance = s.angle_tolerance;
      options.settings.characteristic_length = s.length;
      options.report_path = s.report;
      const IkSummary summary = solve_ik(options);
      if (summary.reached()) return kExitOk;
      // Said even with --quiet: it is why the exit status is 1.
      std::fprintf(stderr, "posec: warning: %s\n", missed_warning(summary).c_str());
      return kExitDifferent;
    };
  });
}

}  // namespace posec::cli
