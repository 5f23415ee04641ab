// SessionTimeline: one increasing time line for a device across reconnects.
#include "device_runner.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace imud::daemon
