// CSV text shared by the CSV writers.
#pragma once

#include <string>

namespace posec {

// The field as RFC 4180 wants it: quoted (with doubled quotes) when it holds a comma, a quote, CR
// or LF; as is otherwise.
[[nodiscard]] inline std::string quote_csv(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace posec
