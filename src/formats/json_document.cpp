// JSON parsing with positions, pointers and collected problems.
#include "formats/json_document.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "base/suggest.hpp"

namespace posec::json {

namespace {

std::pair<std::size_t, std::size_t> line_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      line_start = i + 1;
    }
  }
  return {line, offset - line_start + 1};
}

// nlohmann reports the offset of a token's last byte; people look for where the token starts.
std::size_t token_start(std::string_view text, std::size_t last) {
  if (last >= text.size()) return text.size();
  if (text[last] == '"' && last > 0) {
    std::size_t i = last;
    while (i > 0) {
      --i;
      if (text[i] == '"') {
        std::size_t backslashes = 0;
        for (std::size_t k = i; k > 0 && text[k - 1] == '\\'; --k) ++backslashes;
        if (backslashes % 2 == 0) return i;
      }
    }
    return last;
  }
  auto in_word = [](char c) {
    return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '.' ||
           c == '+' || c == '-';
  };
  if (!in_word(text[last])) return last;
  std::size_t i = last;
  while (i > 0 && in_word(text[i - 1])) --i;
  return i;
}


// A SAX pass that only looks for duplicate keys, naming them by pointer. (nlohmann's callback
// parser would do it in the same pass, but its end_object scans the parent array each time,
// which is quadratic in the number of frames.)
class DuplicateKeyCheck final : public nlohmann::json_sax<Json> {
 public:
  explicit DuplicateKeyCheck(std::vector<std::string>& duplicates) : duplicates_(duplicates) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    frames_.push_back({true, {}, 0, {}});
    return true;
  }
  bool key(string_t& key) override {
    Frame& top = frames_.back();
    top.key = key;
    if (!top.keys.insert(key).second && duplicates_.size() < 100) duplicates_.push_back(here());
    return true;
  }
  bool end_object() override { return end(); }
  bool start_array(std::size_t) override {
    frames_.push_back({false, {}, 0, {}});
    return true;
  }
  bool end_array() override { return end(); }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::size_t index;
    std::string key;
  };
  bool value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  bool end() {
    frames_.pop_back();
    return value();
  }
  // Pointer of the value being read: built only when a duplicate needs it, so that deep nesting
  // costs memory in proportion to its depth, not its square.
  [[nodiscard]] std::string here() const {
    std::string pointer;
    for (const Frame& frame : frames_) {
      pointer = frame.object ? child(pointer, frame.key) : child(pointer, frame.index);
    }
    return pointer;
  }

  std::vector<Frame> frames_;
  std::vector<std::string>& duplicates_;
};

// How deep `value` nests, counted without recursion.
std::size_t nesting(const Json& value) {
  std::size_t deepest = 0;
  std::vector<std::pair<const Json*, std::size_t>> pending{{&value, 0}};
  while (!pending.empty()) {
    const auto [v, depth] = pending.back();
    pending.pop_back();
    deepest = std::max(deepest, depth);
    if (v->is_structured()) {
      for (const Json& element : *v) pending.emplace_back(&element, depth + 1);
    }
  }
  return deepest;
}

// A value quoted in a message: its JSON, unless it nests too deep for nlohmann's recursive dump.
std::string shown_value(const Json& value) {
  constexpr std::size_t kMaxDepth = 64;
  const std::size_t depth = nesting(value);
  if (depth <= kMaxDepth) return value.dump();
  return type_name(value) + " nested " + std::to_string(depth + 1) + " deep";
}

}  // namespace

std::size_t find_number(std::string_view text, std::string_view token, std::size_t from) {
  bool in_string = false;
  for (std::size_t i = from; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      continue;
    }
    if (text.compare(i, token.size(), token) == 0) {
      const bool starts = i == 0 || std::string_view(" \t\r\n,:[").find(text[i - 1]) != std::string_view::npos;
      const std::size_t end = i + token.size();
      const bool ends = end >= text.size() || std::string_view(" \t\r\n,]}").find(text[end]) != std::string_view::npos;
      if (starts && ends) return i;
    }
  }
  return std::string_view::npos;
}

