// The Jacobian CSV that `posec jacobian` writes: a header `frame,time,row,` then one column per
// Jacobian column (named as jacobian_columns names them); six rows per frame, `row` x, y, z (linear)
// then wx, wy, wz (angular).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "posec/formats/output_file.hpp"

namespace posec {

class JacobianCsvWriter {
 public:
  // Writes the header. precision: significant digits, 0 for the shortest text that reads back.
  JacobianCsvWriter(OutputFile& out, const std::vector<std::string>& columns, int precision);
  // One frame's 6 × columns Jacobian, row-major.
  void write_frame(std::size_t frame, double time, std::span<const double> jacobian);

 private:
  OutputFile& out_;
  std::size_t columns_;
  int precision_;
  std::string text_;
};

}  // namespace posec
