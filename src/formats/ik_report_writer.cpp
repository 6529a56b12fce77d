// The IK report as CSV or JSON (ik_report.hpp).
#include "posec/formats/ik_report.hpp"

#include "formats/csv_text.hpp"
#include "formats/json_text.hpp"
#include "posec/base/number_format.hpp"

namespace posec {

IkReportWriter::IkReportWriter(OutputFile& out, Form form) : out_(out), form_(form) {
  out_.write(form_ == Form::Json ? "{\"format\":\"posec-ik-report\",\"version\":1,\"frames\":["
                                 : "frame,joint,position_error,orientation_error,iterations,reached\n");
}

void IkReportWriter::write_frame(std::size_t frame, int iterations, std::span<const IkReportEntry> entries) {
  text_.clear();
  if (form_ == Form::Json) {
    text_ += first_ ? "\n" : ",\n";
    text_ += "{\"frame\":" + std::to_string(frame) + ",\"iterations\":" + std::to_string(iterations) + ",\"effectors\":[";
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const IkReportEntry& entry = entries[e];
      if (e > 0) text_ += ',';
      text_ += "{\"joint\":" + quote_json(*entry.joint);
      if (entry.position) text_ += ",\"position_error\":" + format_number(entry.result.position_error);
      if (entry.orientation) text_ += ",\"orientation_error\":" + format_number(entry.result.orientation_error);
      text_ += std::string(",\"reached\":") + (entry.result.reached ? "true" : "false") + "}";
    }
    text_ += "]}";
  } else {
    for (const IkReportEntry& entry : entries) {
      text_ += std::to_string(frame) + "," + quote_csv(*entry.joint) + "," +
               (entry.position ? format_number(entry.result.position_error) : "") + "," +
               (entry.orientation ? format_number(entry.result.orientation_error) : "") + "," + std::to_string(iterations) +
               "," + (entry.result.reached ? "1" : "0") + "\n";
    }
  }
  first_ = false;
  out_.write(text_);
}

void IkReportWriter::finish() {
  if (form_ == Form::Json) out_.write("]}\n");
}

}  // namespace posec
