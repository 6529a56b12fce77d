// Options shared by `compile` and `convert`, mapped onto CompileOptions.
#include "cli/pipeline_options.hpp"

#include <cstdio>
#include <filesystem>

#include "cli/progress.hpp"
#include "posec/batch.hpp"

namespace posec::cli {

namespace {

// A batch: one job per input, progress on a terminal, one summary line, exit 2 if any failed.
int run_batch_command(PipelineState& s, const GlobalOptions& global, bool shared_skeleton) {
  CompileOptions& o = s.options;
  if (!o.write.output_path.empty()) throw InputError(in_file(o.write.output_path, "-o and --out-dir exclude each other"));
  std::string format = o.write.output_format;
  if (format.empty() && shared_skeleton) format = "csv";
  if (format.empty()) throw InputError(in_file(s.out_dir, "a batch needs --to FORMAT (csv, glb, gltf, bvh, json)"));
  if (shared_skeleton && s.inputs.size() < 2) throw InputError(in_file(s.out_dir, "a batch needs a skeleton and at least one pose file"));
  if (!o.write.poses_path.empty()) throw InputError(in_file(o.write.poses_path, "--poses names one file; a batch writes many"));
  if (!o.depfile.empty() && o.depfile != "-") {
    throw InputError(in_file(o.depfile, "in a batch every output gets its own OUTPUT.d: give --depfile without a file"));
  }
  std::vector<BatchJob> jobs = batch_jobs(o, s.inputs, shared_skeleton, s.out_dir, format);
  std::error_code error;
  std::filesystem::create_directories(s.out_dir, error);
  if (error) throw InputError(in_file(s.out_dir, "cannot create the output folder: " + error.message()));
  BatchOptions batch;
  batch.workers = o.write.threads;
  batch.fail_fast = s.fail_fast;
  ProgressBar progress(global.quiet);
  batch.on_result = [&](const BatchResult& result, std::size_t done, std::size_t total) {
    progress.clear();
    if (!global.quiet) {
      for (const std::string& w : result.warnings) std::fprintf(stderr, "posec: warning: %s\n", w.c_str());
    }
    for (const Diagnostic& d : result.errors) std::fprintf(stderr, "posec: error: %s\n", d.to_string().c_str());
    progress.update(done, total, result.label);
  };
  const std::vector<BatchResult> results = run_batch(std::move(jobs), batch);
  progress.clear();
  std::size_t written = 0;
  std::size_t failed = 0;
  for (const BatchResult& result : results) {
    written += result.status == BatchStatus::Written ? 1 : 0;
    failed += result.status == BatchStatus::Failed ? 1 : 0;
  }
  const std::size_t skipped = results.size() - written - failed;
  if (!global.quiet || failed > 0) {
    std::string line = "posec: " + std::to_string(written) + " of " + std::to_string(results.size()) +
                       " written to " + s.out_dir + ", " + std::to_string(failed) + " failed";
    if (skipped > 0) line += ", " + std::to_string(skipped) + " not started (--fail-fast)";
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  return failed == 0 ? kExitOk : kExitError;
}

}  // namespace

void add_pipeline_options(CLI::App* cmd, const std::shared_ptr<PipelineState>& state,
                          const GlobalOptions& global, Runner& run, bool shared_skeleton) {
  PipelineState& s = *state;
  cmd->add_option("inputs", s.inputs,
                  "SKELETON (posec JSON, BVH, glTF/GLB), then zero or more POSE files (JSON or CSV); `-` "
                  "reads standard input")
      ->required();
  cmd->add_option("-o,--output", s.options.write.output_path,
                  "Output file (.csv world matrices, .glb, .gltf, .bvh, .json skeleton); `-` for standard output");
  cmd->add_option("--out-dir", s.out_dir,
                  shared_skeleton ? "Batch: one output per pose file in DIR (name kept, extension from --to, default csv)"
                                  : "Batch: one output per input in DIR (name kept, extension from --to)");
  cmd->add_flag("--fail-fast", s.fail_fast, "Batch: stop at the first input that fails");
  cmd->add_option("--depfile", s.options.depfile,
                  "Write a Make/Ninja depfile of every file read (default FILE: OUTPUT.d; in a batch, each OUTPUT.d)")
      ->expected(0, 1)
      ->default_str("-");
  cmd->add_option("--to", s.options.write.output_format,
                  "Output format when the file name does not say (needed with -o -)")
      ->check(CLI::IsMember({"csv", "bvh", "json", "glb", "gltf"}));
  cmd->add_option("--csv", s.layout, "CSV layout: world matrices, or world positions only")
      ->check(CLI::IsMember({"matrices", "positions"}))
      ->default_str("matrices");
  cmd->add_option("--precision", s.options.write.csv.precision,
                  "Significant digits for numbers (default: shortest text that reads back exactly)")
      ->check(CLI::Range(1, 17));
  cmd->add_option("--poses", s.options.write.poses_path,
                  "With a skeleton JSON output: also write the clip as a pose file (.csv or .json)");
  cmd->add_option("--euler-order", s.options.write.bvh.euler_order,
                  "BVH output: rotation channels for joints that are not already BVH channels, in "
                  "CHANNELS order (default: the source's order, else zxy)")
      ->check(CLI::IsMember({"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}));
  cmd->add_option("--length-unit", s.length_unit,
                  "Convert lengths to this unit before writing (CSV and JSON keep the source's otherwise, BVH is "
                  "written in --bvh-units, glTF is always metres)")
      ->check(CLI::IsMember({"m", "cm", "mm", "in", "ft"}));
  cmd->add_option("--mesh", s.mesh, "glTF: a mesh that shows the skeleton: bones, the joints' boxes, or none")
      ->check(CLI::IsMember({"bones", "boxes", "none"}))
      ->default_str("bones");
  cmd->add_option("--buffers", s.buffers, "glTF (.gltf): binary data in a .bin beside it, or embedded")
      ->check(CLI::IsMember({"external", "embed"}))
      ->default_str("external");
  cmd->add_option("--bind-frame", s.bind_frame, "glTF: the frame (of the first clip) used as bind pose; default the rest pose")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--keep-constant", s.options.write.gltf.keep_constant,
                "glTF: keep channels that stay at their rest value (left out by default)");
  cmd->add_flag("--no-split", s.no_split,
                "glTF: a joint that is not translation·rotation·scale is an error (default: written over two nodes)");
  cmd->add_option("--scale", s.options.write.gltf.scale, "glTF: multiply lengths by this, on top of the conversion to metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--up", s.up, "glTF: the source's up axis; z turns a Z-up source into glTF's Y-up")
      ->check(CLI::IsMember({"y", "z"}))
      ->default_str("y");
  cmd->add_option("--name", s.options.write.clip_name, "glTF: the animation's name (one clip); default the file's name");
  cmd->add_option("--root", s.options.read.gltf.root, "glTF input: read the node tree under NODE instead of the first skin");
  cmd->add_option("--animation", s.options.read.gltf.animation, "glTF input: the animation to read, by name or index (default the first)");
  cmd->add_option("--limits", s.limits, "What to do with values outside a DoF's limits")
      ->check(CLI::IsMember({"clamp", "warn", "error", "ignore"}))
      ->default_str("clamp");
  cmd->add_option("--fps", s.fps, "Frame rate, overriding the input's")->check(CLI::PositiveNumber);
  cmd->add_option("--bvh-position", s.bvh_position,
                  "BVH input: position channels replace OFFSET (Blender, assimp) or add to it "
                  "(three.js)")
      ->check(CLI::IsMember({"replace", "add"}))
      ->default_str("replace");
  cmd->add_option("--bvh-units", s.bvh_units,
                  "The unit of BVH lengths (BVH has none): BVH input is read in it, BVH output written in it")
      ->check(CLI::IsMember({"cm", "m", "mm", "in", "ft"}))
      ->default_str("cm");
  cmd->add_flag("--no-end-sites", s.no_end_sites, "BVH input: drop End Sites (kept by default as <parent>_end)");
  cmd->add_flag("--trust-frame-data", s.options.read.bvh.trust_frame_data,
                "BVH input: take the motion lines as they are when Frames: disagrees (a warning)");
  cmd->add_option("-j,--threads", s.options.write.threads,
                  "Workers for a batch, threads for forward kinematics otherwise (default 0: one per core); "
                  "the output is the same for any number");

  cmd->callback([state, &global, &run, shared_skeleton] {
    run = [state, &global, shared_skeleton] {
      PipelineState& s = *state;
      CompileOptions& o = s.options;
      o.skeleton_path = s.inputs.front();
      o.pose_paths.assign(s.inputs.begin() + 1, s.inputs.end());
      o.read.limits = *parse_limit_policy(s.limits);
      o.read.bvh.position = s.bvh_position == "add" ? BvhPositionMode::Add : BvhPositionMode::Replace;
      o.read.bvh.units = *parse_length_unit(s.bvh_units);
      o.write.bvh_units = o.read.bvh.units;
      o.read.bvh.end_sites = !s.no_end_sites;
      o.write.csv.layout = s.layout == "positions" ? CsvLayout::Positions : CsvLayout::Matrices;
      o.write.bvh.precision = o.write.csv.precision;
      o.write.gltf.mesh = s.mesh == "boxes" ? GltfMesh::Boxes : s.mesh == "none" ? GltfMesh::None : GltfMesh::Bones;
      o.write.gltf.buffers = s.buffers == "embed" ? GltfBuffers::Embed : GltfBuffers::External;
      o.write.gltf.up = s.up == "z" ? UpAxis::Z : UpAxis::Y;
      o.write.gltf.split = !s.no_split;
      if (!s.length_unit.empty()) o.write.length_unit = parse_length_unit(s.length_unit);
      if (s.bind_frame >= 0) o.write.gltf.bind_frame = static_cast<std::size_t>(s.bind_frame);
      if (s.fps > 0.0) o.read.pose.fps_override = s.fps;
      o.read.warnings = stderr_warnings(global);
      o.write.warnings = o.read.warnings;
      if (!s.out_dir.empty()) return run_batch_command(s, global, shared_skeleton);
      if (o.write.output_path.empty()) throw InputError(in_file("posec", "an output is required: -o FILE, -o -, or --out-dir DIR"));
      if (o.depfile == "-") o.depfile = o.write.output_path + ".d";
      ProgressBar progress(global.quiet);
      if (progress.enabled()) {
        o.write.progress = [&progress, &o](std::size_t done, std::size_t total) {
          if (total >= 20000) progress.update(done, total, o.write.output_path);
        };
      }
      compile(o);
      return kExitOk;
    };
  });
}

}  // namespace posec::cli
