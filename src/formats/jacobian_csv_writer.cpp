// Jacobian CSV out. Names with a comma or a quote are quoted as CSV quotes them (quote_csv).
#include "posec/formats/jacobian_csv.hpp"

#include "posec/base/number_format.hpp"
#include "formats/csv_text.hpp"

namespace posec {

JacobianCsvWriter::JacobianCsvWriter(OutputFile& out, const std::vector<std::string>& columns, int precision)
    : out_(out), columns_(columns.size()), precision_(precision) {
  text_ = "frame,time,row";
  for (const std::string& name : columns) {
    text_ += ',' + quote_csv(name);
  }
  text_ += '\n';
  out_.write(text_);
}

void JacobianCsvWriter::write_frame(std::size_t frame, double time, std::span<const double> jacobian) {
  static constexpr const char* kRows[6] = {"x", "y", "z", "wx", "wy", "wz"};
  text_.clear();
  for (std::size_t r = 0; r < 6; ++r) {
    text_ += std::to_string(frame);
    text_ += ',';
    append_number(text_, time, precision_);
    text_ += ',';
    text_ += kRows[r];
    for (std::size_t c = 0; c < columns_; ++c) {
      text_ += ',';
      append_number(text_, jacobian[r * columns_ + c], precision_);
    }
    text_ += '\n';
  }
  out_.write(text_);
}

}  // namespace posec
