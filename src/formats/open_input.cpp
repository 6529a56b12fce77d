// Opening an input by what its bytes say, through the format table; the wrong kind of file is
// refused with what it is and what was expected.
#include "posec/formats/format_table.hpp"

namespace posec {

OpenedInput open_skeleton_input(InputStream& input, std::string head, const ReadOptions& options) {
  const FileKind kind = sniff_file(input.path(), head);
  const FormatEntry& entry = format_entry(kind);
  if (entry.open_skeleton != nullptr) return entry.open_skeleton(input, std::move(head), options);
  const std::string& name = input.display_name();
  if (kind == FileKind::WorldCsv) {
    throw InputError(in_file(name, "this is " + std::string(entry.what) +
                                       "; posec reads world CSVs only to compare them (posec diff), and a "
                                       "skeleton (posec JSON, BVH or glTF) was expected here"));
  }
  if (entry.open_poses != nullptr) {
    throw InputError(in_file(name, "this is " + std::string(entry.what) +
                                       "; a skeleton (posec JSON, BVH or glTF) comes first, then its pose "
                                       "files: posec compile SKELETON POSE…"));
  }
  if (entry.output && entry.check == nullptr) {
    throw InputError(in_file(name, "this is " + std::string(entry.what) +
                                       ", which posec writes but does not read; a skeleton (posec JSON, BVH or glTF) "
                                       "was expected here"));
  }
  throw InputError(in_file(name, head.empty() ? "the file is empty; a skeleton (posec JSON, BVH or glTF) was expected"
                                              : "not a skeleton posec reads (posec JSON, BVH or glTF)"));
}

std::unique_ptr<FrameSource> open_pose_input(InputStream& input, std::string head, const Skeleton& skeleton,
                                             const ReadOptions& options) {
  const FileKind kind = sniff_file(input.path(), head);
  const FormatEntry& entry = format_entry(kind);
  if (entry.open_poses == nullptr && !head.empty()) {
    std::string hint;
    if (entry.open_skeleton != nullptr && kind != FileKind::SkeletonJson) {
      hint = ": to convert several clips, give " + option_ref("out_dir") + " (one output each), or convert them one at a time";
    } else if (kind == FileKind::SkeletonJson) {
      hint = ": the skeleton comes first, then its pose files";
    }
    throw InputError(in_file(input.display_name(), "this is " + std::string(entry.what) +
                                                       "; a pose file (JSON or CSV) was expected here" + hint));
  }
  return open_pose_file(input, std::move(head), skeleton, options);
}

}  // namespace posec
