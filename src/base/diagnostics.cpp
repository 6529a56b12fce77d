// Formatting of diagnostics: the one place that decides how a location reads.
#include "posec/base/error.hpp"

namespace posec {

namespace {
// Around an option's library name in a message: control characters no message text holds.
constexpr char kOptionStart = '\x1e';
constexpr char kOptionEnd = '\x1f';
}  // namespace

std::string option_ref(std::string_view library_name) {
  return std::string(1, kOptionStart) + std::string(library_name) + kOptionEnd;
}

std::string render_options(std::string_view text, const OptionNames& names) {
  std::string out;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t start = text.find(kOptionStart, at);
    const std::size_t end = start == std::string_view::npos ? start : text.find(kOptionEnd, start);
    if (end == std::string_view::npos) {
      out += text.substr(at);
      break;
    }
    out += text.substr(at, start - at);
    const std::string_view name = text.substr(start + 1, end - start - 1);
    out += names ? names(name) : std::string(name);
    at = end + 1;
  }
  return out;
}

std::string Diagnostic::to_string(const OptionNames& names) const {
  const std::string message = render_options(this->message, names);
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
