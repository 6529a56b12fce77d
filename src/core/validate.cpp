// `validate`: reads each file with the same readers as every other command, keeps all errors.
#include "posec/validate.hpp"

#include <optional>

#include "posec/compile.hpp"
#include "posec/input.hpp"
#include "posec/pose_reader.hpp"
#include "posec/skeleton_json.hpp"

namespace posec {

namespace {
// The "format" a JSON document declares, read without a full parse; empty when there is none.
std::string declared_format(const std::string& text) {
  const auto key = text.find("\"format\"");
  if (key == std::string::npos) return "";
  for (const char* format : {"posec-skeleton", "posec-pose"}) {
    const auto at = text.find(std::string("\"") + format + "\"", key);
    if (at != std::string::npos && at < key + 64) return format;
  }
  return "";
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
      if (format == PoseFormat::Json && declared_format(input.text) != "posec-pose") {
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
