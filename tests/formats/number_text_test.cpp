#include "imud/formats/number_text.hpp"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <random>

namespace imud::formats {
namespace {

TEST(NumberText, SecondsParseExactlyToNanoseconds) {
  EXPECT_EQ(parse_seconds_to_ns("12.003500000"), 12'003'500'000);
  EXPECT_EQ(parse_seconds_to_ns("0.0035"), 3'500'000);
  EXPECT_EQ(parse_seconds_to_ns("1403636579.758555392"), 1'403'636'579'758'555'392);
  EXPECT_EQ(parse_seconds_to_ns("-0.000000001"), -1);
  EXPECT_EQ(parse_seconds_to_ns("7"), 7'000'000'000);
  EXPECT_EQ(parse_seconds_to_ns("0.0000000015"), 2);  // rounded to nearest ns
  EXPECT_FALSE(parse_seconds_to_ns("1.2.3"));
  EXPECT_FALSE(parse_seconds_to_ns("abc"));
  EXPECT_FALSE(parse_seconds_to_ns(""));
}

TEST(NumberText, NanosecondsPrintAsSecondsAndBack) {
  for (std::int64_t ns : {std::int64_t{0}, std::int64_t{1}, std::int64_t{-1}, std::int64_t{3'500'000},
                          std::int64_t{1'403'636'579'758'555'392}, std::int64_t{-2'000'000'001}}) {
    std::string s;
    append_ns_as_seconds(s, ns);
    EXPECT_EQ(parse_seconds_to_ns(s), ns) << s;
  }
  std::string s;
  append_ns_as_seconds(s, 3'500'000);
  EXPECT_EQ(s, "0.003500000");
}

TEST(NumberText, DoublesRoundTripExactly) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int k = 0; k < 1000; ++k) {
    const double v = u(rng) * std::pow(10.0, k % 20 - 10);
    std::string s;
    append_double(s, v);
    EXPECT_EQ(parse_double(s), v) << s;
  }
}

TEST(NumberText, ParseDoubleAcceptsNanAndRejectsJunk) {
  EXPECT_TRUE(std::isnan(*parse_double("nan")));
  EXPECT_TRUE(std::isinf(*parse_double("-inf")));
  EXPECT_EQ(parse_double(" 1.5 "), 1.5);
  EXPECT_EQ(parse_double("+2"), 2.0);
  EXPECT_FALSE(parse_double("1.5x"));
  EXPECT_FALSE(parse_double(""));
  EXPECT_FALSE(parse_double("1,5"));
}

TEST(NumberText, NineDecimalsRoundToTheNearestBillionth) {
  const auto nine = [](double v) {
    std::string s;
    append_nine_decimals(s, v);
    return s;
  };
  EXPECT_EQ(nine(0.70710678118654757), "0.707106781");
  EXPECT_EQ(nine(-0.0000000004), "0.000000000");  // rounds to zero: no "-0"
  EXPECT_EQ(nine(-0.9999999996), "-1.000000000");
  EXPECT_EQ(nine(1.0), "1.000000000");
  EXPECT_EQ(nine(-0.25), "-0.250000000");
  EXPECT_EQ(nine(12.5), "12.5");  // outside a quaternion's range: exact shortest form
}

// The fast paths (eight digits at a time, Clinger's division) against the standard library's
// from_chars, on decimals of every length from 1 to 17 digits around the point.
TEST(NumberText, FastDecimalParsingMatchesFromChars) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 20000; ++k) {
    const int whole_digits = static_cast<int>(rng() % 5);
    const int fraction_digits = static_cast<int>(rng() % 17);
    std::string text = rng() % 2 ? "-" : "";
    for (int n = 0; n < whole_digits; ++n) text.push_back(static_cast<char>('0' + rng() % 10));
    if (whole_digits == 0) text.push_back('0');
    if (fraction_digits > 0) {
      text.push_back('.');
      for (int n = 0; n < fraction_digits; ++n) text.push_back(static_cast<char>('0' + rng() % 10));
    }
    double expected = 0.0;
    std::from_chars(text.data(), text.data() + text.size(), expected);
    EXPECT_EQ(parse_double(text), expected) << text;
  }
  // A non-digit inside an eight-byte group must stop the group, not be read as a digit.
  EXPECT_FALSE(parse_double("0.1234:678"));
  EXPECT_FALSE(parse_double("0.12345/78"));
  EXPECT_EQ(parse_double("12345678.5"), 12345678.5);
}

TEST(NumberText, FastIntegerParsingMatchesFromChars) {
  std::mt19937_64 rng(8);
  for (int k = 0; k < 20000; ++k) {
    std::string text;
    const int digits = 1 + static_cast<int>(rng() % 19);
    for (int n = 0; n < digits; ++n) text.push_back(static_cast<char>('0' + rng() % 10));
    std::int64_t expected = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), expected);
    if (ec == std::errc{})
      EXPECT_EQ(parse_int64(text), expected) << text;
    else
      EXPECT_FALSE(parse_int64(text)) << text;  // 19 digits above 2⁶³ − 1
  }
  EXPECT_EQ(parse_int64("-12345678901"), -12345678901);
  EXPECT_EQ(parse_int64("9223372036854775807"), std::numeric_limits<std::int64_t>::max());
  EXPECT_FALSE(parse_int64("9223372036854775808"));
  EXPECT_FALSE(parse_int64("12345678x"));
}

// Every printed value is within half a billionth of the double (plus the double's own rounding).
TEST(NumberText, NineDecimalsAreWithinHalfABillionth) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20000; ++k) {
    const double v = k % 2 ? u(rng) : u(rng) * 1e-6;
    std::string s;
    append_nine_decimals(s, v);
    ASSERT_EQ(s.size(), (s[0] == '-' ? 12u : 11u)) << s;
    const double back = *parse_double(s);
    EXPECT_LE(std::abs(back - v), 0.5e-9 + 1e-15) << s << " for " << v;
  }
}

TEST(NumberText, SplitCountsEmptyFields) {
  std::string_view f[4];
  EXPECT_EQ(split_fields("a,,b", ',', f, 4), 3u);
  EXPECT_EQ(f[1], "");
  EXPECT_EQ(split_fields("1,2,3,4,5", ',', f, 4), 5u);
  EXPECT_EQ(f[3], "4");
}

}  // namespace
}  // namespace imud::formats
