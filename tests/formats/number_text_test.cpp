#include "imud/formats/number_text.hpp"

#include <gtest/gtest.h>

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

TEST(NumberText, SplitCountsEmptyFields) {
  std::string_view f[4];
  EXPECT_EQ(split_fields("a,,b", ',', f, 4), 3u);
  EXPECT_EQ(f[1], "");
  EXPECT_EQ(split_fields("1,2,3,4,5", ',', f, 4), 5u);
  EXPECT_EQ(f[3], "4");
}

}  // namespace
}  // namespace imud::formats
