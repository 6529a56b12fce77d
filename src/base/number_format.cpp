// Numbers as text with std::to_chars: locale-independent and exact.
#include "posec/base/number_format.hpp"

#include <charconv>

#include "base/shortest_double.hpp"

namespace posec {

char* put_number(char* at, double value, int precision) {
  if (value == 0.0) value = 0.0;  // folds -0 into 0
  // The longest: "-1.2345678901234567e-308", 24 characters.
  if (precision <= 0) {
    if (char* end = put_shortest_double(at, value)) return end;
  }
  const auto result = precision > 0
                          ? std::to_chars(at, at + kNumberTextMax, value, std::chars_format::general, precision)
                          : std::to_chars(at, at + kNumberTextMax, value);
  return result.ptr;
}

void append_number(std::string& out, double value, int precision) {
  char buffer[kNumberTextMax];
  out.append(buffer, put_number(buffer, value, precision));
}

std::string format_number(double value, int precision) {
  std::string text;
  append_number(text, value, precision);
  return text;
}

}  // namespace posec
