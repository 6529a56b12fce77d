// `posec diff A B`: exit 0 same, 1 different, 2 error, as diff(1).
#include <cstdio>

#include "cli/commands.hpp"
#include "posec/diff.hpp"

namespace posec::cli {

void add_diff_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand("diff", "Compare the world matrices of two inputs, joint by joint and frame by frame");
  struct State {
    std::string a, b, pose_a, pose_b, bvh_units = "cm", units_a, units_b;
    double pos_tol = -1, rot_tol = 1e-4, scale_tol = 1e-6;
    std::size_t max_report = 10;
    bool json = false;
    bool trust = false;
  };
  auto state = std::make_shared<State>();
  cmd->add_option("a", state->a, "First input: world CSV, glTF/GLB, BVH, or posec skeleton (with --pose-a)")->required();
  cmd->add_option("b", state->b, "Second input, as A; `-` reads a world CSV from standard input")->required();
  cmd->add_option("--pose-a", state->pose_a, "Pose file for a posec skeleton A (default its rest pose)");
  cmd->add_option("--pose-b", state->pose_b, "Pose file for a posec skeleton B");
  cmd->add_option("--pos-tol", state->pos_tol, "Position tolerance, in A's length unit (default 1e-6 × A's skeleton height)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--rot-tol", state->rot_tol, "Rotation tolerance in degrees")->check(CLI::NonNegativeNumber)->default_str("1e-4");
  cmd->add_option("--scale-tol", state->scale_tol, "Scale tolerance, relative")->check(CLI::NonNegativeNumber)->default_str("1e-6");
  cmd->add_option("--max-report", state->max_report, "Report at most N worst differences")->default_str("10");
  cmd->add_flag("--json", state->json, "Write the report as JSON");
  cmd->add_option("--bvh-units", state->bvh_units, "BVH inputs: the unit of their lengths")
      ->check(CLI::IsMember({"cm", "m", "mm", "in", "ft"}))->default_str("cm");
  cmd->add_option("--units-a", state->units_a,
                  "A's length unit when A is a BVH (instead of --bvh-units) or a world CSV (which carries none)")
      ->check(CLI::IsMember({"cm", "m", "mm", "in", "ft"}));
  cmd->add_option("--units-b", state->units_b, "B's length unit, as --units-a")
      ->check(CLI::IsMember({"cm", "m", "mm", "in", "ft"}));
  cmd->add_flag("--trust-frame-data", state->trust, "BVH inputs: take motion lines as they are when Frames: disagrees");
  cmd->footer(R"(Examples:
  posec diff golden.csv out.csv
  posec compile arm.skeleton.json wave.pose.csv -o - --to csv | posec diff golden.csv -
  posec diff clip.bvh clip.glb --pos-tol 1e-4 --json
  posec diff arm.skeleton.json clip.glb --pose-a wave.pose.csv

Exit status: 0 same, 1 different, 2 error.)");
  cmd->callback([state, &global, &run] {
    run = [state, &global] {
      auto side = [&](const std::string& path, const std::string& pose, const std::string& units) {
        ReadOptions read;
        read.warnings = stderr_warnings(global);
        read.limits = LimitPolicy::Ignore;  // compare what the files say
        read.bvh.units = *parse_length_unit(units.empty() ? state->bvh_units : units);
        read.bvh.trust_frame_data = state->trust;
        std::optional<LengthUnit> label;
        if (!units.empty()) label = parse_length_unit(units);
        return load_world_series(path, pose, read, label);
      };
      const WorldSeries a = side(state->a, state->pose_a, state->units_a);
      const WorldSeries b = side(state->b, state->pose_b, state->units_b);
      DiffOptions options;
      if (state->pos_tol >= 0) options.pos_tol = state->pos_tol;
      options.rot_tol = state->rot_tol;
      options.scale_tol = state->scale_tol;
      options.max_report = state->max_report;
      const DiffReport report = diff_worlds(a, b, options);
      const std::string text = state->json ? report.json() : report.text();
      std::fwrite(text.data(), 1, text.size(), stdout);
      if (std::fflush(stdout) != 0) return kExitError;
      return report.same ? kExitOk : kExitDifferent;
    };
  });
}

}  // namespace posec::cli
