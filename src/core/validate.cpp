// `validate`: reads each file with the same readers as every other command, keeps all errors.
#include "posec/validate.hpp"

#include <optional>
#include <span>
#include <vector>

#include "io/json_pull.hpp"
#include "io/text_window.hpp"
#include "posec/bvh.hpp"
#include "posec/compile.hpp"
#include "posec/input.hpp"
#include "posec/pose_reader.hpp"
#include "posec/skeleton_json.hpp"

namespace posec {

namespace {
// A JSON file is a pose file when it says so; anything else is read as a skeleton, whose reader
// then names what is wrong. The top-level "format" is found token by token, without a DOM of
// the document (for a long pose file that DOM cost as much as the reading that follows); errors
// after it are left to the reader.
bool declares_pose(const std::string& text, const std::string& source) {
  TextWindow window(text);
  json::PullParser parser(window, source);
  if (parser.next() != json::Token::BeginObject) return false;
  for (json::Token token = parser.next(); token != json::Token::End; token = parser.next()) {
    if (token == json::Token::Key && parser.depth() == 1 && parser.text() == "format") {
      return parser.next() == json::Token::String && parser.text() == "posec-pose";
    }
  }
  return false;
}

// Checking a BVH needs every frame read, none kept.
class DiscardedFrames final : public BvhFrameSink {
 public:
  void begin(const BvhDocument&) override {}
  void frames(std::span<const double>, std::size_t) override {}
};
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
      // BVH and pose CSV are read as they are parsed, so a long clip is checked in little memory.
      InputStream stream(path);
      TextInput input{path, stream.display_name(), {}};
      (void)stream.read_more(input.text, kSniffBytes);
      const PoseFormat format = detect_pose_format(path, input.text);
      if (format == PoseFormat::Csv && detect_input_format(path, input.text) == InputFormat::Bvh) {
        DiscardedFrames discarded;
        (void)read_bvh(stream, std::move(input.text), options.bvh, options.warnings, &discarded);
        ++report.valid_files;
        continue;
      }
      if (format == PoseFormat::Csv && skeleton) {
        const auto poses = open_pose_stream(stream, std::move(input.text), *skeleton, PoseReadOptions{}, options.warnings);
        std::vector<double> frames;
        while (poses->next(frames) != 0) {
        }
        ++report.valid_files;
        continue;
      }
      stream.read_rest(input.text);
      if (format == PoseFormat::Json && !declares_pose(input.text, input.display_name)) {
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
