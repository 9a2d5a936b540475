#include <vdr/force/stamp_guard.hpp>

#include <gtest/gtest.h>

#include <vector>

#include "press.hpp"

namespace vdr::force {
namespace {

using test::press;

// Source stamps on the system clock: a run that starts at 1.7e9 s.
constexpr double kStart = 1.7e9;
constexpr double kStep = 0.01;

class StampGuardTest : public ::testing::Test {
 protected:
  CycleVerdict cycle(double time_s, double now_s) {
    return dut.update(time_s, now_s, {press(time_s, 1e-4)}, out);
  }
  ForceModel model{Parameters{}};
  StampGuard dut{model, StampGuardOptions{}};
  std::vector<ContactForceResult> out;
};

// One ContactSet stamped 10^6 s ahead used to make every later set stale for
// good (ContactForces stopped, the grasp froze attached).
TEST_F(StampGuardTest, ASetStampedFarInTheFutureIsRefusedAndLaterSetsAreComputed) {
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(cycle(kStart + i * kStep, kStart + i * kStep), CycleVerdict::kComputed);
  }
  EXPECT_EQ(cycle(kStart + 1e6, kStart + 5 * kStep), CycleVerdict::kFuture);
  EXPECT_TRUE(out.empty());
  for (int i = 6; i < 200; ++i) {
    const double t = kStart + i * kStep;
    ASSERT_EQ(cycle(t, t), CycleVerdict::kComputed) << "cycle " << i;
    ASSERT_EQ(out.size(), 1U);
    EXPECT_EQ(out[0].status, SampleStatus::kContinued);
  }
}

TEST_F(StampGuardTest, ClockSkewWithinTheToleranceIsAccepted) {
  EXPECT_EQ(cycle(kStart + 0.9, kStart), CycleVerdict::kComputed);
  EXPECT_EQ(cycle(kStart + 1.2, kStart), CycleVerdict::kFuture);
  StampGuard strict{model, StampGuardOptions{0.0, 10}};
  EXPECT_EQ(strict.update(kStart + 2.0, kStart + 1.0, {press(kStart + 2.0, 1e-4)}, out),
            CycleVerdict::kFuture);
}

// A stamp within the tolerance, or a source whose clock went back (a restarted
// glove, a replay started again), cannot latch the stale verdict either: after
// restart_after_stale stale sets the history restarts.
TEST_F(StampGuardTest, NoSingleSetLatchesTheStaleVerdict) {
  ASSERT_EQ(cycle(kStart, kStart), CycleVerdict::kComputed);
  ASSERT_EQ(cycle(kStart + 0.9, kStart + kStep), CycleVerdict::kComputed);  // 0.89 s ahead
  int stale = 0;
  int i = 2;
  for (; i < 100; ++i) {
    const double t = kStart + i * kStep;
    const CycleVerdict v = cycle(t, t);
    if (v == CycleVerdict::kStale) {
      ++stale;
      continue;
    }
    ASSERT_EQ(v, CycleVerdict::kRestarted);
    break;
  }
  EXPECT_EQ(stale, StampGuardOptions{}.restart_after_stale - 1);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].status, SampleStatus::kColdStart);
  const double t = kStart + (i + 1) * kStep;
  EXPECT_EQ(cycle(t, t), CycleVerdict::kComputed);
  EXPECT_EQ(out[0].status, SampleStatus::kContinued);
}

TEST_F(StampGuardTest, AnOccasionalDuplicateStaysStaleAndChangesNothing) {
  for (int i = 0; i < 50; ++i) {
    const double t = kStart + i * kStep;
    ASSERT_EQ(cycle(t, t), CycleVerdict::kComputed);
    ASSERT_EQ(cycle(t, t), CycleVerdict::kStale);  // each set delivered twice
  }
  EXPECT_EQ(out.size(), 0U);
  const double t = kStart + 50 * kStep;
  ASSERT_EQ(cycle(t, t), CycleVerdict::kComputed);
  EXPECT_EQ(out[0].samples, 51);
}

TEST(StampGuardDepth, ADepthBeyondTheMaximumIsRejectedNotMadeAForce) {
  ForceModel model{Parameters{}};
  StampGuard dut{model, StampGuardOptions{}};
  std::vector<ContactForceResult> out;
  // A depth of 1e30 m used to become 2.5e35 N.
  EXPECT_THROW(dut.update(kStart, kStart, {press(kStart, 1e30)}, out), DeformationError);
  try {
    dut.update(kStart, kStart, {press(kStart, 0.2)}, out);
    ADD_FAILURE() << "accepted a 0.2 m deformation";
  } catch (const DeformationError& e) {
    EXPECT_STREQ(
        e.what(),
        "contacts[0] (index_tip/box): deformation 0.2 m exceeds max_deformation_m (0.1 m)");
  }
  EXPECT_EQ(model.active_contacts(), 0U);
  ASSERT_EQ(dut.update(kStart, kStart, {press(kStart, 0.09)}, out), CycleVerdict::kComputed);
  EXPECT_NEAR(out[0].normal_force_n, 10000.0 * 0.09, 1e-9);
}

}  // namespace
}  // namespace vdr::force
