#include "log_budget.hpp"

#include <gtest/gtest.h>

namespace imud::daemon {
namespace {

using namespace std::chrono_literals;

TEST(LogBudget, AllowsSoManyPerWindowAndCountsTheRest) {
  LogBudget budget(3, 10s);
  const LogBudget::Clock::time_point t0{1000s};
  EXPECT_TRUE(budget.allow(t0));
  EXPECT_TRUE(budget.allow(t0 + 1s));
  EXPECT_TRUE(budget.allow(t0 + 2s));
  EXPECT_FALSE(budget.allow(t0 + 3s));
  EXPECT_FALSE(budget.allow(t0 + 9s));
  // A new window: lines again, and the first one can say how many were left out.
  EXPECT_TRUE(budget.allow(t0 + 10s));
  EXPECT_EQ(budget.take_suppressed(), 2u);
  EXPECT_EQ(budget.take_suppressed(), 0u);
}

}  // namespace
}  // namespace imud::daemon
