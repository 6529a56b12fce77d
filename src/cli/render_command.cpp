// `posec render INPUT [POSE] -o OUT.png|svg|pdf`: a picture of a clip's frames.
#include <cstdlib>

#include "cli/commands.hpp"
#include "cli/input_options.hpp"
#include "cli/option_checks.hpp"
#include "posec/pipeline/compile.hpp"

namespace posec::cli {

namespace {

// "A:B:STEP" (B and STEP may be left out: the clip's end, every frame).
PictureOptions::Overlay parse_overlay(const std::string& text) {
  PictureOptions::Overlay overlay;
  std::size_t fields[3] = {0, 0, 1};
  bool given[3] = {false, false, false};
  std::size_t start = 0;
  for (int i = 0; i < 3 && start <= text.size(); ++i) {
    const std::size_t colon = text.find(':', start);
    const std::string field = text.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!field.empty()) {
      char* end = nullptr;
      const long long value = std::strtoll(field.c_str(), &end, 10);
      if (end != field.c_str() + field.size() || value < (i == 2 ? 1 : 0)) {
        throw InputError(in_options("--frames \"" + text + "\": expected A:B:STEP, whole numbers (A, B ≥ 0, STEP ≥ 1)"));
      }
      fields[i] = static_cast<std::size_t>(value);
      given[i] = true;
    }
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  overlay.first = fields[0];
  if (given[1]) overlay.end = fields[1];
  overlay.step = fields[2];
  return overlay;
}

}  // namespace

void add_render_command(CLI::App& app, const GlobalOptions& global, Runner& run) {
  CLI::App* cmd = app.add_subcommand("render", "Draw a clip's skeleton as a picture (PNG, SVG or PDF)");
  struct State {
    std::vector<std::string> inputs;
    CompileOptions options;
    std::string view = "persp";
    std::string up = "y";
    std::string size = "800x800";
    std::string sheet;
    std::string frames;
    long long frame = 0;
    std::string limits = "clamp";
    std::string mesh = "auto";
    InputOptions input;
  };
  auto state = std::make_shared<State>();
  State& s = *state;
  cmd->add_option("inputs", s.inputs, "SKELETON (posec JSON, BVH, glTF/GLB), then at most one POSE file; `-` reads standard input")
      ->required()
      ->expected(1, 2);
  cmd->add_option("-o,--output", s.options.write.output_path, "The picture: .png, .svg or .pdf")->required();
  cmd->add_option("--to", s.options.write.output_format, "The picture's format when the name does not say (needed with -o -)")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  cmd->add_option("--view", s.view, "front, back, left, right, top, or persp (a three-quarter perspective)")
      ->check(CLI::IsMember({"front", "back", "left", "right", "top", "persp"}))
      ->default_str("persp");
  cmd->add_option("--up", s.up, "The world's up axis: y (BVH, glTF) or z")->check(CLI::IsMember({"y", "z"}))->default_str("y");
  cmd->add_option("--size", s.size, "WxH pixels (points for SVG and PDF), each 1 to 16384")->default_str("800x800");
  cmd->add_option("--background", s.options.write.picture.background, "#rrggbb, or none (a transparent PNG)")
      ->default_str("#ffffff");
  cmd->add_option("--frame", s.frame, "The frame drawn (default 0)")->check(whole_number_in(0, 1LL << 53));
  cmd->add_option("--frames", s.frames, "A:B:STEP: frames A, A+STEP, … before B drawn over each other, the earlier fainter");
  cmd->add_option("--sheet", s.sheet, "COLSxROWS: a contact sheet of evenly spaced frames, each labelled with its frame and time");
  cmd->add_flag("--labels", s.options.write.picture.labels, "Write every joint's name beside it");
  cmd->add_option("--trail", s.options.write.picture.trails, "Draw this joint's path through the clip (repeatable, or comma-separated)")
      ->delimiter(',');
  cmd->add_option("--mesh", s.mesh, "auto (a glTF's skinned mesh, when it has one), boxes (the joints' boxes), or none")
      ->check(CLI::IsMember({"auto", "boxes", "none"}))
      ->default_str("auto");
  cmd->add_option("--limits", s.limits, "What to do with values outside a DoF's limits")
      ->check(CLI::IsMember({"clamp", "warn", "error", "ignore"}))
      ->default_str("clamp");
  add_input_options(cmd, s.input);
  cmd->add_option("-j,--threads", s.options.write.threads, "Threads for forward kinematics (default 0: one per core)")
      ->check(whole_number_in(0, 4096));
  cmd->footer(R"(The camera frames the whole clip, so every frame of a picture shares one scale; see README,
"Pictures", for its formulas. Bones go from each joint to its children; joints are dots (End
Sites smaller), the root a square; left and right in two colours (names with Left/Right, L_/R_,
.L/.R, _l/_r); a ground grid under the lowest point and the world's axes at the bottom left
(x red, y green, z blue). A glTF's skinned mesh is drawn under the bones, posed by linear blend
skinning and flat-shaded (--mesh boxes draws a posec skeleton's joint boxes the same way).

Examples:
  posec render samples/humanoid/humanoid.skeleton.json samples/humanoid/walk.pose.csv -o walk.png
  posec render take.bvh -o take.svg --view front --frame 120 --labels
  posec render take.bvh -o sheet.png --sheet 5x4 --size 1600x1280
  posec render take.bvh -o steps.pdf --frames 0:200:20 --trail LeftFoot,RightFoot
  posec render samples/humanoid/humanoid.skeleton.json samples/humanoid/walk.pose.csv -o boxes.png --mesh boxes

Exit status: 0 success, 2 error (nothing is written).)");
  cmd->callback([state, &global, &run] {
    run = [state, &global] {
      State& st = *state;
      CompileOptions& o = st.options;
      o.skeleton_path = st.inputs.front();
      o.pose_paths.assign(st.inputs.begin() + 1, st.inputs.end());
      st.input.apply(o.read);
      o.read.warnings = stderr_warnings(global);
      o.write.warnings = o.read.warnings;
      o.write.bvh_units = o.read.bvh.units;
      o.clip.limits = *parse_limit_policy(st.limits);
      const OutputFormat format = resolve_output_format(o.write.output_path, o.write.output_format);
      if (format != OutputFormat::Png && format != OutputFormat::Svg && format != OutputFormat::Pdf) {
        throw InputError(in_file(o.write.output_path, "posec render writes pictures: name the file .png, .svg or .pdf"));
      }
      PictureOptions& p = o.write.picture;
      p.view = *parse_view(st.view);
      p.mesh = st.mesh == "boxes" ? PictureMesh::Boxes : st.mesh == "none" ? PictureMesh::None : PictureMesh::Input;
      o.read.gltf.read_mesh = p.mesh == PictureMesh::Input;
      p.up = st.up == "z" ? WorldUp::Z : WorldUp::Y;
      std::tie(p.width, p.height) = parse_size(st.size, "--size", kMaxPictureSide);
      p.frame = static_cast<std::size_t>(st.frame);
      if (!st.frames.empty()) p.overlay = parse_overlay(st.frames);
      if (!st.sheet.empty()) std::tie(p.sheet_columns, p.sheet_rows) = parse_size(st.sheet, "--sheet", 100);
      compile(o);
      return kExitOk;
    };
  });
}

}  // namespace posec::cli
