// Numbers as text with std::to_chars: locale-independent and exact.
#include "posec/number_format.hpp"

#include <charconv>

namespace posec {

void append_number(std::string& out, double value, int precision) {
  if (value == 0.0) value = 0.0;  // folds -0 into 0
  char buffer[64];
  const auto result = precision > 0
                          ? std::to_chars(buffer, buffer + sizeof buffer, value,
                                          std::chars_format::general, precision)
                          : std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

std::string format_number(double value, int precision) {
  std::string text;
  append_number(text, value, precision);
  return text;
}

}  // namespace posec
