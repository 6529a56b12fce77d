// Shared JSON reading for posec's formats: parsing with line/column errors and duplicate-key
// detection, JSON pointers, and typed field access that records problems instead of stopping.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "posec/base/error.hpp"

namespace posec::json {

using Json = nlohmann::json;

// Parses a whole document. Syntax errors throw InputError at LINE:COL; duplicate keys throw at their
// JSON pointer (a later value silently replacing an earlier one would be a guess).
[[nodiscard]] Json parse_document(std::string_view text, const std::string& source);

// nlohmann's message without its "[json.exception…] parse error at line…:" prefix.
[[nodiscard]] std::string plain_message(const std::string& what);

// Where `token` first stands as a number in text[from, …): outside strings (`from` must be outside
// one), not inside a longer token; npos when nowhere.
[[nodiscard]] std::size_t find_number(std::string_view text, std::string_view token, std::size_t from = 0);

// pointer + "/" + key, escaped as RFC 6901 says.
[[nodiscard]] std::string child(const std::string& pointer, std::string_view key);
[[nodiscard]] std::string child(const std::string& pointer, std::size_t index);

[[nodiscard]] std::string type_name(const Json& value);

// Problems found while reading one document, each at a JSON pointer.
class Problems {
 public:
  explicit Problems(std::string source) : source_(std::move(source)) {}
  void add(const std::string& pointer, std::string message);
  [[nodiscard]] bool empty() const { return diagnostics_.empty(); }
  [[nodiscard]] std::size_t size() const { return diagnostics_.size(); }
  void throw_if_any() const;
  [[nodiscard]] const std::string& source() const { return source_; }

  // Problems at the pointers `aside` picks are kept apart, not thrown: faults in parts of a document
  // its reader does not use (aside_problems() lists them, to warn of).
  void set_aside(std::function<bool(const std::string& pointer)> aside) { aside_ = std::move(aside); }
  // A problem that is never set aside.
  void add_always(const std::string& pointer, std::string message);
  [[nodiscard]] const std::vector<Diagnostic>& aside_problems() const { return aside_problems_; }

  // Field access: each returns nothing (and records why) when the value is missing or mistyped.
  bool expect_object(const Json& value, const std::string& pointer);
  // Records every key of `object` that is not in `allowed`, with a suggestion.
  void check_keys(const Json& object, const std::string& pointer,
                  const std::vector<std::string>& allowed);
  std::optional<std::string> string_at(const Json& object, const std::string& pointer,
                                       std::string_view key, bool required);
  std::optional<double> number(const Json& value, const std::string& pointer);
  std::optional<double> number_at(const Json& object, const std::string& pointer,
                                  std::string_view key, bool required);
  // An array of exactly `count` finite numbers.
  std::optional<std::vector<double>> numbers(const Json& value, const std::string& pointer,
                                             std::size_t count);
  // "format" and "version" must be exactly these.
  void check_header(const Json& document, std::string_view format, int version);

 private:
  std::string source_;
  std::vector<Diagnostic> diagnostics_;
  std::function<bool(const std::string&)> aside_;
  std::vector<Diagnostic> aside_problems_;
};

}  // namespace posec::json
