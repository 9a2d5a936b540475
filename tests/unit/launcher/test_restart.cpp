// The arithmetic of restart policies: which exits restart, the doubling delay and the budget.
#include <gtest/gtest.h>

#include <vdr/launcher/restart.hpp>

namespace vdr::launcher {
namespace {

RestartPolicy policy(double backoff_s, double backoff_max_s, int count, double window_s) {
  RestartPolicy p;
  p.mode = RestartMode::kOnFailure;
  p.backoff_s = backoff_s;
  p.backoff_max_s = backoff_max_s;
  p.limit_count = count;
  p.limit_window_s = window_s;
  return p;
}

TEST(LauncherRestartPolicy, WhichExitsRestart) {
  EXPECT_FALSE(wants_restart(RestartMode::kNever, false));
  EXPECT_FALSE(wants_restart(RestartMode::kNever, true));
  EXPECT_TRUE(wants_restart(RestartMode::kOnFailure, false));
  EXPECT_FALSE(wants_restart(RestartMode::kOnFailure, true));
  EXPECT_TRUE(wants_restart(RestartMode::kAlways, false));
  EXPECT_TRUE(wants_restart(RestartMode::kAlways, true));
}

TEST(LauncherRestartPolicy, ModeNamesRoundTrip) {
  for (const RestartMode mode :
       {RestartMode::kNever, RestartMode::kOnFailure, RestartMode::kAlways})
    EXPECT_EQ(restart_mode_from_string(to_string(mode)), mode);
  EXPECT_EQ(to_string(RestartMode::kOnFailure), "on-failure");
  EXPECT_FALSE(restart_mode_from_string("on_failure").has_value());
  EXPECT_FALSE(restart_mode_from_string("").has_value());
}

TEST(LauncherRestartBudget, DelayDoublesFromTheFirstUpToTheCap) {
  RestartBudget dut(policy(0.1, 0.5, 10, 60.0));
  double now = 0.0;
  const double expected[] = {0.1, 0.2, 0.4, 0.5, 0.5};
  for (const double delay : expected) {
    const std::optional<double> next = dut.next_delay(now, 0.01);
    ASSERT_TRUE(next.has_value());
    EXPECT_DOUBLE_EQ(*next, delay);
    now += *next;
    dut.record_restart(now);
    now += 0.01;  // the restarted run dies at once
  }
  EXPECT_EQ(dut.total(), 5);
}

TEST(LauncherRestartBudget, TheBudgetIsSpentAfterCountRestartsWithinTheWindow) {
  RestartBudget dut(policy(0.1, 5.0, 3, 10.0));
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(dut.next_delay(1.0 + i, 0.5).has_value()) << i;
    dut.record_restart(1.0 + i);
  }
  EXPECT_EQ(dut.in_window(3.5), 3);
  EXPECT_FALSE(dut.next_delay(3.5, 0.5).has_value());
  // Long runs do not refill the budget: only the window does.
  EXPECT_FALSE(dut.next_delay(3.5, 100.0).has_value());
  EXPECT_EQ(dut.total(), 3);
}

TEST(LauncherRestartBudget, RestartsOutsideTheWindowNoLongerCount) {
  RestartBudget dut(policy(0.1, 5.0, 2, 10.0));
  dut.record_restart(1.0);
  dut.record_restart(2.0);
  EXPECT_FALSE(dut.next_delay(10.5, 0.5).has_value());
  // At 11 the restart at 1 is a whole window old: one remains, so one more restart is allowed.
  EXPECT_EQ(dut.in_window(11.0), 1);
  const std::optional<double> later = dut.next_delay(11.0, 0.5);
  ASSERT_TRUE(later.has_value());
  EXPECT_DOUBLE_EQ(*later, 0.4) << "two quick deaths before: doubled twice";
  EXPECT_EQ(dut.in_window(100.0), 0);
  EXPECT_EQ(dut.total(), 2);
}

TEST(LauncherRestartBudget, ARunThatLivedAtLeastTheCapStartsTheDelayAgain) {
  RestartBudget dut(policy(0.1, 2.0, 10, 60.0));
  for (int i = 0; i < 3; ++i) dut.record_restart(i);
  EXPECT_DOUBLE_EQ(dut.next_delay(3.0, 1.9).value_or(-1.0), 0.8);
  EXPECT_DOUBLE_EQ(dut.next_delay(3.0, 2.0).value_or(-1.0), 0.1);
  dut.record_restart(3.1);
  EXPECT_DOUBLE_EQ(dut.next_delay(3.2, 0.1).value_or(-1.0), 0.2);
  EXPECT_EQ(dut.in_window(3.2), 4) << "the limit still counts every restart";
}

TEST(LauncherRestartBudget, HugeCountsStayAtTheCap) {
  RestartBudget dut(policy(1.0, 30.0, 100000, 1e9));
  for (int i = 0; i < 5000; ++i) dut.record_restart(i);
  const std::optional<double> next = dut.next_delay(5000.0, 0.0);
  ASSERT_TRUE(next.has_value());
  EXPECT_DOUBLE_EQ(*next, 30.0);
}

TEST(LauncherRestartBudget, ZeroFirstDelayRestartsAtOnce) {
  RestartBudget dut(policy(0.0, 0.0, 2, 60.0));
  EXPECT_DOUBLE_EQ(dut.next_delay(0.0, 0.0).value_or(-1.0), 0.0);
  dut.record_restart(0.0);
  EXPECT_DOUBLE_EQ(dut.next_delay(0.0, 0.0).value_or(-1.0), 0.0);
}

}  // namespace
}  // namespace vdr::launcher
