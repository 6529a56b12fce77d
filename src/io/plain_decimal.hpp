// The common shape of a number in motion data, "-12.3456", parsed exactly and without fast_float's
// general machinery: the digits form an integer m < 2^53 and the value is m / 10^k with k ≤ 22, both
// exact doubles, so one IEEE division gives the correctly rounded result, the same bits that
// fast_float (or strtod) gives (Clinger's fast path). Up to seven digits before and after the point
// are converted eight bytes at a time, without a branch per digit.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

namespace posec {

namespace plain_decimal_detail {

inline constexpr std::uint64_t kOnes = 0x0101010101010101;
inline constexpr double kPowers[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
inline constexpr std::uint64_t kScale[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};

// The eight bytes at p, the first byte lowest.
inline std::uint64_t load8(const char* p) {
  std::uint64_t bytes;
  std::memcpy(&bytes, p, 8);
  if constexpr (std::endian::native == std::endian::big) bytes = __builtin_bswap64(bytes);
  return bytes;
}

// How many of the eight bytes, first byte first, are ASCII digits before the first that is not.
inline int leading_digits(std::uint64_t bytes) {
  // A byte is a digit when its high nibble is 3 both as it is and with 6 added; a carry out of a
  // byte can only spoil the bytes after the first non-digit, which are not counted.
  const std::uint64_t high = 0xF0 * kOnes;
  const std::uint64_t off = ((bytes & high) ^ (0x30 * kOnes)) | (((bytes + 6 * kOnes) & high) ^ (0x30 * kOnes));
  return off == 0 ? 8 : std::countr_zero(off) / 8;
}

// The value of the first n (0..7) bytes as decimal digits.
inline std::uint64_t digits_value(std::uint64_t bytes, int n) {
  // The digits moved to the top with zeros before them: "00012345" read as eight digits. A borrow
  // out of the bytes after them only reaches bytes that the shift drops.
  if (n == 0) return 0;
  std::uint64_t v = (bytes - 0x30 * kOnes) << (8 * (8 - n));
  v = v * 10 + (v >> 8);  // pairs of digits
  return (((v & 0x000000FF000000FF) * (100 + (1000000ULL << 32))) +
          (((v >> 16) & 0x000000FF000000FF) * (1 + (10000ULL << 32)))) >> 32;
}

// The bytes that may follow a number: space, tab, CR and LF.
inline constexpr std::uint64_t kEndMask = (1ULL << ' ') | (1ULL << '\t') | (1ULL << '\n') | (1ULL << '\r');

inline bool ends_number(const char* p, const char* end) {
  const auto c = static_cast<unsigned char>(*(p == end ? " " : p));
  return c < 64 && ((kEndMask >> c) & 1) != 0;
}

// The same shape a digit at a time, for numbers near the end of the text or with long digit runs.
inline const char* parse_slowly(const char* p, const char* end, bool negative, double& value) {
  std::uint64_t m = 0;
  const char* const digits = p;
  while (p < end && static_cast<unsigned char>(*p - '0') < 10 && p - digits < 20) m = m * 10 + static_cast<unsigned>(*p++ - '0');
  const long whole = p - digits;
  long fraction = 0;
  if (whole > 0 && p < end && *p == '.') {
    const char* const first = ++p;
    while (p < end && static_cast<unsigned char>(*p - '0') < 10 && whole + (p - first) < 20) m = m * 10 + static_cast<unsigned>(*p++ - '0');
    fraction = p - first;
    if (fraction == 0) return nullptr;
  }
  // 19 digits cannot overflow 64 bits; up to 2^53 is exact as a double.
  if (whole == 0 || whole + fraction > 19 || fraction > 22 || m > (std::uint64_t{1} << 53) || !ends_number(p, end)) {
    return nullptr;
  }
  const double magnitude = static_cast<double>(m) / kPowers[fraction];
  value = negative ? -magnitude : magnitude;
  return p;
}

}  // namespace plain_decimal_detail

// Parses "[-]digits[.digits]" ending at `end` or at a space, tab or line break; p < end. Returns the
// end of the number, or nullptr when the text has any other shape or too many digits; the caller
// then parses it the general way.
inline const char* parse_plain_decimal(const char* p, const char* end, double& value) {
  using namespace plain_decimal_detail;
  const bool negative = *p == '-';
  p += negative ? 1 : 0;
  if (end - p < 16) return parse_slowly(p, end, negative, value);
  const std::uint64_t head = load8(p);
  const int whole = leading_digits(head);
  if (whole == 0) return nullptr;
  if (whole == 8) return parse_slowly(p, end, negative, value);
  std::uint64_t m = digits_value(head, whole);
  int fraction = 0;
  p += whole;
  if (*p == '.') {
    const std::uint64_t tail = load8(p + 1);  // within the sixteen bytes: whole ≤ 7
    fraction = leading_digits(tail);
    if (fraction == 0) return nullptr;
    if (fraction == 8) return parse_slowly(p - whole, end, negative, value);
    m = m * kScale[fraction] + digits_value(tail, fraction);
    p += 1 + fraction;
  }
  if (!ends_number(p, end)) return nullptr;
  // At most 14 digits: m < 2^53, so m and 10^fraction are exact doubles. The sign goes on as a bit:
  // signs in motion data are random, and a branch on them would mispredict.
  const double magnitude = static_cast<double>(m) / kPowers[fraction];
  value = std::bit_cast<double>(std::bit_cast<std::uint64_t>(magnitude) |
                                (static_cast<std::uint64_t>(negative) << 63));
  return p;
}

}  // namespace posec
