#include "imud/drivers/tick_unwrapper.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace imud::drivers {
namespace {

TEST(TickUnwrapper, SixteenBitCounterAcrossSeveralWraps) {
  TickUnwrapper u(16, {1'000'000, 1});  // 1 ms ticks
  EXPECT_EQ(u.unwrap_ns(65000), 65000LL * 1'000'000);
  std::int64_t expected_ticks = 65000;
  std::uint64_t raw = 65000;
  for (int i = 0; i < 1000; ++i) {  // steps of 700 ticks: 10 wraps
    raw = (raw + 700) & 0xFFFF;
    expected_ticks += 700;
    ASSERT_EQ(u.unwrap_ns(raw), expected_ticks * 1'000'000) << i;
  }
  EXPECT_EQ(u.wraps(), (65000 + 700 * 1000) / 65536);
}

TEST(TickUnwrapper, FractionalPeriodIsExact) {
  TickUnwrapper u(16, {16'000, 3});  // DualShock 4: 16/3 µs
  u.unwrap_ns(0);
  EXPECT_EQ(u.unwrap_ns(3), 16'000);
  EXPECT_EQ(u.unwrap_ns(3 * 1000), 16'000'000);
}

TEST(TickUnwrapper, SmallStepBackIsReportedNotTakenAsAWrap) {
  TickUnwrapper u(32, {1'000'000, 1});
  EXPECT_EQ(u.unwrap_ns(1000), 1'000'000'000);
  EXPECT_EQ(u.unwrap_ns(990), 990'000'000);
  EXPECT_EQ(u.wraps(), 0);
}

TEST(TickUnwrapper, ThirtyTwoBitMillisecondsWrap) {
  TickUnwrapper u(32, {1'000'000, 1});
  const std::int64_t a = u.unwrap_ns(0xFFFFFFFFULL);
  const std::int64_t b = u.unwrap_ns(1);
  EXPECT_EQ(b - a, 2'000'000);
}

TEST(TickUnwrapper, SixtyFourBitMicroseconds) {
  TickUnwrapper u(64, {1'000, 1});
  EXPECT_EQ(u.unwrap_ns(1'700'000'000'000'000ULL), 1'700'000'000'000'000'000LL);
  EXPECT_EQ(u.unwrap_ns(1'700'000'000'000'001ULL), 1'700'000'000'000'001'000LL);
}

// Found by fuzz/ximu3: a 64-bit counter starting past 2^63 and then stepping back overflowed int64.
TEST(TickUnwrapper, GarbageSixtyFourBitCounterSaturatesInsteadOfOverflowing) {
  constexpr std::int64_t max = std::numeric_limits<std::int64_t>::max();
  constexpr std::int64_t min = std::numeric_limits<std::int64_t>::min();
  TickUnwrapper back(64, {1, 1});
  EXPECT_EQ(back.unwrap_ns(0xFFFF'FFFF'FFE5'7000ULL), max);
  EXPECT_EQ(back.unwrap_ns(0x8000'0000'0001'A900ULL), max - (0xFFFF'FFFF'FFE5'7000ULL - 0x8000'0000'0001'A900ULL));
  TickUnwrapper down(64, {1, 1});
  down.unwrap_ns(0);
  EXPECT_EQ(down.unwrap_ns(0x8000'0000'0000'0001ULL), min + 1);  // almost 2^63 ticks back
  EXPECT_EQ(down.unwrap_ns(2), min);                               // and again
  TickUnwrapper up(64, {1'000, 1});  // µs: past 2^63 ns long before the counter wraps
  EXPECT_EQ(up.unwrap_ns(0x7FFF'FFFF'FFFF'FFFFULL), max);
  EXPECT_EQ(up.unwrap_ns(0xFFFF'FFFF'FFFF'FFFEULL), max);
}

TEST(TickUnwrapper, OnlyTheCounterBitsCount) {
  TickUnwrapper u(8, {1, 1});
  EXPECT_EQ(u.unwrap_ns(0x1FF), 255);
  EXPECT_EQ(u.unwrap_ns(0x201), 257);
}

TEST(TickUnwrapper, BadConfigurationThrows) {
  EXPECT_THROW(TickUnwrapper(0, {1, 1}), std::invalid_argument);
  EXPECT_THROW(TickUnwrapper(65, {1, 1}), std::invalid_argument);
  EXPECT_THROW(TickUnwrapper(16, {0, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace imud::drivers
