// Format detection and the shared ending of every pose reader.
#include "posec/pose_reader.hpp"

#include <cmath>

#include "io/pose_finish.hpp"
#include "posec/number_format.hpp"

namespace posec {

PoseFormat detect_pose_format(const std::string& path, std::string_view text) {
  auto ends_with = [&](std::string_view suffix) {
    return path.size() >= suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends_with(".json")) return PoseFormat::Json;
  if (ends_with(".csv")) return PoseFormat::Csv;
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
    return c == '{' ? PoseFormat::Json : PoseFormat::Csv;
  }
  return PoseFormat::Csv;
}

Clip read_pose(PoseFormat format, std::string_view text, const std::string& source,
               const Skeleton& skeleton, const PoseReadOptions& options,
               const Warnings& warnings) {
  return format == PoseFormat::Json ? read_pose_json(text, source, skeleton, options, warnings)
                                    : read_pose_csv(text, source, skeleton, options, warnings);
}

void finish_clip(const Skeleton& skeleton, Clip& clip, double angle_factor,
                 const std::function<Diagnostic(std::size_t, std::string)>& locate,
                 const std::string& source, const Warnings& warnings) {
  const std::size_t frames = clip.frame_count();
  const std::size_t n = clip.dof_count;
  for (std::size_t d = 0; d < n; ++d) {
    const Dof& dof = skeleton.dofs[d];
    if (dof.kind != DofKind::Angle || angle_factor == 1.0) continue;
    for (std::size_t f = 0; f < frames; ++f) clip.values[f * n + d] *= angle_factor;
  }
  bool warned = false;
  for (std::uint32_t q : skeleton.quaternion_dofs) {
    for (std::size_t f = 0; f < frames; ++f) {
      double* v = clip.values.data() + f * n + q;
      const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      if (!(norm > 0.0) || !std::isfinite(norm)) {
        const std::string name = skeleton.dofs[q].full_name;
        throw InputError(locate(f, "the quaternion " + name.substr(0, name.size() - 1) +
                                       "[xyzw] is zero in frame " + std::to_string(f)));
      }
      if (std::abs(norm - 1.0) > 1e-3 && !warned) {
        warned = true;
        warnings(source + ": quaternion " + skeleton.dofs[q].full_name.substr(
                                                0, skeleton.dofs[q].full_name.size() - 1) +
                 "[xyzw] has length " + format_number(norm, 6) + " in frame " + std::to_string(f) +
                 "; non-unit quaternions are normalised (this warning is given once per file)");
      }
      for (int i = 0; i < 4; ++i) v[i] /= norm;
    }
  }
  for (std::size_t d = 0; d < n; ++d) {
    const Dof& dof = skeleton.dofs[d];
    if (dof.kind != DofKind::Scale || skeleton.joints[dof.joint].spec.type != JointType::Volume) {
      continue;
    }
    for (std::size_t f = 0; f < frames; ++f) {
      if (!(clip.values[f * n + d] > 0.0)) {
        throw InputError(locate(f, dof.full_name + " = " + format_number(clip.values[f * n + d]) +
                                       " in frame " + std::to_string(f) +
                                       ": a volume joint's scale must be > 0"));
      }
    }
  }
}

}  // namespace posec

namespace posec {
void check_pose_structure(PoseFormat format, std::string_view text, const std::string& source) {
  if (format == PoseFormat::Json) {
    check_pose_json_structure(text, source);
  } else {
    check_pose_csv_structure(text, source);
  }
}
}  // namespace posec
