// Shortest round-trip digits by exact integer arithmetic, for doubles in [2^-16, 2^53).
//
// A double v = m·2^e reads back from every decimal within half an ulp of it (the bounds too when m
// is even, since a tie rounds to the even significand). Scaled by 10^s so that v·10^s has 17 or 18
// digits, those bounds and v itself are exact in 128 bits for this range: no approximations, so
// nothing to correct afterwards. The shortest text is the coarsest power of ten with a multiple
// inside the bounds, and of those multiples the nearest to v: the output std::to_chars specifies.
// A nearest that is an exact tie is left to the library, which settles it.
#include "base/shortest_double.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

namespace posec {

namespace {

__extension__ typedef unsigned __int128 u128;  // GCC and clang have it; -Wpedantic asks to be told

constexpr u128 power_of_ten(int n) {
  u128 result = 1;
  for (int i = 0; i < n; ++i) result *= 10;
  return result;
}

// 10^s for every scale s the range takes: 1 to 21.
constexpr int kMaxScale = 21;
constexpr auto kPowers = [] {
  struct Table {
    u128 value[kMaxScale + 1];
  } table{};
  for (int s = 0; s <= kMaxScale; ++s) table.value[s] = power_of_ten(s);
  return table;
}();

constexpr auto kPowers64 = [] {
  struct Table {
    std::uint64_t value[20];
  } table{};
  std::uint64_t power = 1;
  for (auto& entry : table.value) {
    entry = power;
    power *= 10;
  }
  return table;
}();

// t / 10^f for t < 2^58 and 0 < f < 18 as a multiplication and a shift (Granlund and Montgomery's
// exact division by a constant), where a hardware division by a power chosen at run time is slow.
struct Reciprocal {
  std::uint64_t multiplier;
  int shift;  // past the product's 64 low bits
};
constexpr int kMaxDividend = 58;  // bits
constexpr auto kReciprocals = [] {
  struct Table {
    Reciprocal value[18];
  } table{};
  for (int f = 1; f < 18; ++f) {  // f = 0 is never asked for
    const auto divisor = static_cast<std::uint64_t>(power_of_ten(f));
    const int bits = 64 - std::countl_zero(divisor);
    // Then multiplier·divisor − 2^k < divisor ≤ 2^(k − 58), and the multiplier fits in 64 bits.
    const int k = std::max(kMaxDividend + bits, 64);
    table.value[f] = {static_cast<std::uint64_t>((u128{1} << k) / divisor + 1), k - 64};
  }
  return table;
}();

std::uint64_t divide_by_power_of_ten(std::uint64_t t, int f) {
  const Reciprocal& r = kReciprocals.value[f];
  return static_cast<std::uint64_t>((u128{t} * r.multiplier) >> 64) >> r.shift;
}

int digit_count(std::uint64_t t) {
  const int guess = ((64 - std::countl_zero(t)) * 1233) >> 12;  // floor(bits·log10 2)
  return guess + (t >= kPowers64.value[guess] ? 1 : 0);
}

// The 8 digits of x < 10^8 as ASCII, the first in the lowest byte, computed in a register: halves,
// then quarters, then digits, each step in every lane at once. Digits written to memory one pair at
// a time and then read back as wider words stalled the store-to-load forwarding of every number.
std::uint64_t ascii_8_digits(std::uint32_t x) {
  const std::uint64_t halves = (x / 10000) | (std::uint64_t{x % 10000} << 32);
  const std::uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007F0000007FULL;  // /100 per lane
  const std::uint64_t quarters = hundreds | ((halves - 100 * hundreds) << 16);
  const std::uint64_t tens = ((quarters * 103) >> 10) & 0x000F000F000F000FULL;  // /10 per lane
  const std::uint64_t digits = tens | ((quarters - 10 * tens) << 8);
  return digits + 0x3030303030303030ULL;
}

void store_8(char* at, std::uint64_t word) { std::memcpy(at, &word, 8); }

// v as exactly `length` digits (1 to 24, zeros in front), v < 10^18; returns the end. It may write
// up to 7 characters past the end.
char* put_digits(char* at, std::uint64_t v, int length) {
  static constexpr char kPairs[] =
      "0001020304050607080910111213141516171819202122232425262728293031323334353637383940414243444546474849"
      "5051525354555657585960616263646566676869707172737475767778798081828384858687888990919293949596979899";
  if (length <= 2) {  // most whole parts: one load
    std::memcpy(at, kPairs + 2 * v + static_cast<std::size_t>(2 - length), 2);
  } else if (length <= 8) {
    store_8(at, ascii_8_digits(static_cast<std::uint32_t>(v)) >> (8 * (8 - length)));
  } else if (length <= 16) {
    store_8(at, ascii_8_digits(static_cast<std::uint32_t>(v / 100000000)) >> (8 * (16 - length)));
    store_8(at + length - 8, ascii_8_digits(static_cast<std::uint32_t>(v % 100000000)));
  } else {
    store_8(at, ascii_8_digits(static_cast<std::uint32_t>(v / 10000000000000000ULL)) >> (8 * (24 - length)));
    store_8(at + length - 16, ascii_8_digits(static_cast<std::uint32_t>(v / 100000000 % 100000000)));
    store_8(at + length - 8, ascii_8_digits(static_cast<std::uint32_t>(v % 100000000)));
  }
  return at + length;
}

// Digits t (no trailing zeros) times 10^exponent as fixed notation, when that is no longer than
// scientific notation (std::to_chars's rule, fixed on a tie); else nullptr. Room for 31 characters
// at `at`.
char* put_fixed(char* at, std::uint64_t t, int exponent) {
  const int n = digit_count(t);
  const int fraction_digits = exponent < 0 ? -exponent : 0;
  const int point = n - fraction_digits;  // digits before the decimal point, when positive
  const int fixed = exponent >= 0 ? n + exponent : point > 0 ? n + 1 : 2 + fraction_digits;
  const int scientific = n + (n > 1 ? 1 : 0) + 4;  // "d.ddde-05": the range's exponents have 2 digits
  if (fixed > scientific) return nullptr;
  if (exponent >= 0) {  // an integer: zeros after the digits (at most 15 below 2^53)
    char* end = put_digits(at, t, n);
    store_8(end, 0x3030303030303030ULL);
    if (exponent > 8) store_8(end + 8, 0x3030303030303030ULL);
    return at + fixed;
  }
  // The fraction has up to 22 digits, its leading zeros among them; 10^18 and more exceed t.
  if (point <= 0) {
    at[0] = '0';
    at[1] = '.';
    return put_digits(at + 2, t, fraction_digits);
  }
  const std::uint64_t whole = divide_by_power_of_ten(t, fraction_digits);
  char* p = put_digits(at, whole, point);
  *p++ = '.';
  return put_digits(p, t - whole * kPowers64.value[fraction_digits], fraction_digits);
}

// The sign, then t·10^exponent.
char* put_signed(char* at, std::uint64_t bits, std::uint64_t t, int exponent) {
  *at = '-';
  return put_fixed(at + ((bits >> 63) != 0 ? 1 : 0), t, exponent);
}

// The shortest text where three or more digits go (a short decimal such as 16.2134): the bounds
// [bottom + 1, top] and value's digits `nearest` (then a nonzero fraction where `fraction`) in
// units of 10^exponent, coarsened a digit at a time.
char* put_coarse(char* at, std::uint64_t bits, std::uint64_t top, std::uint64_t bottom, std::uint64_t nearest,
                 bool fraction, int exponent) {
  unsigned last = 0;
  bool lower_nonzero = fraction;
  bool first = true;
  while (top / 10000 > bottom / 10000) {  // four digits at a time while four go
    const std::uint64_t kept = nearest / 10000;
    const auto gone = static_cast<unsigned>(nearest - kept * 10000);
    lower_nonzero = lower_nonzero || (!first && last != 0) || gone % 1000 != 0;
    last = gone / 1000;
    nearest = kept;
    top /= 10000;
    bottom /= 10000;
    exponent += 4;
    first = false;
  }
  for (; top / 10 > bottom / 10; first = false) {
    top /= 10;
    bottom /= 10;
    if (!first) lower_nonzero = lower_nonzero || last != 0;
    last = static_cast<unsigned>(nearest % 10);
    nearest /= 10;
    ++exponent;
  }
  if (last == 5 && !lower_nonzero) return nullptr;  // an exact tie, left to the library
  std::uint64_t t = nearest + (last > 5 || (last == 5 && lower_nonzero) ? 1 : 0);
  if (t <= bottom) t = bottom + 1;
  if (t > top) t = top;
  return put_signed(at, bits, t, exponent);
}

}  // namespace

char* put_shortest_double(char* at, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  const std::uint64_t fraction = bits & ((std::uint64_t{1} << 52) - 1);
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  const int e = biased - 1075;  // value = ±m·2^e
  // A power of two has a narrower gap below it than above: left to the library, as is all outside
  // [2^-16, 2^53), where the products below would not fit in 128 bits.
  if (fraction == 0 || e < -68 || e > 0) return nullptr;
  const std::uint64_t m = fraction | (std::uint64_t{1} << 52);
  const bool even = (m & 1) == 0;

  // value lies in [2^(e+52), 2^(e+53)), so in [10^p, 2·10^(p+1)); times 10^s it has 17 or 18 digits.
  const int p = ((e + 52) * 78913) >> 18;  // floor((e + 52)·log10 2) over this range
  const int s = 16 - p;
  const u128 scale = kPowers.value[s];
  // value·10^s exactly, m·10^s / 2^-e: its integer part, and whether, and by how much, a fraction
  // follows.
  const u128 exact = u128{m} * scale;
  const int exact_shift = -e;
  auto nearest = static_cast<std::uint64_t>(exact >> exact_shift);
  // The fraction's bits moved to the top of 128: compares with a half are compares with 2^127.
  const u128 rest = exact_shift == 0 ? 0 : exact << (128 - exact_shift);
  constexpr u128 kHalf = u128{1} << 127;
  // The bounds, (2m ± 1)·10^s / 2^(1-e); scaled to 10^-s units, the integers that read back to
  // value are [low_in, high_in].
  const int shift = exact_shift + 1;
  const u128 high = 2 * exact + scale;
  const u128 low = 2 * exact - scale;
  auto high_in = static_cast<std::uint64_t>(high >> shift);
  if ((high << (128 - shift)) == 0 && !even) --high_in;  // exactly on the bound
  auto low_in = static_cast<std::uint64_t>(low >> shift);
  if ((low << (128 - shift)) != 0 || !even) ++low_in;

  // Coarsen while the bounds still hold a multiple of the next power of ten. Most values lose none,
  // one or two digits, which are chosen among without a branch (the count is as good as random, and
  // a loop mispredicted on most numbers); more take the loop.
  const std::uint64_t bottom = low_in - 1;  // exclusive
  const std::uint64_t nearest_1 = nearest / 10;
  const std::uint64_t nearest_2 = nearest / 100;
  const auto digit_0 = static_cast<unsigned>(nearest - 10 * nearest_1);
  const auto digit_1 = static_cast<unsigned>(nearest_1 - 10 * nearest_2);
  const std::uint64_t top_1 = high_in / 10, bottom_1 = bottom / 10;
  const std::uint64_t top_2 = high_in / 100, bottom_2 = bottom / 100;
  const int dropped = (top_1 > bottom_1 ? 1 : 0) + (top_2 > bottom_2 ? 1 : 0);
  if (dropped == 2 && top_2 / 10 > bottom_2 / 10) {
    return put_coarse(at, bits, high_in, bottom, nearest, rest != 0, -s);
  }
  const std::uint64_t top = dropped == 0 ? high_in : dropped == 1 ? top_1 : top_2;
  const std::uint64_t floor = dropped == 0 ? bottom : dropped == 1 ? bottom_1 : bottom_2;
  const unsigned last = dropped == 1 ? digit_0 : digit_1;
  const bool lower_nonzero = rest != 0 || (dropped == 2 && digit_0 != 0);
  const bool tie = dropped == 0 ? rest == kHalf : last == 5 && !lower_nonzero;
  if (tie) return nullptr;  // left to the library
  const bool up = dropped == 0 ? rest > kHalf : last > 5 || (last == 5 && lower_nonzero);
  std::uint64_t t = (dropped == 0 ? nearest : dropped == 1 ? nearest_1 : nearest_2) + (up ? 1 : 0);
  // The nearest multiple may fall just outside the bounds; the nearest inside is then the bound's.
  if (t <= floor) t = floor + 1;
  if (t > top) t = top;
  return put_signed(at, bits, t, dropped - s);
}

}  // namespace posec
