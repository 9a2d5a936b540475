#include <vdr/force/force_model.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "press.hpp"

namespace vdr::force {
namespace {

using test::press;

constexpr double kPi = 3.14159265358979323846;
// The paper's values (section 7.1), which are also the defaults.
constexpr double kT = 0.01;
constexpr double kM = 0.1;
constexpr double kB = 1000.0;
constexpr double kK = 10000.0;

class ForceModelTest : public ::testing::Test {
 protected:
  // One cycle at `time_s` holding the single contact `index_tip/box`.
  const ContactForceResult& step(double time_s, double depth_m) {
    EXPECT_TRUE(dut.update(time_s, {press(time_s, depth_m)}, out));
    EXPECT_EQ(out.size(), 1U);
    return out.at(0);
  }
  void empty_cycle(double time_s) {
    EXPECT_TRUE(dut.update(time_s, {}, out));
    EXPECT_TRUE(out.empty());
  }

  ForceModel dut{Parameters{}};
  std::vector<ContactForceResult> out;
};

// x_i = v (t_i - t_0) with the surface reached at the previous cycle t_0:
// xdot = v and xddot = 0 from the first sample on, f = b v + k x.
TEST_F(ForceModelTest, ConstantVelocityPressIsExact) {
  const double v_mps = 0.01;
  empty_cycle(0.0);
  for (int i = 1; i <= 8; ++i) {
    const double t_s = kT * i;
    const double x_m = v_mps * t_s;
    const ContactForceResult& r = step(t_s, x_m);
    EXPECT_EQ(r.samples, i);
    EXPECT_EQ(r.status, i == 1 ? SampleStatus::kEntry : SampleStatus::kContinued);
    EXPECT_NEAR(r.x_m, x_m, 1e-15);
    EXPECT_NEAR(r.xdot_mps, v_mps, 1e-12) << i;
    EXPECT_NEAR(r.xddot_mps2, 0.0, 1e-9) << i;
    // 1000 * 0.01 + 10000 * 1e-4 i = 10 + i N.
    EXPECT_NEAR(r.normal_force_n, 10.0 + i, 1e-9) << i;
    EXPECT_NEAR(r.theta_rad, 0.0, 1e-15);
    EXPECT_NEAR(r.total_force_n, r.normal_force_n, 1e-12);
    EXPECT_TRUE(r.cone_satisfied);
    EXPECT_DOUBLE_EQ(r.mu, 0.55);
  }
}

// Surface reached half a step before the first sample: the entry estimate
// x_1 / t is half the true speed (the lower bound); from sample 2 on the
// differences are exact.
TEST_F(ForceModelTest, ConstantVelocityPressEnteringMidStep) {
  const double v_mps = 0.01;
  empty_cycle(0.0);
  const ContactForceResult r1 = step(0.01, v_mps * 0.005);
  EXPECT_EQ(r1.status, SampleStatus::kEntry);
  EXPECT_NEAR(r1.xdot_mps, 0.005, 1e-12);
  EXPECT_NEAR(r1.normal_force_n, 5.0 + 0.5, 1e-9);
  const ContactForceResult r2 = step(0.02, v_mps * 0.015);
  EXPECT_NEAR(r2.xdot_mps, v_mps, 1e-12);
  EXPECT_EQ(r2.xddot_mps2, 0.0);  // sample 2: first difference only
  EXPECT_NEAR(r2.normal_force_n, 10.0 + 1.5, 1e-9);
  const ContactForceResult r3 = step(0.03, v_mps * 0.025);
  EXPECT_NEAR(r3.xddot_mps2, 0.0, 1e-9);
  EXPECT_NEAR(r3.normal_force_n, 10.0 + 2.5, 1e-9);
}

// x = (a/2) t^2 with a = 2 m/s^2 from t = 0: x_i = 1e-4 i^2 m.
TEST_F(ForceModelTest, ConstantAccelerationPressIsExact) {
  empty_cycle(0.0);
  const ContactForceResult r1 = step(0.01, 1e-4);
  EXPECT_NEAR(r1.xdot_mps, 0.01, 1e-12);  // x_1 / t
  EXPECT_EQ(r1.xddot_mps2, 0.0);
  EXPECT_NEAR(r1.normal_force_n, 10.0 + 1.0, 1e-9);
  const ContactForceResult r2 = step(0.02, 4e-4);
  EXPECT_NEAR(r2.xdot_mps, 0.03, 1e-12);  // x'(0.015)
  EXPECT_EQ(r2.xddot_mps2, 0.0);
  EXPECT_NEAR(r2.normal_force_n, 30.0 + 4.0, 1e-9);
  const ContactForceResult r3 = step(0.03, 9e-4);
  EXPECT_NEAR(r3.xdot_mps, 0.05, 1e-12);  // x'(0.025)
  EXPECT_NEAR(r3.xddot_mps2, 2.0, 1e-9);  // (9 - 8 + 1) 1e-4 / 1e-4
  EXPECT_NEAR(r3.normal_force_n, 0.2 + 50.0 + 9.0, 1e-9);
  EXPECT_EQ(r3.samples, 3);
  const ContactForceResult r4 = step(0.04, 16e-4);
  EXPECT_NEAR(r4.xdot_mps, 0.07, 1e-12);
  EXPECT_NEAR(r4.xddot_mps2, 2.0, 1e-9);
  EXPECT_NEAR(r4.normal_force_n, 0.2 + 70.0 + 16.0, 1e-9);
}

// Equal steps: exactly the paper's (5) and the right-hand side of (6).
TEST_F(ForceModelTest, EqualStepsGiveThePapersDifferences) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> depth(0.0, 0.002);
  empty_cycle(0.0);
  std::vector<double> x;
  for (int i = 1; i <= 50; ++i) {
    x.push_back(depth(rng));
    const ContactForceResult& r = step(kT * i, x.back());
    const std::size_t n = x.size();
    if (n >= 2) {
      EXPECT_NEAR(r.xdot_mps, (x[n - 1] - x[n - 2]) / kT, 1e-9);
    }
    if (n >= 3) {
      EXPECT_NEAR(r.xddot_mps2, (x[n - 1] - 2.0 * x[n - 2] + x[n - 3]) / (kT * kT), 1e-6);
      EXPECT_NEAR(r.normal_force_n, std::max(0.0, kM * r.xddot_mps2 + kB * r.xdot_mps + kK * r.x_m),
                  1e-9);
    }
  }
}

// x(t) = c0 + c1 (t - t0) + c2 (t - t0)^2 on uneven steps: xddot = 2 c2
// exactly, xdot = x' at the middle of the last step (eq. 5 is a backward
// difference).
TEST_F(ForceModelTest, NonUniformStepsMatchAQuadratic) {
  const double t0 = 0.1;
  const double c0 = 1e-3;
  const double c1 = 0.02;
  const double c2 = 3.0;
  const auto x = [&](double t) { return c0 + c1 * (t - t0) + c2 * (t - t0) * (t - t0); };
  const auto x_dot = [&](double t) { return c1 + 2.0 * c2 * (t - t0); };
  const std::vector<double> times{0.100, 0.110, 0.123, 0.130, 0.150, 0.158, 0.189};
  for (std::size_t i = 0; i < times.size(); ++i) {
    const ContactForceResult& r = step(times[i], x(times[i]));
    EXPECT_EQ(r.samples, static_cast<int>(i) + 1);
    if (i == 0) {
      // The first cycle ever: nothing is known about the approach.
      EXPECT_EQ(r.status, SampleStatus::kColdStart);
      EXPECT_EQ(r.xdot_mps, 0.0);
      EXPECT_NEAR(r.normal_force_n, kK * c0, 1e-12);
      continue;
    }
    EXPECT_NEAR(r.xdot_mps, x_dot(0.5 * (times[i] + times[i - 1])), 1e-12) << i;
    if (i >= 2) {
      EXPECT_NEAR(r.xddot_mps2, 2.0 * c2, 1e-8) << i;
      EXPECT_NEAR(r.normal_force_n, kM * 2.0 * c2 + kB * r.xdot_mps + kK * x(times[i]), 1e-8);
    } else {
      EXPECT_EQ(r.xddot_mps2, 0.0);
    }
  }
}

TEST_F(ForceModelTest, ForceNeverNegativeOnWithdrawal) {
  empty_cycle(0.0);
  step(0.01, 1e-3);
  step(0.02, 1e-3);
  step(0.03, 1e-3);
  // Retracting: xdot = -0.05, xddot = -5, m xddot + b xdot + k x = -0.5 - 50 + 5.
  const ContactForceResult& r = step(0.04, 0.5e-3);
  EXPECT_NEAR(r.xdot_mps, -0.05, 1e-12);
  EXPECT_NEAR(r.xddot_mps2, -5.0, 1e-9);
  EXPECT_EQ(r.normal_force_n, 0.0);
  EXPECT_EQ(r.total_force_n, 0.0);
  EXPECT_TRUE(r.force_object_n.isZero(0.0));

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> depth(0.0, 0.003);
  int clamped = 0;
  for (int i = 5; i < 300; ++i) {
    const ContactForceResult& q = step(kT * i, depth(rng));
    EXPECT_GE(q.normal_force_n, 0.0);
    EXPECT_GE(q.total_force_n, 0.0);
    if (q.normal_force_n == 0.0) ++clamped;
  }
  EXPECT_GT(clamped, 10);  // the clamp was exercised
}

TEST_F(ForceModelTest, EntryUsesTheNominalStep) {
  empty_cycle(0.0);
  // The previous cycle was 20 ms ago (a lost cycle): still an entry, and the
  // virtual x_0 = 0 lies one nominal step, not 20 ms, before the sample.
  const ContactForceResult& r = step(0.02, 2e-4);
  EXPECT_EQ(r.status, SampleStatus::kEntry);
  EXPECT_NEAR(r.xdot_mps, 2e-4 / kT, 1e-12);
  EXPECT_EQ(r.xddot_mps2, 0.0);
  EXPECT_EQ(r.samples, 1);
}

TEST_F(ForceModelTest, ColdStartWhenPreviousCycleIsOld) {
  empty_cycle(0.0);
  // 1 s without cycles: the contact's absence is not recent information.
  const ContactForceResult& r = step(1.0, 1e-3);
  EXPECT_EQ(r.status, SampleStatus::kColdStart);
  EXPECT_EQ(r.xdot_mps, 0.0);
  EXPECT_EQ(r.xddot_mps2, 0.0);
  EXPECT_NEAR(r.normal_force_n, kK * 1e-3, 1e-12);
}

TEST_F(ForceModelTest, ContactEndsWhenAbsentAndRestartsAsNew) {
  empty_cycle(0.0);
  step(0.01, 1e-4);
  step(0.02, 2e-4);
  EXPECT_EQ(step(0.03, 3e-4).samples, 3);
  EXPECT_EQ(dut.active_contacts(), 1U);
  empty_cycle(0.04);  // missing for one cycle: the contact ends
  EXPECT_EQ(dut.active_contacts(), 0U);
  const ContactForceResult& r = step(0.05, 5e-4);
  EXPECT_EQ(r.status, SampleStatus::kEntry);
  EXPECT_EQ(r.samples, 1);
  EXPECT_NEAR(r.xdot_mps, 5e-4 / kT, 1e-12);  // not (5e-4 - 3e-4) / 0.02
  EXPECT_EQ(r.xddot_mps2, 0.0);
}

TEST_F(ForceModelTest, OtherContactsContinueWhenOneEnds) {
  empty_cycle(0.0);
  ASSERT_TRUE(
      dut.update(0.01, {press(0.01, 1e-4, "index_tip"), press(0.01, 2e-4, "thumb_tip")}, out));
  ASSERT_TRUE(
      dut.update(0.02, {press(0.02, 3e-4, "thumb_tip"), press(0.02, 2e-4, "index_tip")}, out));
  ASSERT_EQ(out.size(), 2U);
  EXPECT_EQ(out[0].link, "thumb_tip");  // out follows the input order
  EXPECT_EQ(out[1].link, "index_tip");
  EXPECT_NEAR(out[0].xdot_mps, 0.01, 1e-12);
  EXPECT_NEAR(out[1].xdot_mps, 0.01, 1e-12);
  ASSERT_TRUE(dut.update(0.03, {press(0.03, 4e-4, "thumb_tip")}, out));
  EXPECT_EQ(dut.active_contacts(), 1U);
  ASSERT_EQ(out.size(), 1U);
  EXPECT_EQ(out[0].samples, 3);
  EXPECT_NEAR(out[0].xddot_mps2, 0.0, 1e-9);
}

TEST_F(ForceModelTest, DuplicateTimestampIsRejectedAndStateKept) {
  empty_cycle(0.0);
  step(0.01, 1e-4);
  const ContactForceResult before = step(0.02, 2e-4);
  // A newer cycle carrying a sample whose source time did not advance.
  ASSERT_TRUE(dut.update(0.03, {press(0.02, 9e-4)}, out));
  EXPECT_EQ(out[0].status, SampleStatus::kRejected);
  EXPECT_EQ(out[0].x_m, before.x_m);
  EXPECT_EQ(out[0].normal_force_n, before.normal_force_n);
  EXPECT_EQ(out[0].samples, 2);
  // Going back in time is rejected too.
  ASSERT_TRUE(dut.update(0.04, {press(0.015, 9e-4)}, out));
  EXPECT_EQ(out[0].status, SampleStatus::kRejected);
  // The next good sample differences against the kept one.
  const ContactForceResult& r = step(0.05, 5e-4);
  EXPECT_EQ(r.status, SampleStatus::kContinued);
  EXPECT_EQ(r.samples, 3);
  EXPECT_NEAR(r.xdot_mps, (5e-4 - 2e-4) / 0.03, 1e-12);
}

TEST_F(ForceModelTest, StaleCycleChangesNothing) {
  empty_cycle(0.0);
  step(0.01, 1e-4);
  step(0.02, 2e-4);
  // A duplicate or late cycle without the contact must not end it.
  EXPECT_FALSE(dut.update(0.02, {}, out));
  EXPECT_TRUE(out.empty());
  EXPECT_FALSE(dut.update(0.015, {}, out));
  EXPECT_EQ(dut.active_contacts(), 1U);
  const ContactForceResult& r = step(0.03, 3e-4);
  EXPECT_EQ(r.samples, 3);
  EXPECT_NEAR(r.xdot_mps, 0.01, 1e-12);
}

TEST_F(ForceModelTest, LongGapRestartsTheHistory) {
  empty_cycle(0.0);
  step(0.01, 1e-3);
  step(0.02, 1e-3);
  // 60 ms > max_step_s = 50 ms: no rate from the stale sample.
  const ContactForceResult& r = step(0.08, 1.2e-3);
  EXPECT_EQ(r.status, SampleStatus::kColdStart);
  EXPECT_EQ(r.samples, 1);
  EXPECT_EQ(r.xdot_mps, 0.0);
  EXPECT_NEAR(r.normal_force_n, kK * 1.2e-3, 1e-12);
  const ContactForceResult& next = step(0.09, 1.3e-3);
  EXPECT_EQ(next.samples, 2);
  EXPECT_NEAR(next.xdot_mps, 0.01, 1e-12);
  EXPECT_EQ(next.xddot_mps2, 0.0);
}

TEST(ForceModelGap, StepEqualToMaxStepContinues) {
  Parameters p;
  p.nominal_step_s = 0.015625;  // binary fractions: the step below is exact
  p.max_step_s = 0.0625;
  ForceModel dut{p};
  std::vector<ContactForceResult> out;
  ASSERT_TRUE(dut.update(0.25, {press(0.25, 1e-3)}, out));
  ASSERT_TRUE(dut.update(0.3125, {press(0.3125, 1e-3)}, out));
  EXPECT_EQ(out[0].status, SampleStatus::kContinued);
  ASSERT_TRUE(dut.update(0.375 + 0.0009765625, {press(0.375 + 0.0009765625, 1e-3)}, out));
  EXPECT_EQ(out[0].status, SampleStatus::kColdStart);
}

TEST(ForceModelFriction, PerContactMuAndTiltedTip) {
  Parameters p;
  p.mu_by_link["thumb_tip"] = 0.2;
  ForceModel dut{p};
  std::vector<ContactForceResult> out;
  ASSERT_TRUE(dut.update(0.0, {}, out));
  // Both tips tilted by 20 degrees about z: tan(20 deg) = 0.364, inside 0.55,
  // outside 0.2.
  const double tilt = 20.0 * kPi / 180.0;
  std::vector<ContactSample> contacts{press(0.01, 1e-3, "index_tip"),
                                      press(0.01, 1e-3, "thumb_tip")};
  for (auto& s : contacts) {
    s.T_object_link.linear() =
        Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitZ()) * s.T_object_link.linear();
  }
  ASSERT_TRUE(dut.update(0.01, contacts, out));
  ASSERT_EQ(out.size(), 2U);
  for (const auto& r : out) {
    EXPECT_NEAR(r.theta_rad, tilt, 1e-12);
    EXPECT_NEAR(r.total_force_n, r.normal_force_n / std::cos(tilt), 1e-9);
  }
  EXPECT_DOUBLE_EQ(out[0].mu, 0.55);
  EXPECT_TRUE(out[0].cone_satisfied);
  EXPECT_DOUBLE_EQ(out[1].mu, 0.2);
  EXPECT_FALSE(out[1].cone_satisfied);
}

