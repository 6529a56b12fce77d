// `validate`: reads each file with the same readers as every other command (the file's kind told
// by the one sniffing rule), going on past every error the reader can recover from.
#include "posec/pipeline/validate.hpp"

#include <optional>
#include <span>
#include <vector>

#include "posec/formats/bvh.hpp"
#include "posec/pipeline/compile.hpp"
#include "posec/pipeline/diff.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/formats.hpp"
#include "posec/formats/gltf.hpp"
#include "posec/formats/input.hpp"
#include "posec/formats/pose_reader.hpp"
#include "posec/formats/skeleton_json.hpp"

namespace posec {

namespace {

// Reads one file as what its bytes say, with its format's check, adding what it found to
// `problems`.
void validate_file(const std::string& path, const ValidateOptions& options, const Skeleton* skeleton,
                   ProblemList& problems) {
  InputStream stream(path);
  std::string head;
  (void)stream.read_more(head, kSniffBytes);
  const FormatEntry& entry = format_entry(sniff_file(path, head));
  if (entry.check == nullptr) {
    stream.read_rest(head);
    throw InputError(in_file(stream.display_name(), head.empty() ? "the file is empty" : "not a file posec reads"));
  }
  CheckOptions check;
  check.skeleton = skeleton;
  check.read.bvh = options.bvh;
  check.read.gltf = options.gltf;
  check.read.warnings = options.warnings;
  check.read.threads = options.threads;
  check.problems = &problems;
  entry.check(stream, std::move(head), check);
}

}  // namespace

ValidateReport validate_files(const ValidateOptions& options) {
  ValidateReport report;
  std::optional<Skeleton> skeleton;
  if (!options.skeleton_path.empty()) {
    try {
      ReadOptions read;
      read.bvh = options.bvh;
      read.gltf = options.gltf;
      read.bvh.trust_frame_data = true;  // only the skeleton is wanted
      read.warnings = options.warnings;
      read.threads = 1;
      skeleton = load_skeleton(options.skeleton_path, read);
    } catch (const InputError& e) {
      report.diagnostics = e.diagnostics();
      return report;
    }
  }
  for (const std::string& path : options.files) {
    ProblemList problems(options.max_errors_per_file);
    try {
      validate_file(path, options, skeleton ? &*skeleton : nullptr, problems);
    } catch (const InputError& e) {
      for (const Diagnostic& d : e.diagnostics()) problems.add(d);
    }
    if (problems.empty()) {
      ++report.valid_files;
      continue;
    }
    report.diagnostics.insert(report.diagnostics.end(), problems.kept().begin(), problems.kept().end());
    if (problems.more() > 0) {
      const std::string name = path == "-" ? "<stdin>" : path;
      report.diagnostics.push_back(in_file(name, "and " + std::to_string(problems.more()) + " more error" +
                                                     (problems.more() == 1 ? "" : "s") + " (the first " +
                                                     std::to_string(problems.kept().size()) + " are listed)"));
    }
  }
  return report;
}

}  // namespace posec
