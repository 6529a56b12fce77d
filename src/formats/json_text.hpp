// JSON text shared by the JSON writers.
#pragma once

#include <cstdio>
#include <string>

namespace posec {

// A JSON string literal of `text`: quotes and backslashes escaped, control characters as \u00XX.
[[nodiscard]] inline std::string quote_json(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", c);
      out += escape;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace posec
