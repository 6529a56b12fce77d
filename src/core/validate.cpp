// `validate`: reads each file with the same readers as every other command, keeps all errors.
#include "posec/validate.hpp"

#include <optional>

#include "io/json_document.hpp"
#include "posec/bvh.hpp"
#include "posec/compile.hpp"
#include "posec/input.hpp"
#include "posec/pose_reader.hpp"
#include "posec/skeleton_json.hpp"

namespace posec {

namespace {
// A JSON file is a pose file when it says so; anything else is read as a skeleton, whose reader
// then names what is wrong.
bool declares_pose(const std::string& text, const std::string& source) {
  const json::Json document = json::parse_document(text, source);
  const auto format = document.is_object() ? document.find("format") : document.end();
  return format != document.end() && format->is_string() && *format == "posec-pose";
}
}  // namespace

ValidateReport validate_files(const ValidateOptions& options) {
  ValidateReport report;
  std::optional<Skeleton> skeleton;
  if (!options.skeleton_path.empty()) {
    try {
      skeleton = load_skeleton(options.skeleton_path);
    } catch (const InputError& e) {
      report.diagnostics = e.diagnostics();
      return report;
    }
  }
  for (const std::string& path : options.files) {
    try {
      const TextInput input = read_input(path);
      const PoseFormat format = detect_pose_format(path, input.text);
      if (format == PoseFormat::Csv && detect_input_format(path, input.text) == InputFormat::Bvh) {
        (void)read_bvh(input.text, input.display_name, options.bvh, options.warnings);
      } else if (format == PoseFormat::Json && !declares_pose(input.text, input.display_name)) {
        (void)read_skeleton_json(input.text, input.display_name);
      } else if (skeleton) {
        (void)read_pose(format, input.text, input.display_name, *skeleton, PoseReadOptions{},
                        options.warnings);
      } else {
        check_pose_structure(format, input.text, input.display_name);
      }
      ++report.valid_files;
    } catch (const InputError& e) {
      report.diagnostics.insert(report.diagnostics.end(), e.diagnostics().begin(),
                                e.diagnostics().end());
    }
  }
  return report;
}

}  // namespace posec