TEST(ForceModelFriction, SidewaysPushIsCappedAndViolatesTheCone) {
  ForceModel dut{Parameters{}};
  std::vector<ContactForceResult> out;
  ContactSample s = press(0.0, 1e-3);
  s.T_object_link.linear().setIdentity();  // pushes along +z, across the +x normal
  ASSERT_TRUE(dut.update(0.0, {s}, out));
  const double cap = dut.parameters().max_friction_angle_rad;
  EXPECT_EQ(out[0].theta_rad, cap);
  EXPECT_FALSE(out[0].cone_satisfied);
  EXPECT_TRUE(std::isfinite(out[0].total_force_n));
  EXPECT_NEAR(out[0].total_force_n, kK * 1e-3 / std::cos(cap), 1e-9);
}

TEST(ForceModelInput, InvalidSamplesAreRefusedWithoutChangingState) {
  ForceModel dut{Parameters{}};
  std::vector<ContactForceResult> out;
  ASSERT_TRUE(dut.update(0.0, {}, out));
  ASSERT_TRUE(dut.update(0.01, {press(0.01, 1e-4)}, out));

  const auto expect_refused = [&](const std::vector<ContactSample>& contacts,
                                  const std::vector<std::string>& parts) {
    try {
      dut.update(0.02, contacts, out);
      ADD_FAILURE() << "accepted";
    } catch (const SampleError& error) {
      const std::string message = error.what();
      for (const auto& part : parts) {
        EXPECT_NE(message.find(part), std::string::npos) << message << " lacks " << part;
      }
    }
  };
  ContactSample nan_time = press(std::nan(""), 1e-4);
  expect_refused({nan_time}, {"contacts[0]", "index_tip/box", "time_s", "finite"});
  ContactSample short_normal = press(0.02, 1e-4);
  short_normal.normal_object *= 0.5;
  expect_refused({press(0.02, 1e-4, "thumb_tip"), short_normal},
                 {"contacts[1]", "index_tip/box", "normal_object", "unit", "0.5"});
  ContactSample zero_axis = press(0.02, 1e-4);
  zero_axis.pushing_axis_link.setZero();
  expect_refused({zero_axis}, {"pushing_axis_link", "unit"});
  ContactSample negative_depth = press(0.02, -1e-4);
  expect_refused({negative_depth}, {"exact_depth_m", "negative"});
  ContactSample nan_depth = press(0.02, std::nan(""));
  expect_refused({nan_depth}, {"exact_depth_m", "finite"});
  ContactSample sheared = press(0.02, 1e-4);
  sheared.T_object_link.linear()(0, 1) += 0.1;
  expect_refused({sheared}, {"T_object_link", "orthonormal"});
  ContactSample nan_pose = press(0.02, 1e-4);
  nan_pose.T_object_link.translation().x() = std::nan("");
  expect_refused({nan_pose}, {"T_object_link", "finite"});
  ContactSample nameless = press(0.02, 1e-4);
  nameless.object.clear();
  expect_refused({nameless}, {"object", "empty"});
  expect_refused({press(0.02, 1e-4), press(0.02, 2e-4)}, {"contacts[1]", "same link and object"});
  EXPECT_THROW(dut.update(std::nan(""), {}, out), SampleError);

  // Nothing above changed the contact: the next sample is its second.
  EXPECT_EQ(dut.active_contacts(), 1U);
  ASSERT_TRUE(dut.update(0.02, {press(0.02, 2e-4)}, out));
  EXPECT_EQ(out[0].samples, 2);
  EXPECT_NEAR(out[0].xdot_mps, 0.01, 1e-12);
}

