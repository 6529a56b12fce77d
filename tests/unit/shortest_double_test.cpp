// put_shortest_double against the standard library's std::to_chars, the text it must reproduce.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>

#include "base/shortest_double.hpp"

namespace posec {
namespace {

std::string library_text(double value) {
  char buffer[32];
  return {buffer, std::to_chars(buffer, buffer + sizeof buffer, value).ptr};
}

// Compares one value; counts whether the fast path took it.
void expect_same(double value, std::size_t& taken) {
  char buffer[32];
  char* end = put_shortest_double(buffer, value);
  if (end == nullptr) return;
  ++taken;
  ASSERT_EQ(std::string(buffer, end), library_text(value)) << std::hexfloat << value;
}

TEST(ShortestDouble, RandomBitsOverTheWholeRangeMatchToChars) {
  std::mt19937_64 random(20261225);
  std::uniform_int_distribution<int> exponent(1023 - 18, 1023 + 54);  // a little past both ends
  std::size_t taken = 0;
  constexpr int kCount = 2'000'000;
  for (int i = 0; i < kCount; ++i) {
    const std::uint64_t fraction = random() & ((std::uint64_t{1} << 52) - 1);
    const auto biased = static_cast<std::uint64_t>(exponent(random));
    const std::uint64_t sign = (random() & 1) << 63;
    expect_same(std::bit_cast<double>(sign | (biased << 52) | fraction), taken);
  }
  EXPECT_GT(taken, kCount * 8 / 10);  // the range is most of what was drawn
}

TEST(ShortestDouble, ShortDecimalsAndTheirNeighboursMatchToChars) {
  // Decimals of few digits, and the doubles one and two ulps either side: where the shortest text
  // is short, where the bounds are met exactly, and where a trailing zero must not be written.
  std::mt19937_64 random(7);
  std::size_t taken = 0;
  for (int i = 0; i < 300'000; ++i) {
    const int digits = 1 + static_cast<int>(random() % 9);
    const auto mantissa = static_cast<double>(random() % static_cast<std::uint64_t>(std::pow(10, digits)));
    const int power = static_cast<int>(random() % 26) - 10;
    const double base = mantissa * std::pow(10.0, power - digits);
    double value = base;
    for (int step = 0; step < 2; ++step) value = std::nextafter(value, 0.0);
    for (int step = 0; step < 5; ++step) {
      expect_same(value, taken);
      value = std::nextafter(value, std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_GT(taken, 1'000'000u);
}

TEST(ShortestDouble, EdgesOfTheRangeAndOfTheNotations) {
  std::size_t taken = 0;
  for (double value : {0.1, 0.3, 1.5, 2.5, 9.5, 10.0, 100.0, 123456.0, 1e15, 1e16, 9007199254740991.0,
                       4503599627370497.0, 0.0001, 0.001, 0.00015, 1.0e-5, 1.5e-5, 1.52587890625e-05,
                       0.30000000000000004, 16.2134, -25.4911, 4.243107904209908, 1234567.0, 12345678.0,
                       100000.0, 1000000.0, 10000000.0, 120000000.0, 3.0517578125e-05}) {
    for (double x : {value, std::nextafter(value, 0.0), std::nextafter(value, 1e300)}) {
      expect_same(x, taken);
      expect_same(-x, taken);
    }
  }
  EXPECT_GT(taken, 100u);
  char buffer[32];
  for (double value : {0.0, -0.0, 1.0, 0.5, 1e-300, std::numeric_limits<double>::infinity(),
                       std::numeric_limits<double>::quiet_NaN(), 9007199254740993.0, 1e-6}) {
    EXPECT_EQ(put_shortest_double(buffer, value), nullptr) << value;  // left to the library
  }
}

}  // namespace
}  // namespace posec
