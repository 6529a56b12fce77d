// The motion-data number fast path against fast_float, which is the reference for every number the
// BVH reader reads: same bits for every plain decimal, and a refusal for every other shape.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <string>

#include <fast_float/fast_float.h>

#include "io/plain_decimal.hpp"

namespace {

double reference(const std::string& text) {
  double value = 0.0;
  const auto result = fast_float::from_chars(text.data(), text.data() + text.size(), value);
  EXPECT_EQ(result.ptr, text.data() + text.size()) << text;
  return value;
}

void expect_same_bits(const std::string& text, const std::string& after = " ") {
  const std::string buffer = text + after;
  double value = 0.0;
  const char* end = posec::parse_plain_decimal(buffer.data(), buffer.data() + buffer.size(), value);
  ASSERT_NE(end, nullptr) << text;
  EXPECT_EQ(end, buffer.data() + text.size()) << text;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(value), std::bit_cast<std::uint64_t>(reference(text))) << text;
}

void expect_refused(const std::string& text) {
  double value = 0.0;
  EXPECT_EQ(posec::parse_plain_decimal(text.data(), text.data() + text.size(), value), nullptr) << text;
}

TEST(PlainDecimal, AgreesWithFastFloatOnRandomDecimals) {
  std::mt19937_64 random(20261213);
  for (int i = 0; i < 200000; ++i) {
    const int whole = 1 + static_cast<int>(random() % 10);
    const int fraction = static_cast<int>(random() % 12);
    std::string text = random() % 2 ? "-" : "";
    for (int d = 0; d < whole; ++d) text += static_cast<char>('0' + random() % 10);
    if (fraction > 0) text += '.';
    for (int d = 0; d < fraction; ++d) text += static_cast<char>('0' + random() % 10);
    if (whole + fraction > 19) continue;
    double value = 0.0;
    const std::string buffer = text + "\n";
    const char* end = posec::parse_plain_decimal(buffer.data(), buffer.data() + buffer.size(), value);
    if (end == nullptr) continue;  // m above 2^53: fast_float's job
    EXPECT_EQ(std::bit_cast<std::uint64_t>(value), std::bit_cast<std::uint64_t>(reference(text))) << text;
  }
}

TEST(PlainDecimal, AgreesAtTheEdges) {
  for (const char* text : {"0", "-0", "0.0", "-0.000000", "9007199254740992", "900719925474099.2",
                           "0.1", "0.3", "12345678", "123456789", "1234567.8",
                           "-12.345678", "00000000000000001", "0.000000000000000001", "179.99999999"}) {
    expect_same_bits(text);
    expect_same_bits(text, "\t");
    expect_same_bits(text, "\r\n");
    expect_same_bits(text, "");  // the number runs to the end of the buffer
  }
  double value = 1.0;
  const std::string negative_zero = "-0.0 ";
  ASSERT_NE(posec::parse_plain_decimal(negative_zero.data(), negative_zero.data() + 5, value), nullptr);
  EXPECT_TRUE(std::signbit(value));
}

TEST(PlainDecimal, LeavesOtherShapesToTheGeneralParser) {
  for (const char* text : {"-", ".5", "5.", "+1", "1e5", "1E-3", "nan", "inf", "1.2.3", "12a",
                           "1,5", "0x10", "9007199254740993", "12345678901234567890",
                           "1.23456789012345678901", "1.0000000000000002", "0.0000000000000000001", "--1", "1\f", "1\v"}) {
    expect_refused(text);
  }
}

}  // namespace
