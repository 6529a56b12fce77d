// The format table. A new format is a row here, with its reader's opening function and its
// writer's maker in files of their own.
#include "posec/formats/format_table.hpp"

#include <array>

namespace posec {

namespace {

constexpr std::array<std::string_view, 1> kCsv = {"csv"};
constexpr std::array<std::string_view, 1> kBvh = {"bvh"};
constexpr std::array<std::string_view, 1> kJson = {"json"};
constexpr std::array<std::string_view, 1> kPoseJson = {"pose.json"};
constexpr std::array<std::string_view, 1> kGlb = {"glb"};
constexpr std::array<std::string_view, 1> kGltf = {"gltf"};
constexpr std::array<std::string_view, 1> kPng = {"png"};
constexpr std::array<std::string_view, 1> kSvg = {"svg"};
constexpr std::array<std::string_view, 1> kPdf = {"pdf"};

// Outputs first, in the order --help lists them.
const std::array<FormatEntry, 10> kTable = {{
    {FileKind::WorldCsv, "csv", "a world CSV (posec's world matrices or positions)", "world-matrix CSV", {},
     OutputFormat::WorldCsv, nullptr, nullptr, &make_world_csv_writer, &check_world_csv_file},
    {FileKind::Bvh, "bvh", "a BVH file", "BVH", kBvh, OutputFormat::Bvh, &open_bvh_input, nullptr, &make_bvh_writer,
     &check_bvh_file},
    {FileKind::SkeletonJson, "json", "a posec skeleton (JSON)", "posec skeleton JSON (and a pose file beside it)",
     kJson, OutputFormat::SkeletonJson, &open_skeleton_json_input, nullptr, &make_skeleton_json_writer,
     &check_skeleton_json_file},
    {FileKind::Glb, "glb", "a GLB (binary glTF) file", "binary glTF", kGlb, OutputFormat::Glb, &open_gltf_input,
     nullptr, &make_gltf_writer, &check_gltf_file},
    {FileKind::GltfJson, "gltf", "a glTF file", "glTF JSON with a .bin or embedded buffers", kGltf,
     OutputFormat::Gltf, &open_gltf_input, nullptr, &make_gltf_writer, &check_gltf_file},
    {FileKind::Png, "png", "a PNG picture", "a picture of the clip (see posec render)", kPng, OutputFormat::Png, nullptr,
     nullptr, &make_picture_writer, nullptr},
    {FileKind::Svg, "svg", "an SVG picture", "a picture of the clip as SVG", kSvg, OutputFormat::Svg, nullptr, nullptr,
     &make_picture_writer, nullptr},
    {FileKind::Pdf, "pdf", "a PDF picture", "a picture of the clip as PDF", kPdf, OutputFormat::Pdf, nullptr, nullptr,
     &make_picture_writer, nullptr},
    {FileKind::PoseJson, "", "a posec pose file (JSON)", "", kPoseJson, std::nullopt, nullptr, &open_pose_file,
     nullptr, &check_pose_json_file},
    {FileKind::PoseCsv, "", "a pose CSV", "", kCsv, std::nullopt, nullptr, &open_pose_file, nullptr,
     &check_pose_csv_file},
}};

const FormatEntry kUnknown = {FileKind::Unknown, "", "a file of no format posec knows", "", {}, std::nullopt,
                              nullptr, nullptr, nullptr, nullptr};

}  // namespace

std::span<const FormatEntry> format_table() { return kTable; }

const FormatEntry& format_entry(FileKind kind) {
  for (const FormatEntry& entry : kTable) {
    if (entry.kind == kind) return entry;
  }
  return kUnknown;
}

const FormatEntry& format_entry(OutputFormat format) {
  for (const FormatEntry& entry : kTable) {
    if (entry.output == format) return entry;
  }
  return kUnknown;
}

std::unique_ptr<ClipWriter> make_writer(const WriteOptions& options) {
  return format_entry(resolve_output_format(options.output_path, options.output_format)).make_writer(options);
}

std::string clip_name_of(const std::string& display_name) {
  const auto slash = display_name.find_last_of('/');
  std::string base = slash == std::string::npos ? display_name : display_name.substr(slash + 1);
  const auto dot = base.find('.');
  if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
  return base == "<stdin>" ? "stdin" : base;
}

}  // namespace posec
