// Format detection and the shared ending of every pose reader.
#include "posec/formats/pose_reader.hpp"

#include <cmath>
#include <memory>

#include "formats/pose_finish.hpp"
#include "posec/base/number_format.hpp"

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

FrameFinisher::FrameFinisher(const Skeleton& skeleton, std::string source, Warnings warnings)
    : skeleton_(skeleton), source_(std::move(source)), warnings_(std::move(warnings)) {
  for (std::size_t d = 0; d < skeleton.dofs().size(); ++d) {
    const Dof& dof = skeleton.dofs()[d];
    if (dof.kind == DofKind::Scale && skeleton.spec(dof.joint).type == JointType::Volume) {
      volumes_.push_back(static_cast<std::uint32_t>(d));
    }
  }
}

void FrameFinisher::finish(std::span<double> values, std::size_t first_frame, const FrameLocator& locate) {
  const std::size_t n = skeleton_.dofs().size();
  const std::size_t frames = n == 0 ? 0 : values.size() / n;
  for (std::size_t i = 0; i < frames; ++i) {
    const std::size_t f = first_frame + i;
    double* const row = values.data() + i * n;
    for (std::uint32_t q : skeleton_.quaternion_dofs()) {
      double* v = row + q;
      const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
      const std::string& name = skeleton_.dofs()[q].full_name;
      const std::string_view joint_name(name.data(), name.size() - 1);  // "<joint>.q" of ".qx"
      if (!(norm > 0.0) || !std::isfinite(norm)) {
        throw InputError(locate(f, "the quaternion " + std::string(joint_name) + "[xyzw] is zero in frame " +
                                       std::to_string(f)));
      }
      if (std::abs(norm - 1.0) > 1e-3 && !warned_) {
        warned_ = true;
        warnings_(source_ + ": quaternion " + std::string(joint_name) + "[xyzw] has length " +
                  format_number(norm, 6) + " in frame " + std::to_string(f) +
                  "; non-unit quaternions are normalised (this warning is given once per file)");
      }
      for (int k = 0; k < 4; ++k) v[k] /= norm;
    }
    for (std::uint32_t d : volumes_) {
      if (!(row[d] > 0.0)) {
        throw InputError(locate(f, skeleton_.dofs()[d].full_name + " = " + format_number(row[d]) + " in frame " +
                                       std::to_string(f) + ": a volume joint's scale must be > 0"));
      }
    }
  }
}

Clip read_all(PoseStream& stream, std::size_t dof_count) {
  Clip clip;
  clip.dof_count = dof_count;
  FrameValues piece;
  while (const std::size_t count = stream.next(piece)) clip.append_piece(piece, count);
  clip.rate = stream.rate();
  return clip;
}

std::unique_ptr<PoseStream> open_pose_stream(InputStream& input, std::string head, const Skeleton& skeleton,
                                             const PoseReadOptions& options, const Warnings& warnings) {
  if (detect_pose_format(input.path(), head) == PoseFormat::Csv) {
    return open_pose_csv_stream(input, std::move(head), skeleton, options, warnings);
  }
  return open_pose_json_stream(input, std::move(head), skeleton, options, warnings);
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
