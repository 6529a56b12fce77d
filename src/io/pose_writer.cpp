// Pose files out: Φ per frame in the skeleton's units.
#include "io/csv_text.hpp"
#include "posec/number_format.hpp"
#include "posec/pose_reader.hpp"

namespace posec {

namespace {
std::vector<double> file_factors(const Skeleton& skeleton) {
  std::vector<double> factors;
  for (const Dof& dof : skeleton.dofs) factors.push_back(Skeleton::to_internal_factor(dof.kind, skeleton.angle_unit));
  return factors;
}

}  // namespace

void write_pose_csv(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision) {
  std::string text = "time";
  for (const Dof& dof : skeleton.dofs) text += "," + quote_csv(dof.full_name);
  text += '\n';
  const std::vector<double> factors = file_factors(skeleton);
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    append_number(text, static_cast<double>(f) / clip.fps, precision);
    const std::span<const double> phi = clip.frame(f);
    for (std::size_t d = 0; d < phi.size(); ++d) {
      text += ',';
      append_number(text, phi[d] / factors[d], precision);
    }
    text += '\n';
    out.write(text);
    text.clear();
  }
}

void write_pose_json(OutputFile& out, const Skeleton& skeleton, const Clip& clip, int precision) {
  std::string text = "{\"format\": \"posec-pose\", \"version\": 1, \"fps\": ";
  append_number(text, clip.fps, 0);
  text += ", \"units\": {\"angle\": \"" + std::string(to_string(skeleton.angle_unit)) + "\"},\n \"dofs\": [";
  for (std::size_t d = 0; d < skeleton.dofs.size(); ++d) {
    if (d > 0) text += ", ";
    text += '"';
    for (char c : skeleton.dofs[d].full_name) {
      if (c == '"' || c == '\\') text += '\\';
      if (static_cast<unsigned char>(c) < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
        text += buffer;
        continue;
      }
      text += c;
    }
    text += '"';
  }
  text += "],\n \"frames\": [\n";
  const std::vector<double> factors = file_factors(skeleton);
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    text += "  [";
    const std::span<const double> phi = clip.frame(f);
    for (std::size_t d = 0; d < phi.size(); ++d) {
      if (d > 0) text += ", ";
      append_number(text, phi[d] / factors[d], precision);
    }
    text += f + 1 < clip.frame_count() ? "],\n" : "]\n";
    out.write(text);
    text.clear();
  }
  out.write(" ]}\n");
}

}  // namespace posec
