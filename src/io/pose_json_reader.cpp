// Reads posec-pose JSON (object rows or dense rows with named columns) into a clip.
#include <memory>

#include "core/suggest.hpp"
#include "io/json_document.hpp"
#include "io/pose_finish.hpp"
#include "posec/number_format.hpp"
#include "posec/pose_reader.hpp"

namespace posec {

namespace {

using json::child;
using json::Json;
using json::Problems;

// Stop listing after this many problems: a wrong file would otherwise print one line per value.
constexpr std::size_t kMaxProblems = 50;

std::vector<std::string> all_dof_names(const Skeleton& skeleton) {
  std::vector<std::string> names;
  for (const Dof& dof : skeleton.dofs) names.push_back(dof.full_name);
  return names;
}

struct Header {
  double fps = 30.0;
  AngleUnit angle_unit = AngleUnit::Degree;
};

Header read_header(Problems& p, const Json& document, const Skeleton* skeleton,
                   const PoseReadOptions& options) {
  Header header;
  header.fps = options.default_fps;
  if (skeleton != nullptr) header.angle_unit = skeleton->angle_unit;
  p.check_keys(document, "", {"format", "version", "fps", "units", "dofs", "frames"});
  p.check_header(document, "posec-pose", 1);
  if (auto fps = p.number_at(document, "", "fps", false)) {
    if (!(*fps > 0.0)) {
      p.add("/fps", "fps must be greater than 0");
    } else if (*fps < 1e-6 || *fps > 1e6) {
      p.add("/fps", "fps " + format_number(*fps) + " is outside 1e-6 to 1e6");
    } else {
      header.fps = *fps;
    }
  }
  if (const auto it = document.find("units"); it != document.end() && p.expect_object(*it, "/units")) {
    p.check_keys(*it, "/units", {"length", "angle"});
    if (auto angle = p.string_at(*it, "/units", "angle", false)) {
      if (auto unit = parse_angle_unit(*angle)) {
        header.angle_unit = *unit;
      } else {
        p.add("/units/angle", "unknown angle unit \"" + *angle + "\": expected deg or rad");
      }
    }
    if (auto length = p.string_at(*it, "/units", "length", false)) {
      const auto unit = parse_length_unit(*length);
      if (!unit) {
        p.add("/units/length", "unknown length unit \"" + *length + "\": expected m, cm, mm, in or ft");
      } else if (skeleton != nullptr && *unit != skeleton->length_unit) {
        p.add("/units/length", "the pose file's lengths are in " + *length +
                                   " but the skeleton's are in " +
                                   std::string(to_string(skeleton->length_unit)));
      }
    }
  }
  if (options.fps_override) header.fps = *options.fps_override;
  return header;
}

// Reads the rows into clip.values (file units); without a skeleton, checks their shape only.
// Frames start from `rest`, the rest pose in the file's units.
void read_rows(Problems& p, const Json& document, const Skeleton* skeleton,
               const std::vector<double>& rest, Clip& clip) {
  const auto frames = document.find("frames");
  const auto dofs = document.find("dofs");
  if (frames == document.end()) {
    p.add("", "missing required key \"frames\"");
    return;
  }
  if (!frames->is_array() || frames->empty()) {
    p.add("/frames", "expected a non-empty array of frames");
    return;
  }
  const bool dense = (*frames)[0].is_array();
  const std::vector<std::string> names = skeleton ? all_dof_names(*skeleton) : std::vector<std::string>{};
  std::vector<std::int64_t> columns;  // dense: Φ index of each column
  if (dense) {
    if (dofs == document.end()) {
      p.add("", "dense frames (arrays) need \"dofs\" naming their columns");
      return;
    }
    if (!dofs->is_array()) {
      p.add("/dofs", "expected an array of DoF names, got " + json::type_name(*dofs));
      return;
    }
    std::vector<bool> used(skeleton ? skeleton->dofs.size() : 0, false);
    for (std::size_t i = 0; i < dofs->size(); ++i) {
      const Json& name = (*dofs)[i];
      const std::string at = child("/dofs", i);
      if (!name.is_string()) {
        p.add(at, "expected a DoF name, got " + json::type_name(name));
        columns.push_back(-1);
        continue;
      }
      const std::string text = name.get<std::string>();
      if (skeleton == nullptr) {
        columns.push_back(-1);
        continue;
      }
      const auto index = skeleton->find_dof(text);
      if (!index) {
        p.add(at, "unknown DoF \"" + text + "\"" + suggestion_suffix(text, names));
        columns.push_back(-1);
      } else if (used[*index]) {
        p.add(at, "DoF \"" + text + "\" is listed twice");
        columns.push_back(-1);
      } else {
        used[*index] = true;
        columns.push_back(static_cast<std::int64_t>(*index));
      }
    }
  } else if (dofs != document.end()) {
    p.add("/dofs", "\"dofs\" names the columns of dense (array) frames; these frames are objects");
  }

  clip.dof_count = rest.size();
  if (skeleton != nullptr) clip.values.reserve(frames->size() * rest.size());
  for (std::size_t f = 0; f < frames->size() && p.size() < kMaxProblems; ++f) {
    const Json& row = (*frames)[f];
    const std::string at = child("/frames", f);
    const std::span<double> frame = clip.append_frame(rest);
    if (dense) {
      if (!row.is_array()) {
        p.add(at, "expected an array like the first frame, got " + json::type_name(row));
        continue;
      }
      if (row.size() != columns.size()) {
        p.add(at, "expected " + std::to_string(columns.size()) + " values (one per name in "
                  "\"dofs\"), got " + std::to_string(row.size()));
        continue;
      }
      for (std::size_t c = 0; c < row.size(); ++c) {
        const auto x = p.number(row[c], child(at, c));
        if (x && columns[c] >= 0) frame[static_cast<std::size_t>(columns[c])] = *x;
      }
    } else {
      if (!row.is_object()) {
        p.add(at, "expected an object like the first frame, got " + json::type_name(row));
        continue;
      }
      for (const auto& [name, value] : row.items()) {
        const std::string value_at = child(at, name);
        const auto x = p.number(value, value_at);
        if (skeleton == nullptr) continue;
        const auto index = skeleton->find_dof(name);
        if (!index) {
          p.add(value_at, "unknown DoF \"" + name + "\"" + suggestion_suffix(name, names));
        } else if (x) {
          frame[*index] = *x;
        }
      }
    }
  }
}

Clip read(std::string_view text, const std::string& source, const Skeleton* skeleton,
          const PoseReadOptions& options, const Warnings& warnings) {
  const Json document = json::parse_document(text, source);
  Problems p(source);
  if (!p.expect_object(document, "")) p.throw_if_any();
  const Header header = read_header(p, document, skeleton, options);
  Clip clip;
  clip.fps = header.fps;
  clip.json_frames = true;
  const double angle_factor = radians_per(header.angle_unit);
  std::vector<double> rest;
  if (skeleton != nullptr) {
    rest = skeleton->rest_pose();
    for (std::size_t d = 0; d < rest.size(); ++d) {
      if (skeleton->dofs[d].kind == DofKind::Angle) rest[d] /= angle_factor;
    }
  }
  read_rows(p, document, skeleton, rest, clip);
  p.throw_if_any();
  if (skeleton == nullptr) return clip;
  FrameFinisher(*skeleton, angle_factor, source, warnings)
      .finish(clip.values, 0, [&](std::size_t frame, std::string message) {
        return at_pointer(source, child("/frames", frame), std::move(message));
      });
  return clip;
}

// Pose JSON is parsed whole, so the stream gives the clip in one piece.
class PoseJsonStream final : public PoseStream {
 public:
  PoseJsonStream(std::string text, std::string source, const Skeleton& skeleton, const PoseReadOptions& options,
                 const Warnings& warnings)
      : source_(std::move(source)), clip_(read(text, source_, &skeleton, options, warnings)), size_(text.size()) {}
  [[nodiscard]] const std::string& source() const override { return source_; }
  std::size_t next(std::vector<double>& values) override {
    if (taken_) return 0;
    taken_ = true;
    values = std::move(clip_.values);
    return clip_.frames;
  }
  [[nodiscard]] double fps() const override { return clip_.fps; }
  [[nodiscard]] Diagnostic locate(std::size_t frame, std::string message) const override {
    return at_pointer(source_, child("/frames", frame), std::move(message));
  }
  [[nodiscard]] std::uint64_t bytes_read() const override { return size_; }

 private:
  std::string source_;
  Clip clip_;
  std::uint64_t size_ = 0;
  bool taken_ = false;
};

}  // namespace

std::unique_ptr<PoseStream> open_pose_json_stream(std::string text, const std::string& source,
                                                  const Skeleton& skeleton, const PoseReadOptions& options,
                                                  const Warnings& warnings) {
  return std::make_unique<PoseJsonStream>(std::move(text), source, skeleton, options, warnings);
}

Clip read_pose_json(std::string_view text, const std::string& source, const Skeleton& skeleton,
                    const PoseReadOptions& options, const Warnings& warnings) {
  return read(text, source, &skeleton, options, warnings);
}

void check_pose_json_structure(std::string_view text, const std::string& source) {
  (void)read(text, source, nullptr, PoseReadOptions{}, Warnings{});
}

}  // namespace posec
