// SessionTimeline: one increasing time line for a device across reconnects.
#include "device_runner.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace imud::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(SessionTimeline, FirstSessionIsPassedThrough) {
  SessionTimeline t;
  t.new_session();
  EXPECT_EQ(t.map(0, 5'000 * kMs), 0);
  EXPECT_EQ(t.map(10 * kMs, 5'010 * kMs), 10 * kMs);
  EXPECT_EQ(t.map(20 * kMs, 5'020 * kMs), 20 * kMs);
}

TEST(SessionTimeline, DeviceThatCountsFromZeroAgainContinuesAfterTheAbsence) {
  SessionTimeline t;
  t.new_session();
  t.map(0, 1'000 * kMs);
  EXPECT_EQ(t.map(2'000 * kMs, 3'000 * kMs), 2'000 * kMs);  // last: 2 s device time, at 3 s steady
  // Unplugged for 1.5 s of steady time; back, counting from 0 (a power cycle).
  t.new_session();
  EXPECT_EQ(t.map(0, 4'500 * kMs), 3'500 * kMs);         // 2 s + 1.5 s
  EXPECT_EQ(t.map(10 * kMs, 4'510 * kMs), 3'510 * kMs);  // the same shift for the whole session
  // And again, the next session is placed after this one's last time.
  t.new_session();
  EXPECT_EQ(t.map(5 * kMs, 5'510 * kMs), 3'510 * kMs + 1'000 * kMs);
}

TEST(SessionTimeline, ClockThatWentOnCountingIsNotShifted) {
  SessionTimeline t;
  t.new_session();
  t.map(1'700'000'000'000 * kMs, 0);
  t.new_session();
  // Unix time (or host time) after a reconnect is already later: kept as it is.
  EXPECT_EQ(t.map(1'700'000'002'000 * kMs, 2'000 * kMs), 1'700'000'002'000 * kMs);
}

TEST(SessionTimeline, RestartWithNoSteadyTimeBetweenStillMovesForward) {
  SessionTimeline t;
  t.new_session();
  t.map(100, 7);
  t.new_session();
  EXPECT_EQ(t.map(100, 7), 101);  // the same instant: one nanosecond later, never equal or earlier
}

// Within a session (issue 16, item 5): a device clock that restarts while the link stays up.
TEST(SessionTimeline, ClockThatRestartsInTheSessionIsAnchoredAgain) {
  SessionTimeline t;
  t.new_session();
  // A flight controller an hour after boot, 5 ms a sample, received on the host at the same pace.
  const std::int64_t up = 3'600'000 * kMs;
  EXPECT_EQ(t.map(up, 0, 10'000 * kMs), up);
  EXPECT_EQ(t.map(up + 5 * kMs, 0, 10'005 * kMs), up + 5 * kMs);
  EXPECT_FALSE(t.clock_jump_ns().has_value());
  // It reboots: 3 s later it sends time from 1.2 s of its new uptime. The time line continues
  // after the last time by the 3 s that passed on the host, and keeps the new anchor.
  EXPECT_EQ(t.map(1'200 * kMs, 0, 13'005 * kMs), up + 3'005 * kMs);
  ASSERT_TRUE(t.clock_jump_ns().has_value());
  EXPECT_EQ(*t.clock_jump_ns(), 1'200 * kMs - (up + 5 * kMs));
  EXPECT_EQ(t.map(1'205 * kMs, 0, 13'010 * kMs), up + 3'010 * kMs);
  EXPECT_FALSE(t.clock_jump_ns().has_value());
}

TEST(SessionTimeline, OneFrameFarInTheFutureDoesNotStopTheStream) {
  SessionTimeline t;
  t.new_session();
  EXPECT_EQ(t.map(10'000 * kMs, 0, 1'000 * kMs), 10'000 * kMs);
  // A frame claims 11 days later, 5 ms after the last on the host: forward beyond the host time.
  EXPECT_EQ(t.map(1'000'000'000 * kMs, 0, 1'005 * kMs), 10'005 * kMs);
  ASSERT_TRUE(t.clock_jump_ns().has_value());
  EXPECT_GT(*t.clock_jump_ns(), 0);
  // The next frame is back to the real clock: a jump back, anchored again, still increasing.
  EXPECT_EQ(t.map(10'010 * kMs, 0, 1'010 * kMs), 10'010 * kMs);
  ASSERT_TRUE(t.clock_jump_ns().has_value());
  EXPECT_LT(*t.clock_jump_ns(), 0);
  EXPECT_EQ(t.map(10'015 * kMs, 0, 1'015 * kMs), 10'015 * kMs);
}

TEST(SessionTimeline, SmallStepsBackAndPausesAreNotRestarts) {
  SessionTimeline t;
  t.new_session();
  t.map(10'000 * kMs, 0, 1'000 * kMs);
  // 0.2 s back (a repeated or reordered frame): passed through for the tracker to drop.
  EXPECT_EQ(t.map(9'800 * kMs, 0, 1'005 * kMs), 9'800 * kMs);
  EXPECT_FALSE(t.clock_jump_ns().has_value());
  // A 30 s pause of the link: device and host time both moved on.
  EXPECT_EQ(t.map(40'000 * kMs, 0, 31'000 * kMs), 40'000 * kMs);
  EXPECT_FALSE(t.clock_jump_ns().has_value());
  // Without host receive times (a replayed file, possibly at full speed), a long step forward is
  // the file's own gap, not a restart; a long step back still is one, anchored by the last step.
  SessionTimeline replay;
  replay.new_session();
  replay.map(0, 0);
  replay.map(10 * kMs, 0);
  EXPECT_EQ(replay.map(60'000 * kMs, 0), 60'000 * kMs);
  EXPECT_FALSE(replay.clock_jump_ns().has_value());
  EXPECT_EQ(replay.map(60'010 * kMs, 0), 60'010 * kMs);
  EXPECT_EQ(replay.map(5 * kMs, 0), 60'020 * kMs);  // restarted: 10 ms (the last step) later
  EXPECT_TRUE(replay.clock_jump_ns().has_value());
}

TEST(SessionTimeline, ExtremeDeviceTimesSaturate) {
  SessionTimeline t;
  t.new_session();
  constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
  constexpr auto kMin = std::numeric_limits<std::int64_t>::min();
  EXPECT_EQ(t.map(kMin, 0, 1), kMin);
  EXPECT_EQ(t.map(kMax, 0, 2), kMin + 1);  // forward by "forever" beyond 1 ns of host time
  EXPECT_TRUE(t.clock_jump_ns().has_value());
  EXPECT_EQ(t.map(kMin, 0, 3), kMin + 2);
  EXPECT_TRUE(t.clock_jump_ns().has_value());
}

}  // namespace
}  // namespace imud::daemon
