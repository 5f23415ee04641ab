#include "imud/drivers/log_budget.hpp"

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

TEST(LogBudget, TheNextLineSaysHowManyWereLeftOut) {
  LogBudget budget(1, 1s);
  const LogBudget::Clock::time_point t0{1000s};
  EXPECT_TRUE(budget.allow(t0));
  EXPECT_EQ(budget.not_logged(), "");
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(budget.allow(t0 + 100ms * (i + 1)));
  EXPECT_TRUE(budget.allow(t0 + 1s));
  EXPECT_EQ(budget.not_logged(), " (5 similar lines not logged)");
  EXPECT_EQ(budget.not_logged(), "");
}

}  // namespace
}  // namespace imud::daemon
