// The one reconnect policy: 0.1 s doubling to 5 s by default, back to the start after a success.

#include "imud/drivers/backoff.hpp"

#include <gtest/gtest.h>

namespace imud {
namespace {

using std::chrono::milliseconds;

TEST(Backoff, DoublesFromTheFirstWaitUpToTheBoundAndStartsAgainAfterASuccess) {
  Backoff b;
  // 100 · 2^k ms, capped at 5000: 100, 200, 400, 800, 1600, 3200, then 5000 for good.
  const long expected[] = {100, 200, 400, 800, 1600, 3200, 5000, 5000, 5000};
  for (const long ms : expected) EXPECT_EQ(b.next(), milliseconds(ms));
  b.reset();
  EXPECT_EQ(b.next(), milliseconds(100));
  EXPECT_EQ(b.next(), milliseconds(200));
}

TEST(Backoff, OtherBoundsAndAMaxBelowTheFirstWait) {
  Backoff b(milliseconds(300), milliseconds(1000));
  EXPECT_EQ(b.next(), milliseconds(300));
  EXPECT_EQ(b.next(), milliseconds(600));
  EXPECT_EQ(b.next(), milliseconds(1000));
  EXPECT_EQ(b.next(), milliseconds(1000));
  Backoff flat(milliseconds(50), milliseconds(10));  // a max below the first wait is the first wait
  EXPECT_EQ(flat.max(), milliseconds(50));
  EXPECT_EQ(flat.next(), milliseconds(50));
  EXPECT_EQ(flat.next(), milliseconds(50));
}

}  // namespace
}  // namespace imud
