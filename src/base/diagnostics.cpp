// Formatting of diagnostics: the one place that decides how a location reads.
#include "posec/base/error.hpp"

namespace posec {

std::string Diagnostic::to_string() const {
  if (file.empty() && line == 0 && !has_pointer) return message;
  std::string text = file;
  if (line > 0) {
    text += ":" + std::to_string(line) + ":" + std::to_string(column);
  }
  text += ": ";
  if (has_pointer) text += (pointer.empty() ? std::string("(document)") : pointer) + ": ";
  return text + message;
}

Diagnostic at_position(std::string file, std::size_t line, std::size_t column,
                       std::string message) {
  Diagnostic d;
  d.file = std::move(file);
  d.line = line;
  d.column = column;
  d.message = std::move(message);
  return d;
}

Diagnostic at_pointer(std::string file, std::string pointer, std::string message) {
  Diagnostic d;
  d.file = std::move(file);
  d.pointer = std::move(pointer);
  d.has_pointer = true;
  d.message = std::move(message);
  return d;
}

Diagnostic in_options(std::string message) { return in_file("", std::move(message)); }

Diagnostic in_file(std::string file, std::string message) {
  Diagnostic d;
  d.file = std::move(file);
  d.message = std::move(message);
  return d;
}

namespace {
std::string join(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    if (!text.empty()) text += "\n";
    text += d.to_string();
  }
  return text;
}
}  // namespace

InputError::InputError(Diagnostic diagnostic)
    : InputError(std::vector<Diagnostic>{std::move(diagnostic)}) {}

InputError::InputError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace posec
