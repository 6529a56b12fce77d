// Plain decimals ("-12.3456") read by one exact division, the readers' fast path: a decimal whose
// digits w fit 2^53, with f ≤ 18 digits after the point, is w / 10^f with both exact doubles, so
// one correctly rounded division gives the double nearest the decimal, the bits fast_float gives,
// at a fraction of the work.
#pragma once

#include <cstddef>
#include <cstdint>

namespace posec {

// Whether `digits` digits in all, forming w, take the exact path.
[[nodiscard]] inline bool is_exact_decimal(std::uint64_t w, std::size_t digits) {
  return digits <= 19 && w <= (std::uint64_t{1} << 53);
}

// ±w / 10^fraction, for is_exact_decimal's decimals (fraction ≤ 18).
[[nodiscard]] inline double exact_decimal(std::uint64_t w, std::size_t fraction, bool negative) {
  static constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8, 1e9,
                                       1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18};
  const double magnitude = static_cast<double>(w) / kPowers[fraction];
  return negative ? -magnitude : magnitude;
}

// A plain decimal at p (a sign, digits with at least one before and after any point, no exponent)
// that is_exact_decimal takes: its value into `value`, and its end; else null, for fast_float to
// read whatever is there.
inline const char* read_plain_decimal(const char* p, const char* end, double& value) {
  const bool negative = p != end && *p == '-';
  if (negative) ++p;
  const auto digit = [end](const char* at) {
    return at != end ? static_cast<unsigned>(static_cast<unsigned char>(*at)) - unsigned{'0'} : 10u;
  };
  std::uint64_t w = 0;
  const char* const digits = p;
  for (unsigned d = digit(p); d <= 9; d = digit(++p)) w = w * 10 + d;
  std::size_t count = static_cast<std::size_t>(p - digits);
  if (count == 0) return nullptr;
  std::size_t fraction = 0;
  if (p != end && *p == '.') {
    const char* const point = ++p;
    for (unsigned d = digit(p); d <= 9; d = digit(++p)) w = w * 10 + d;
    fraction = static_cast<std::size_t>(p - point);
    if (fraction == 0) return nullptr;
    count += fraction;
  }
  if (!is_exact_decimal(w, count)) return nullptr;
  if (p != end && (*p == 'e' || *p == 'E')) return nullptr;
  value = exact_decimal(w, fraction, negative);
  return p;
}

}  // namespace posec