std::string plain_message(const std::string& what) {
  const auto syntax = what.find("syntax error");
  if (syntax != std::string::npos) return what.substr(syntax);
  const auto bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

Json parse_document(std::string_view text, const std::string& source) {
  std::vector<std::string> duplicates;
  Json document;
  try {
    document = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    const auto [line, column] =
        line_column(text, e.byte == 0 ? 0 : token_start(text, e.byte - 1));
    throw InputError(at_position(source, line, column, plain_message(e.what())));
  } catch (const Json::exception& e) {
    // Number overflow (1e400) and the like: nlohmann names the token, so locate it.
    std::string message = plain_message(e.what());
    const auto quote = message.find('\'');
    if (quote != std::string::npos) {
      const auto end = message.find('\'', quote + 1);
      const std::string token = message.substr(quote + 1, end - quote - 1);
      const auto at = token.empty() ? std::string_view::npos : find_number(text, token);
      if (at != std::string_view::npos) {
        const auto [line, column] = line_column(text, at);
        throw InputError(at_position(source, line, column,
                                     "number " + token + " is out of range of a double"));
      }
    }
    throw InputError(in_file(source, message));
  }
  // The document is well formed, so this second pass only looks at keys.
  DuplicateKeyCheck check(duplicates);
  Json::sax_parse(text.begin(), text.end(), &check);
  if (!duplicates.empty()) {
    std::vector<Diagnostic> diagnostics;
    for (const std::string& pointer : duplicates) {
      diagnostics.push_back(at_pointer(source, pointer, "duplicate key"));
    }
    throw InputError(std::move(diagnostics));
  }
  return document;
}

std::string child(const std::string& pointer, std::string_view key) {
  std::string out = pointer + "/";
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string child(const std::string& pointer, std::size_t index) {
  return pointer + "/" + std::to_string(index);
}

std::string type_name(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::string: return "a string";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::binary: return "binary data";
    case Json::value_t::discarded: return "nothing";
    default: return "a number";
  }
}

namespace {
// A file wrong everywhere would otherwise print a line per value.
constexpr std::size_t kMaxProblems = 100;
}  // namespace

void Problems::add(const std::string& pointer, std::string message) {
  if (aside_ && aside_(pointer)) {
    if (aside_problems_.size() < kMaxProblems) aside_problems_.push_back(at_pointer(source_, pointer, std::move(message)));
    return;
  }
  add_always(pointer, std::move(message));
}

void Problems::add_always(const std::string& pointer, std::string message) {
  if (diagnostics_.size() < kMaxProblems) {
    diagnostics_.push_back(at_pointer(source_, pointer, std::move(message)));
  } else if (diagnostics_.size() == kMaxProblems) {
    diagnostics_.push_back(in_file(source_, "more problems follow; fix these first"));
  }
}

void Problems::throw_if_any() const {
  if (!diagnostics_.empty()) throw InputError(diagnostics_);
}

bool Problems::expect_object(const Json& value, const std::string& pointer) {
  if (value.is_object()) return true;
  add(pointer, "expected an object, got " + type_name(value));
  return false;
}

void Problems::check_keys(const Json& object, const std::string& pointer,
                          const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const std::string& name : allowed) known |= name == key;
    if (!known) {
      add(child(pointer, key), "unknown key \"" + key + "\"" + suggestion_suffix(key, allowed));
    }
  }
}

std::optional<std::string> Problems::string_at(const Json& object, const std::string& pointer,
                                               std::string_view key, bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) add(pointer, "missing required key \"" + std::string(key) + "\"");
    return std::nullopt;
  }
  if (!it->is_string()) {
    add(child(pointer, key), "expected a string, got " + type_name(*it));
    return std::nullopt;
  }
  return it->get<std::string>();
}

std::optional<double> Problems::number(const Json& value, const std::string& pointer) {
  if (!value.is_number()) {
    add(pointer, "expected a number, got " + type_name(value));
    return std::nullopt;
  }
  const double x = value.get<double>();
  if (!std::isfinite(x)) {
    add(pointer, "the number is not finite");
    return std::nullopt;
  }
  return x;
}

std::optional<double> Problems::number_at(const Json& object, const std::string& pointer,
                                          std::string_view key, bool required) {
  const auto it = object.find(key);
  if (it == object.end()) {
    if (required) add(pointer, "missing required key \"" + std::string(key) + "\"");
    return std::nullopt;
  }
  return number(*it, child(pointer, key));
}

std::optional<std::vector<double>> Problems::numbers(const Json& value, const std::string& pointer,
                                                     std::size_t count) {
  if (!value.is_array() || value.size() != count) {
    add(pointer, "expected an array of " + std::to_string(count) + " numbers, got " +
                     (value.is_array() ? "an array of " + std::to_string(value.size())
                                       : type_name(value)));
    return std::nullopt;
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) {
    const auto x = number(value[i], child(pointer, i));
    if (!x) return std::nullopt;
    out.push_back(*x);
  }
  return out;
}

void Problems::check_header(const Json& document, std::string_view format, int version) {
  const auto found = string_at(document, "", "format", true);
  if (found && *found != format) {
    add("/format", "expected \"format\": \"" + std::string(format) + "\", got \"" + *found + "\"");
  }
  const auto it = document.find("version");
  if (it == document.end()) {
    add("", "missing required key \"version\"");
  } else if (!it->is_number_integer() || it->get<long long>() != version) {
    add("/version", "unsupported version " + shown_value(*it) + "; this posec reads version " +
                        std::to_string(version));
  }
}

}  // namespace posec::json
