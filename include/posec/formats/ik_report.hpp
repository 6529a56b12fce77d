// The IK report (`posec ik --report`, docs/formats.md): per frame and effector the residuals, the
// iterations and whether the targets were reached, as CSV or JSON, streamed frame by frame.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "posec/formats/output_file.hpp"
#include "posec/model/ik.hpp"

namespace posec {

// One effector's line of a frame.
struct IkReportEntry {
  const std::string* joint = nullptr;
  bool position = false;     // it has a position target (its residual is written)
  bool orientation = false;  // an orientation target
  IkEffectorResult result;
};

class IkReportWriter {
 public:
  enum class Form { Csv, Json };
  IkReportWriter(OutputFile& out, Form form);
  void write_frame(std::size_t frame, int iterations, std::span<const IkReportEntry> entries);
  // Ends the document (the JSON's closing brackets); the caller commits the file.
  void finish();

 private:
  OutputFile& out_;
  Form form_;
  bool first_ = true;
  std::string text_;
};

}  // namespace posec
