// Locale-independent number text for every writer: shortest round-trip, or N significant digits.
#pragma once

#include <cstddef>
#include <string>

namespace posec {

// Appends value to out. precision 0: the shortest text that reads back to the same double; else that
// many significant digits. -0 is written as 0.
void append_number(std::string& out, double value, int precision = 0);
// The same text written at `at`, which has room for kNumberTextMax characters; returns its end.
inline constexpr std::size_t kNumberTextMax = 32;
char* put_number(char* at, double value, int precision = 0);
[[nodiscard]] std::string format_number(double value, int precision = 0);

}  // namespace posec