TEST(ForceModelInput, PaperModesCheckTheSurfaceDistanceNotTheDepth) {
  Parameters p;
  p.mode = DeformationMode::kPaper;
  ForceModel dut{p};
  std::vector<ContactForceResult> out;
  ContactSample s = press(0.0, std::nan(""));  // depth unused in this mode
  s.object_surface_distance_m = 0.010;
  s.T_object_link.translation() = Eigen::Vector3d(0.0155, 0.0, 0.0);
  ASSERT_TRUE(dut.update(0.0, {s}, out));
  EXPECT_NEAR(out[0].x_m, 0.0005, 1e-15);
  s.object_surface_distance_m = -0.01;
  s.time_s = 0.01;
  EXPECT_THROW(dut.update(0.01, {s}, out), SampleError);
}

TEST(ForceModelReset, ForgetsContactsAndCycles) {
  ForceModel dut{Parameters{}};
  std::vector<ContactForceResult> out;
  ASSERT_TRUE(dut.update(0.0, {}, out));
  ASSERT_TRUE(dut.update(0.01, {press(0.01, 1e-4)}, out));
  dut.reset();
  EXPECT_EQ(dut.active_contacts(), 0U);
  ASSERT_TRUE(dut.update(0.005, {press(0.005, 1e-4)}, out));  // earlier time accepted again
  EXPECT_EQ(out[0].status, SampleStatus::kColdStart);
}

}  // namespace
}  // namespace vdr::force
