// Pose files out: Φ per frame in the skeleton's units.
#include "formats/csv_text.hpp"
#include "formats/json_text.hpp"
#include "posec/base/number_format.hpp"
#include "posec/formats/pose_reader.hpp"

namespace posec {

void write_pose_csv(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision) {
  std::string text = "time";
  for (const Dof& dof : skeleton.dofs()) text += "," + quote_csv(dof.full_name);
  text += '\n';
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    append_number(text, clip.rate.time(f), precision);
    const std::span<const double> phi = clip.frame(f);
    for (std::size_t d = 0; d < phi.size(); ++d) {
      text += ',';
      append_number(text, phi[d], precision);
    }
    text += '\n';
    out.write(text);
    text.clear();
  }
}

void write_pose_json(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision) {
  // The rate in the form the clip has it, so that its digits come back.
  std::string text = "{\"format\": \"posec-pose\", \"version\": 1, ";
  text += clip.rate.given_per_second() ? "\"fps\": " : "\"frame_time\": ";
  append_number(text, clip.rate.given_per_second() ? clip.rate.fps() : clip.rate.seconds_per_frame(), 0);
  text += ", \"units\": {\"angle\": \"" + std::string(to_string(skeleton.angle_unit())) + "\"},\n \"dofs\": [";
  for (std::size_t d = 0; d < skeleton.dofs().size(); ++d) {
    if (d > 0) text += ", ";
    text += quote_json(skeleton.dofs()[d].full_name);
  }
  text += "],\n \"frames\": [\n";
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    text += "  [";
    const std::span<const double> phi = clip.frame(f);
    for (std::size_t d = 0; d < phi.size(); ++d) {
      if (d > 0) text += ", ";
      append_number(text, phi[d], precision);
    }
    text += f + 1 < clip.frame_count() ? "],\n" : "]\n";
    out.write(text);
    text.clear();
  }
  out.write(" ]}\n");
}

}  // namespace posec
