// Errors posec reports about its inputs: where (file, line/column or JSON pointer) and what.
#pragma once

#include <functional>
#include <stdexcept>
#include <string_view>
#include <string>
#include <vector>

namespace posec {

// Messages speak of the library's options by their library names (the fields of ReadOptions,
// WriteOptions, …): option_ref("trust_frame_data") marks one in a message's text, and a front end
// shows it under its own name (the CLI as --trust-frame-data) by rendering the text with `names`.
using OptionNames = std::function<std::string(std::string_view library_name)>;
[[nodiscard]] std::string option_ref(std::string_view library_name);
// The text with every marked option shown by `names`, or by its library name when names is empty.
[[nodiscard]] std::string render_options(std::string_view text, const OptionNames& names = {});

// One problem in one input. A text position (line, column, 1-based) or a JSON pointer says where;
// neither is set for problems of a whole file (e.g. it cannot be opened).
struct Diagnostic {
  std::string file;
  std::size_t line = 0;
  std::size_t column = 0;
  std::string pointer;
  bool has_pointer = false;
  std::string message;

  // "FILE:LINE:COL: message", "FILE: /pointer: message", "FILE: message", or (no file) "message",
  // the options the message names (see option_ref) by `names`, else by their library names.
  [[nodiscard]] std::string to_string(const OptionNames& names = {}) const;
};

[[nodiscard]] Diagnostic at_position(std::string file, std::size_t line, std::size_t column,
                                     std::string message);
[[nodiscard]] Diagnostic at_pointer(std::string file, std::string pointer, std::string message);
[[nodiscard]] Diagnostic in_file(std::string file, std::string message);
// A problem with the options a run was given rather than with a file: just the message.
[[nodiscard]] Diagnostic in_options(std::string message);

// Thrown by readers and writers for bad input; carries every problem found (at least one).
class InputError : public std::runtime_error {
 public:
  explicit InputError(Diagnostic diagnostic);
  explicit InputError(std::vector<Diagnostic> diagnostics);
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

// The problems a reader finds when told to go on after each one it can recover from (as validate
// does): the first `cap` are kept, the rest only counted.
class ProblemList {
 public:
  explicit ProblemList(std::size_t cap = 50) : cap_(cap) {}
  void add(Diagnostic diagnostic) {
    if (kept_.size() < cap_) {
      kept_.push_back(std::move(diagnostic));
    } else {
      ++more_;
    }
  }
  [[nodiscard]] const std::vector<Diagnostic>& kept() const { return kept_; }
  [[nodiscard]] std::size_t more() const { return more_; }
  [[nodiscard]] bool empty() const { return kept_.empty(); }

 private:
  std::size_t cap_;
  std::vector<Diagnostic> kept_;
  std::size_t more_ = 0;
};

// Receives warnings (one line each, without the "posec: warning: " prefix).
using WarningSink = void (*)(void* context, const std::string& message);
struct Warnings {
  WarningSink sink = nullptr;
  void* context = nullptr;
  void operator()(const std::string& message) const {
    if (sink != nullptr) sink(context, message);
  }
};

}  // namespace posec
