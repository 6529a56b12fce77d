// Output options shared by the commands that write clips.
#include "cli/output_options.hpp"

#include <unistd.h>

#include <algorithm>

#include "cli/option_checks.hpp"

namespace posec::cli {

namespace {

std::vector<std::string> output_format_strings() {
  std::vector<std::string> names;
  for (const std::string_view name : output_format_names()) names.emplace_back(name);
  return names;
}

// Output options that one format takes, and that have no effect on the others.
struct OutputOption {
  const char* name;
  std::vector<OutputFormat> formats;
  const char* takes;  // the formats, in words
};

// Warns of each output option given that the chosen output does not take.
}  // namespace

void warn_options_without_effect(const CLI::App& cmd, OutputFormat format, const Warnings& warnings) {
  const std::vector<OutputFormat> gltf = {OutputFormat::Glb, OutputFormat::Gltf};
  // Options that change what is stored: without their effect the output would not be what was
  // asked for, so they are refused rather than warned of.
  for (const char* name : {"--optimize", "--shell", "--quantize-rotations", "--compress", "--cubic"}) {
    if (cmd.count(name) > 0 && std::find(gltf.begin(), gltf.end(), format) == gltf.end()) {
      throw InputError(in_options(std::string(name) + " applies to glTF output (.glb, .gltf) only, not " +
                                  std::string(format_name(format)) + " output"));
    }
  }
  const OutputOption options[] = {
      {"--mesh", gltf, "glTF"},          {"--bind-frame", gltf, "glTF"},
      {"--keep-constant", gltf, "glTF"}, {"--no-split", gltf, "glTF"},
      {"--scale", gltf, "glTF"},         {"--up", gltf, "glTF"},
      {"--name", gltf, "glTF"},          {"--buffers", {OutputFormat::Gltf}, ".gltf"},
      {"--csv", {OutputFormat::WorldCsv}, "world CSV"},
      {"--frame", {OutputFormat::WorldCsv}, "world CSV"},
      {"--angle-unit", {OutputFormat::WorldCsv}, "world CSV"},
      {"--smooth", {OutputFormat::WorldCsv}, "world CSV"},
      {"--euler-order", {OutputFormat::Bvh}, "BVH"},
      {"--precision", {OutputFormat::WorldCsv, OutputFormat::Bvh, OutputFormat::SkeletonJson}, "CSV, BVH and JSON"},
  };
  for (const OutputOption& option : options) {
    if (cmd.count(option.name) == 0) continue;
    if (std::find(option.formats.begin(), option.formats.end(), format) != option.formats.end()) continue;
    warnings(std::string(option.name) + " applies to " + option.takes + " output only; it has no effect on " +
             std::string(format_name(format)) + " output");
  }
}

void refuse_binary_on_terminal(const std::string& output_path, OutputFormat format) {
  // Binary on a terminal is noise that can upset it, as other binary tools say.
  if (output_path == "-" && format == OutputFormat::Glb && ::isatty(STDOUT_FILENO) != 0) {
    throw InputError(in_options("a GLB is binary and standard output is a terminal: redirect it (-o - > out.glb, "
                                "or a pipe), give -o FILE, or write --to gltf --buffers embed"));
  }
}

void OutputOptions::add(CLI::App* cmd, WriteOptions& write) {
  cmd->add_option("-o,--output", write.output_path,
                  "Output file (.csv world matrices, .glb, .gltf, .bvh, .json skeleton); `-` for standard output");
  cmd->add_option("--to", write.output_format,
                  "Output format when the file name does not say (needed with -o -)")
      ->check(CLI::IsMember(output_format_strings()));
  add_quantity_options(cmd, quantities);
  cmd->add_option("--precision", write.csv.precision,
                  "Significant digits for numbers (default: shortest text that reads back exactly)")
      ->check(whole_number_in(1, 17));
  cmd->add_option("--poses", write.poses_path,
                  "With a skeleton JSON output: also write the clip as a pose file (.csv or .json)");
  cmd->add_option("--euler-order", write.bvh.euler_order,
                  "BVH output: every joint's rotation channels in this CHANNELS order, re-expressed through "
                  "the rotation matrix where they are in another (default: BVH channels as they are, other "
                  "joints in the source's most common order, else zxy)")
      ->check(CLI::IsMember({"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}));
  cmd->add_option("--length-unit", length_unit,
                  "Convert lengths to this unit before writing (CSV and JSON keep the source's otherwise, BVH is "
                  "written in --bvh-units, glTF is always metres)")
      ->check(CLI::IsMember({"m", "cm", "mm", "in", "ft"}));
  cmd->add_option("--mesh", mesh, "glTF: a mesh that shows the skeleton: bones, the joints' boxes, or none")
      ->check(CLI::IsMember({"bones", "boxes", "none"}))
      ->default_str("bones");
  cmd->add_option("--buffers", buffers, "glTF (.gltf): binary data in a .bin beside it, or embedded")
      ->check(CLI::IsMember({"external", "embed"}))
      ->default_str("external");
  cmd->add_option("--bind-frame", bind_frame, "glTF: the frame (of the first clip) used as bind pose; default the rest pose")
      ->check(whole_number_in(0, 1LL << 53));
  cmd->add_flag("--keep-constant", write.gltf.keep_constant,
                "glTF: keep channels that stay at their rest value (left out by default)");
  cmd->add_flag("--no-split", no_split,
                "glTF: a joint that is not translation·rotation·scale is an error (default: written over two nodes)");
  cmd->add_option("--scale", write.gltf.scale, "glTF: multiply lengths by this, on top of the conversion to metres")
      ->check(number_in(1e-6, 1e6));
  cmd->add_option("--up", up, "glTF: the source's up axis; z turns a Z-up source into glTF's Y-up")
      ->check(CLI::IsMember({"y", "z"}))
      ->default_str("y");
  cmd->add_option("--name", write.clip_name, "glTF: the animation's name (one clip); default the file's name");
  cmd->add_option("--optimize", optimize,
                  "glTF: remove keys while every joint (and its --shell) stays within this distance of the "
                  "per-frame animation at every frame, as players interpolate: 1mm, 0.5cm, 0.001 (metres)");
  cmd->add_option("--shell", shell,
                  "glTF, with --optimize: points this far along each joint's axes count too (default a tenth "
                  "of the skeleton's height)");
  cmd->add_option("--quantize-rotations", rotation_bits,
                  "glTF, with --optimize: rotations as normalised 16-bit shorts or 8-bit bytes, their error spent "
                  "from --optimize's tolerance; with --compress meshopt, at most 4 to 16 bits a component "
                  "(meshopt's QUATERNION filter; each track at the fewest its share of the tolerance allows). "
                  "A track these cannot hold within the tolerance is stored finer (shorts, else floats)")
      ->check(CLI::Range(4, 16));
  cmd->add_flag("--cubic", cubic,
                "glTF, with --optimize: tracks stored as floats may take CUBICSPLINE keys (fitted tangents) where "
                "they take fewer bytes, within the same tolerance");
  cmd->add_option("--compress", compress,
                  "glTF: meshopt compresses every buffer (EXT_meshopt_compression; players need meshoptimizer's "
                  "decoder, as three.js's MeshoptDecoder). Lossless, but with --optimize translations are rounded "
                  "within a sixteenth of its tolerance")
      ->check(CLI::IsMember({"meshopt"}));
}

void OutputOptions::apply(const CLI::App& cmd, WriteOptions& write, const ReadOptions& read) const {
  write.bvh_units = read.bvh.units;
  quantities.apply(write.csv);
  write.bvh.precision = write.csv.precision;
  write.bvh.reexpress = cmd.count("--euler-order") > 0;
  write.gltf.mesh = mesh == "boxes" ? GltfMesh::Boxes : mesh == "none" ? GltfMesh::None : GltfMesh::Bones;
  write.gltf.buffers = buffers == "embed" ? GltfBuffers::Embed : GltfBuffers::External;
  write.gltf.up = up == "z" ? UpAxis::Z : UpAxis::Y;
  write.gltf.split = !no_split;
  if (!length_unit.empty()) write.length_unit = parse_length_unit(length_unit);
  if (bind_frame >= 0) write.gltf.bind_frame = static_cast<std::size_t>(bind_frame);
  if (!optimize.empty()) write.gltf.optimize = parse_length_in_metres(optimize, "--optimize");
  if (!shell.empty()) {
    if (optimize.empty()) throw InputError(in_options("--shell sizes --optimize's measure: give --optimize TOL too"));
    write.gltf.shell_radius = parse_length_in_metres(shell, "--shell");
  }
  write.gltf.meshopt = compress == "meshopt";
  if (cubic) {
    if (optimize.empty()) throw InputError(in_options("--cubic fits --optimize's keys: give --optimize TOL too"));
    write.gltf.cubic = true;
  }
  if (rotation_bits != 0) {
    if (optimize.empty()) {
      throw InputError(in_options("--quantize-rotations spends --optimize's tolerance: give --optimize TOL too"));
    }
    if (!write.gltf.meshopt && rotation_bits != 8 && rotation_bits != 16) {
      throw InputError(in_options("--quantize-rotations " + std::to_string(rotation_bits) +
                                  ": glTF stores rotations as 16-bit shorts or 8-bit bytes; 4 to 16 bits need "
                                  "--compress meshopt (its QUATERNION filter)"));
    }
    write.gltf.rotation_bits = rotation_bits;
  }
}

}  // namespace posec::cli
