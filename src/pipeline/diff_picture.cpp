// The picture of a diff (diff.hpp, write_diff_picture): the report's worst frame and per-frame
// differences handed to the diff picture writer, the bytes written through OutputFile.
#include "posec/base/number_format.hpp"
#include "posec/formats/format_table.hpp"
#include "posec/formats/output_file.hpp"
#include "posec/pipeline/diff.hpp"

namespace posec {

namespace {

// What the picture says above the figure.
std::string caption_of(const DiffReport& report) {
  const OverlaidFrame& f = report.worst_frame;
  const std::string at = "frame " + std::to_string(f.frame) + " (" + format_number(f.time, 6) + " s)";
  if (report.same) return "same within the tolerances; the largest position difference at " + at;
  if (!report.worst.empty()) {
    const DiffEntry& e = report.worst.front();
    const std::string what = e.joint.empty() ? "the frame time" : e.joint + "'s " + e.quantity;
    return "different: worst at " + at + ", " + what + " off by " + format_number(e.difference, 4);
  }
  return "different (" + report.summary() + "); the largest position difference at " + at;
}

}  // namespace

OutputFormat diff_picture_format(const std::string& path, const std::string& format) {
  const OutputFormat kind = resolve_output_format(path, format);
  if (kind != OutputFormat::Png && kind != OutputFormat::Svg && kind != OutputFormat::Pdf) {
    throw InputError(in_file(path, "the diff's picture is a PNG, SVG or PDF: name the file .png, .svg or .pdf"));
  }
  return kind;
}

void write_diff_picture(const DiffReport& report, const std::string& path, const std::string& format,
                        const DiffPictureOptions& options) {
  const OutputFormat kind = diff_picture_format(path, format);
  DiffPicture picture;
  picture.worst = report.worst_frame;
  picture.frame_difference = report.frame_position_difference;
  picture.seconds_per_frame = report.seconds_per_frame;
  picture.tolerance = report.pos_tol;
  picture.unit = report.length_unit;
  picture.caption = caption_of(report);
  const std::string bytes = draw_diff_picture(picture, options, kind, path);
  OutputFile out(path);
  out.write(bytes);
  out.commit();
}

}  // namespace posec
