// World-matrix CSV: the header, RFC 4180 quoting of joint names, numbers via append_number.
#include "posec/world_csv.hpp"

#include "io/csv_text.hpp"
#include "posec/number_format.hpp"

namespace posec {

WorldCsvWriter::WorldCsvWriter(OutputFile& out, const Skeleton& skeleton, double fps,
                               WorldCsvOptions options)
    : out_(out), skeleton_(skeleton), fps_(fps), options_(options) {
  for (const Joint& joint : skeleton.joints) quoted_names_.push_back(quote_csv(joint.name));
  out_.write(options_.layout == CsvLayout::Matrices
                 ? "frame,time,joint,m00,m01,m02,m03,m10,m11,m12,m13,m20,m21,m22,m23,m30,m31,m32,"
                   "m33\n"
                 : "frame,time,joint,x,y,z\n");
}

void WorldCsvWriter::write_frames(std::size_t first_frame, std::size_t frame_count,
                                  std::span<const Affine> world) {
  const std::size_t joints = skeleton_.joints.size();
  const int precision = options_.precision;
  std::string text;
  text.reserve(joints * (options_.layout == CsvLayout::Matrices ? 220 : 80));
  for (std::size_t f = 0; f < frame_count; ++f) {
    const std::size_t frame = first_frame + f;
    std::string prefix = std::to_string(frame) + ",";
    append_number(prefix, static_cast<double>(frame) / fps_, precision);
    prefix += ',';
    for (std::size_t j = 0; j < joints; ++j) {
      const Affine& w = world[f * joints + j];
      text += prefix;
      text += quoted_names_[j];
      if (options_.layout == CsvLayout::Matrices) {
        for (int i = 0; i < 12; ++i) {
          text += ',';
          append_number(text, w.m[i], precision);
        }
        text += ",0,0,0,1\n";
      } else {
        for (int row = 0; row < 3; ++row) {
          text += ',';
          append_number(text, w.m[row * 4 + 3], precision);
        }
        text += '\n';
      }
    }
    out_.write(text);
    text.clear();
  }
}

}  // namespace posec
