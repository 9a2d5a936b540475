#include <vdr/grasp/grasp_controller.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "test_support.hpp"

namespace vdr::grasp {
namespace {

using core::Segment;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.01;
const SupportState kTable{0.0};
const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();
const Eigen::Isometry3d kRestingPose = test::translation(0.0, 0.0, test::kHalfLengthM);

// Thumb force and per-finger force of one cycle (no contact when thumb < 0).
struct Squeeze {
  double thumb_n{-1.0};
  double finger_n{-1.0};
  double theta_rad{0.1};
  double mu{0.55};
};

// Runs cycles the way the service would: contacts are placed on the object at
// the pose the controller published on the previous cycle (as the collision
// stage does), and the record keeps what a test asserts on.
class Rig {
 public:
  explicit Rig(const Parameters& parameters = Parameters{})
      : dut(parameters, test::cylinder_model(), kRestingPose) {}

  const GraspOutput& cycle(const Squeeze& squeeze, const Eigen::Isometry3d& T_world_palm) {
    const Eigen::Isometry3d T_world_object = dut.object_frame().T_world_object();
    std::vector<ContactInput> contacts;
    if (squeeze.thumb_n >= 0.0) {
      contacts = test::three_finger_grasp(T_world_object, squeeze.thumb_n, squeeze.finger_n,
                                          squeeze.theta_rad, squeeze.mu);
    }
    const GraspOutput& out = dut.update(time_s, contacts, T_world_palm, kTable);
    time_s += kDt;
    if (segments.empty() || segments.back() != out.segment) segments.push_back(out.segment);
    for (const GraspEvent& event : out.events) events.push_back(event);
    if (has_previous && out.conditions.all_satisfied != previous_raw) ++raw_flips;
    if (has_previous && out.stable != previous_stable) ++stable_flips;
    previous_raw = out.conditions.all_satisfied;
    previous_stable = out.stable;
    has_previous = true;
    return out;
  }

  int count(EventKind kind) const {
    int n = 0;
    for (const GraspEvent& event : events) n += event.kind == kind ? 1 : 0;
    return n;
  }

  GraspController dut;
  double time_s{0.0};
  std::vector<Segment> segments;
  std::vector<GraspEvent> events;
  int raw_flips{0};     // changes of the raw verdict (no hysteresis, no hold)
  int stable_flips{0};  // changes of the hysteresis verdict
 private:
  bool has_previous{false};
  bool previous_raw{false};
  bool previous_stable{false};
};

// Palm beside the object (+y side) at `y` from its axis, carried with it.
Eigen::Isometry3d palm_beside(const Eigen::Isometry3d& T_world_carry, double y) {
  return T_world_carry * test::translation(0.0, y, test::kHalfLengthM);
}

// Rigid motion applied to the held object: up by dz, along x by dx, turned by
// psi about the vertical through its initial centre.
Eigen::Isometry3d carry(double dx, double dz, double psi) {
  const Eigen::Vector3d c = kRestingPose.translation();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(c + Eigen::Vector3d(dx, 0.0, dz));
  T.rotate(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
  T.translate(-c);
  return T;
}

double ramp(int k, int k0, int k1) {
  return std::clamp(static_cast<double>(k - k0) / static_cast<double>(k1 - k0), 0.0, 1.0);
}

// Cycle k (0..kSection72Cycles) of the section 7.2 task: move in, close,
// lift, carry, lower, open, withdraw.
constexpr int kSection72Cycles = 420;
constexpr double kPsiEnd = 30.0 * kPi / 180.0;
struct Section72Step {
  Squeeze squeeze;
  double y{0.07};
  Eigen::Isometry3d T_carry{Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d palm() const { return palm_beside(T_carry, y); }
};
Section72Step section72_step(int k) {
  const double psi_end = kPsiEnd;
  Section72Step step;
  Squeeze& squeeze = step.squeeze;
  double& y = step.y;
  Eigen::Isometry3d& T_carry = step.T_carry;
  if (k < 100) {  // move in from 0.4 m
    y = 0.40 - 0.33 * ramp(k, 0, 99);
  } else if (k < 170) {  // three fingers close, forces grow to 10 N, then hold
    squeeze = {0.1 + 9.9 * ramp(k, 100, 149), 0.05 + 4.95 * ramp(k, 100, 149)};
  } else if (k < 220) {  // lift 10 cm
    squeeze = {10.0, 5.0};
    T_carry = carry(0.0, 0.10 * ramp(k, 170, 219), 0.0);
  } else if (k < 270) {  // carry 20 cm along x, turning 30 deg
    squeeze = {10.0, 5.0};
    T_carry = carry(0.2 * ramp(k, 220, 269), 0.10, psi_end * ramp(k, 220, 269));
  } else if (k < 320) {  // lower to 1 mm above the table
    squeeze = {10.0, 5.0};
    T_carry = carry(0.2, 0.10 - 0.099 * ramp(k, 270, 319), psi_end);
  } else if (k < 360) {  // open: forces fall to 0.02 N
    const double f = 10.0 - 9.98 * ramp(k, 320, 349);
    squeeze = {f, f / 2.0};
    T_carry = carry(0.2, 0.001, psi_end);
  } else {  // fingers gone, the palm withdraws
    T_carry = carry(0.2, 0.001, psi_end);
    y = 0.07 + 0.3 * ramp(k, 360, 420);
  }
  return step;
}

TEST(GraspController, Section72SequenceVisitsEverySegmentOnce) {
  Rig run;
  const double psi_end = kPsiEnd;
  Eigen::Isometry3d T_palm_object_at_attach = Eigen::Isometry3d::Identity();
  bool seen_attached = false;
  for (int k = 0; k <= kSection72Cycles; ++k) {
    const Section72Step step = section72_step(k);
    const double y = step.y;
    const Eigen::Isometry3d T_carry = step.T_carry;
    const Squeeze squeeze = step.squeeze;
    const GraspOutput& out = run.cycle(squeeze, palm_beside(T_carry, y));
    if (out.attached && !seen_attached) {
      seen_attached = true;
      T_palm_object_at_attach = out.object.T_parent_object;
      EXPECT_EQ(out.object.parent, "palm");
    }
    if (out.attached) {
      // Rigidly with the palm: T_world_object = T_world_palm T_palm_object.
      const Eigen::Isometry3d expected = palm_beside(T_carry, y) * T_palm_object_at_attach;
      EXPECT_LT((out.object.T_world_object.translation() - expected.translation()).norm(), 1e-12);
    }
  }
  const std::vector<Segment> expected{Segment::kMove,      Segment::kApproach, Segment::kGrasp,
                                      Segment::kTranslate, Segment::kPlace,    Segment::kRelease,
                                      Segment::kMove};
  EXPECT_EQ(run.segments, expected);
  EXPECT_EQ(run.count(EventKind::kAttached), 1);
  EXPECT_EQ(run.count(EventKind::kDetached), 1);
  EXPECT_EQ(run.count(EventKind::kObjectResting), 1);
  // idle->move, then six changes, of which attach and detach carry their kind.
  EXPECT_EQ(run.events.size(), 8u);

  for (const GraspEvent& event : run.events) {
    EXPECT_FALSE(event.reason.empty());
    if (event.kind == EventKind::kAttached) {
      EXPECT_EQ(event.from, Segment::kGrasp);
      EXPECT_EQ(event.to, Segment::kTranslate);
      EXPECT_NE(event.reason.find("hold_s"), std::string::npos) << event.reason;
      EXPECT_NE(event.reason.find("(b) balance, capacity margin"), std::string::npos)
          << event.reason;
    }
    if (event.kind == EventKind::kDetached) {
      EXPECT_EQ(event.from, Segment::kPlace);
      EXPECT_EQ(event.to, Segment::kRelease);
      EXPECT_NE(event.reason.find("release_s"), std::string::npos) << event.reason;
      EXPECT_NE(event.reason.find("(b) balance, capacity margin -"), std::string::npos)
          << event.reason;
    }
    if (event.kind == EventKind::kObjectResting) {
      EXPECT_NE(event.reason.find("after falling 0.001 m"), std::string::npos) << event.reason;
    }
  }

  // The object rests on the table where it was put down, turned with the palm.
  const ObjectState& object = run.dut.last_output().object;
  EXPECT_EQ(object.parent, "world");
  EXPECT_FALSE(object.attached);
  EXPECT_TRUE(object.resting);
  EXPECT_NEAR(object.bottom_gap_m, 0.0, 1e-9);
  const Eigen::Isometry3d put_down = carry(0.2, 0.0, psi_end) * kRestingPose;
  EXPECT_LT((object.T_world_object.translation() - put_down.translation()).norm(), 1e-9);
  EXPECT_TRUE(object.T_world_object.linear().isApprox(put_down.linear(), 1e-12));
  EXPECT_TRUE(object.T_parent_object.isApprox(object.T_world_object));
}

TEST(GraspController, NoisyForcesAtTheThresholdDoNotFlicker) {
  // Forces whose capacity margin is 0 on average: 1.1 f_thumb = m g.
  const double f0 = test::kMassKg * test::kG / 1.1;
  const auto run_with = [&](const Parameters& parameters) {
    Rig run(parameters);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.01);
    for (int k = 0; k < 500; ++k) {
      run.cycle({f0 + noise(rng), f0 / 2.0 + noise(rng) / 2.0}, palm_beside(kIdentity, 0.07));
    }
    return run;
  };
  const Rig filtered = run_with(Parameters{});
  EXPECT_GT(filtered.raw_flips, 50);    // the raw verdict flickers...
  EXPECT_EQ(filtered.stable_flips, 0);  // ...the filtered one does not
  EXPECT_EQ(filtered.count(EventKind::kAttached), 0);
  const std::vector<Segment> expected{Segment::kMove, Segment::kApproach, Segment::kGrasp};
  EXPECT_EQ(filtered.segments, expected);
  EXPECT_EQ(filtered.events.size(), 3u);

  // Without hysteresis and hold times the same forces attach and detach again
  // and again: the filter is what keeps the cycle still.
  Parameters bare;
  bare.hysteresis_balance_n = 0.0;
  bare.hold_s = 0.0;
  bare.release_s = 0.0;
  const Rig unfiltered = run_with(bare);
  EXPECT_GT(unfiltered.count(EventKind::kAttached), 5);
  EXPECT_GT(unfiltered.count(EventKind::kDetached), 5);
}

TEST(GraspController, BriefDipsWhileHeldDoNotRelease) {
  const auto run_with = [](const Parameters& parameters) {
    Rig run(parameters);
    for (int k = 0; k < 20; ++k) run.cycle({5.0, 2.5}, palm_beside(kIdentity, 0.07));
    EXPECT_TRUE(run.dut.last_output().attached);
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 0.15);
    // Margin 1.1 * 2.3 (1 + e) - m g = 0.57 + 2.53 e: below -h about 1 cycle in 20.
    for (int k = 0; k < 500; ++k) {
      const double scale = 1.0 + noise(rng);
      run.cycle({2.3 * scale, 1.15 * scale}, palm_beside(kIdentity, 0.07));
    }
    return run;
  };
  const Rig held = run_with(Parameters{});
  EXPECT_GT(held.raw_flips, 20);
  EXPECT_EQ(held.count(EventKind::kAttached), 1);
  EXPECT_EQ(held.count(EventKind::kDetached), 0);
  EXPECT_EQ(held.dut.segment(), Segment::kTranslate);

  Parameters impatient;
  impatient.release_s = 0.0;
  const Rig dropped = run_with(impatient);
  EXPECT_GE(dropped.count(EventKind::kDetached), 1);
}

TEST(GraspController, LowFrictionNeverAttaches) {
  // mu = 0.05 below tan(theta) = 0.1: condition (c) fails; mu = 0.08 with a
  // small angle passes (c), but friction cannot carry the weight: (b) fails.
  for (const Squeeze squeeze : {Squeeze{10.0, 5.0, 0.1, 0.05}, Squeeze{10.0, 5.0, 0.02, 0.08}}) {
    Rig run;
    for (int k = 0; k < 300; ++k) {
      const Eigen::Isometry3d lift = carry(0.0, 0.1 * ramp(k, 100, 200), 0.0);
      const GraspOutput& out = run.cycle(squeeze, palm_beside(lift, 0.07));
      EXPECT_FALSE(out.stable);
    }
    EXPECT_EQ(run.count(EventKind::kAttached), 0);
    EXPECT_EQ(run.dut.segment(), Segment::kGrasp);
    const GraspOutput& last = run.dut.last_output();
    EXPECT_FALSE(last.attached);
    EXPECT_TRUE(last.object.T_world_object.isApprox(kRestingPose));  // left on the table
    if (squeeze.mu < 0.06) {
      EXPECT_LT(last.conditions.friction.margin, 0.0);
    } else {
      EXPECT_GT(last.conditions.friction.margin, 0.0);
      EXPECT_LT(last.conditions.balance.capacity_margin_n, 0.0);
    }
  }
}

TEST(GraspController, RegraspAfterReleaseAttachesAgain) {
  Rig run;
  for (int k = 0; k < 30; ++k) run.cycle({5.0, 2.5}, palm_beside(kIdentity, 0.07));
  ASSERT_EQ(run.dut.segment(), Segment::kTranslate);
  for (int k = 0; k < 20; ++k) run.cycle({0.5, 0.25}, palm_beside(kIdentity, 0.07));
  ASSERT_EQ(run.dut.segment(), Segment::kRelease);
  for (int k = 0; k < 30; ++k) run.cycle({5.0, 2.5}, palm_beside(kIdentity, 0.07));
  EXPECT_EQ(run.dut.segment(), Segment::kTranslate);
  EXPECT_EQ(run.count(EventKind::kAttached), 2);
  EXPECT_EQ(run.count(EventKind::kDetached), 1);
  const std::vector<Segment> expected{Segment::kMove,      Segment::kApproach, Segment::kGrasp,
                                      Segment::kTranslate, Segment::kRelease,  Segment::kGrasp,
                                      Segment::kTranslate};
  EXPECT_EQ(run.segments, expected);
}

TEST(GraspController, ApproachEndsWhenThePalmWithdrawsWithoutContact) {
  Rig run;
  for (int k = 0; k < 10; ++k)
    run.cycle({}, palm_beside(kIdentity, 0.10));  // 7.5 cm from the surface
  EXPECT_EQ(run.dut.segment(), Segment::kApproach);
  for (int k = 0; k < 10; ++k)
    run.cycle({}, palm_beside(kIdentity, 0.14));  // 11.5 cm: inside the band
  EXPECT_EQ(run.dut.segment(), Segment::kApproach);
  run.cycle({}, palm_beside(kIdentity, 0.16));  // 13.5 cm > 12 cm
  EXPECT_EQ(run.dut.segment(), Segment::kMove);
  EXPECT_NE(run.events.back().reason.find("approach_exit_margin_m"), std::string::npos)
      << run.events.back().reason;
}

TEST(GraspController, RefusesBadInputWithoutChangingState) {
  Rig run;
  for (int k = 0; k < 5; ++k) run.cycle({5.0, 2.5}, palm_beside(kIdentity, 0.07));
  const Segment before = run.dut.segment();
  const double last_time = run.dut.last_output().time_s;

  auto contacts = test::three_finger_grasp(kRestingPose, 5.0, 2.5);
  contacts[1].normal_force_n = std::nan("");
  try {
    run.dut.update(run.time_s, contacts, palm_beside(kIdentity, 0.07), kTable);
    FAIL() << "accepted a NaN force";
  } catch (const InputError& error) {
    EXPECT_NE(std::string{error.what()}.find("contact 1 (index_tip/cylinder): normal_force_n"),
              std::string::npos)
        << error.what();
  }
  contacts = test::three_finger_grasp(kRestingPose, 5.0, 2.5);
  contacts[0].normal_world *= 2.0;
  EXPECT_THROW(run.dut.update(run.time_s, contacts, palm_beside(kIdentity, 0.07), kTable),
               InputError);
  contacts = test::three_finger_grasp(kRestingPose, 5.0, 2.5);
  contacts[2].theta_rad = kPi / 2.0;
  EXPECT_THROW(run.dut.update(run.time_s, contacts, palm_beside(kIdentity, 0.07), kTable),
               InputError);
  contacts[2].theta_rad = 0.1;
  contacts[2].mu = -0.1;
  EXPECT_THROW(run.dut.update(run.time_s, contacts, palm_beside(kIdentity, 0.07), kTable),
               InputError);
  try {
    run.dut.update(last_time - 0.5, {}, palm_beside(kIdentity, 0.07), kTable);
    FAIL() << "accepted time running backwards";
  } catch (const InputError& error) {
    EXPECT_NE(std::string{error.what()}.find("time_s"), std::string::npos) << error.what();
  }
  Eigen::Isometry3d bad_palm = palm_beside(kIdentity, 0.07);
  bad_palm.linear() *= 2.0;
  EXPECT_THROW(run.dut.update(run.time_s, {}, bad_palm, kTable), InputError);
  EXPECT_THROW(
      run.dut.update(run.time_s, {}, palm_beside(kIdentity, 0.07), SupportState{std::nan("")}),
      InputError);
  EXPECT_EQ(run.dut.segment(), before);
  EXPECT_EQ(run.dut.last_output().time_s, last_time);
}

TEST(GraspController, ResetStartsOverAtTheGivenPose) {
  Rig rig;
  for (int k = 0; k < 30; ++k) rig.cycle({5.0, 2.5}, palm_beside(kIdentity, 0.07));
  ASSERT_TRUE(rig.dut.object_frame().attached());
  const Eigen::Isometry3d elsewhere = test::translation(0.3, 0.1, test::kHalfLengthM);
  Eigen::Isometry3d bad = elsewhere;
  bad.translation().x() = std::nan("");
  EXPECT_THROW(rig.dut.reset(bad), InputError);
  EXPECT_TRUE(rig.dut.object_frame().attached());  // unchanged by the refused reset
  rig.dut.reset(elsewhere);
  EXPECT_EQ(rig.dut.segment(), Segment::kIdle);
  EXPECT_FALSE(rig.dut.object_frame().attached());
  EXPECT_EQ(rig.dut.object_frame().parent(), "world");
  EXPECT_TRUE(rig.dut.object_frame().T_world_object().isApprox(elsewhere));
  // Time may start again from 0 after a reset.
  const GraspOutput& out = rig.dut.update(0.0, {}, test::translation(0.3, 1.0, 0.1), kTable);
  EXPECT_EQ(out.segment, Segment::kMove);
  EXPECT_TRUE(out.object.resting);
}

// A controller resumed from another's checkpoint after any cycle of the
// section 7.2 task continues exactly as the original: the same events, the
// same object poses, bit for bit (what a restarted grasp service relies on).
TEST(GraspController, ResumedFromACheckpointContinuesExactlyAsTheOriginal) {
  Rig reference;
  std::vector<GraspOutput> outputs;
  std::vector<int> event_cycles;
  for (int k = 0; k <= kSection72Cycles; ++k) {
    const Section72Step step = section72_step(k);
    outputs.push_back(reference.cycle(step.squeeze, step.palm()));
    if (!outputs.back().events.empty()) event_cycles.push_back(k);
  }
  ASSERT_EQ(reference.events.size(), 8u);
  // Split after every event's cycle, the one before and after it, and along the way.
  std::vector<int> splits;
  for (const int k : event_cycles) splits.insert(splits.end(), {k - 1, k, k + 1});
  for (int k = 0; k < kSection72Cycles; k += 23) splits.push_back(k);

  for (const int split : splits) {
    if (split < 0 || split >= kSection72Cycles) continue;
    Rig first;
    for (int k = 0; k <= split; ++k) {
      const Section72Step step = section72_step(k);
      first.cycle(step.squeeze, step.palm());
    }
    // The successor starts from the scene's pose elsewhere: everything comes from the checkpoint.
    Rig resumed;
    resumed.dut.resume(first.dut.checkpoint());
    resumed.time_s = first.time_s;
    resumed.events = first.events;
    for (int k = split + 1; k <= kSection72Cycles; ++k) {
      const Section72Step step = section72_step(k);
      const GraspOutput& out = resumed.cycle(step.squeeze, step.palm());
      const std::string where =
          "resumed after cycle " + std::to_string(split) + ", cycle " + std::to_string(k);
      ASSERT_EQ(out.segment, outputs[k].segment) << where;
      ASSERT_EQ(out.attached, outputs[k].attached) << where;
      ASSERT_EQ(out.object.parent, outputs[k].object.parent) << where;
      ASSERT_TRUE(out.object.T_world_object.matrix() == outputs[k].object.T_world_object.matrix())
          << where;
      ASSERT_TRUE(out.object.T_parent_object.matrix() == outputs[k].object.T_parent_object.matrix())
          << where;
      ASSERT_EQ(out.stable, outputs[k].stable) << where;
      ASSERT_EQ(out.events.size(), outputs[k].events.size()) << where;
    }
    ASSERT_EQ(resumed.events.size(), reference.events.size()) << "split " << split;
    for (std::size_t i = 0; i < reference.events.size(); ++i) {
      EXPECT_EQ(resumed.events[i].kind, reference.events[i].kind) << "split " << split;
      EXPECT_EQ(resumed.events[i].to, reference.events[i].to) << "split " << split;
      EXPECT_EQ(resumed.events[i].reason, reference.events[i].reason) << "split " << split;
    }
  }
}

TEST(GraspController, RefusesAnInconsistentCheckpointWithoutChangingState) {
  Rig carrying;
  for (int k = 0; k < 30; ++k) carrying.cycle({5.0, 2.5}, palm_beside(kIdentity, 0.07));
  ASSERT_TRUE(carrying.dut.object_frame().attached());
  const GraspController::Checkpoint good = carrying.dut.checkpoint();

  Rig dut;
  for (int k = 0; k < 3; ++k) dut.cycle({}, palm_beside(kIdentity, 0.3));
  const Segment before = dut.dut.segment();
  const auto refused = [&](GraspController::Checkpoint c, const std::string& expected) {
    try {
      dut.dut.resume(c);
      ADD_FAILURE() << "accepted a checkpoint that should mention " << expected;
    } catch (const InputError& error) {
      EXPECT_NE(std::string{error.what()}.find(expected), std::string::npos) << error.what();
    }
    EXPECT_EQ(dut.dut.segment(), before);
    EXPECT_FALSE(dut.dut.object_frame().attached());
  };
  GraspController::Checkpoint c = good;
  c.segment = Segment::kMove;  // attached outside the carrying segments
  refused(c, "frame.attached: true in segment move");
  c = good;
  c.frame.parent = "thumb_tip";
  refused(c, "frame.parent: 'thumb_tip' is not the palm link 'palm'");
  c = good;
  c.frame.T_parent_object.translation().x() = std::nan("");
  refused(c, "T_parent_object: non-finite entry");
  c = good;
  c.last_time_s = std::numeric_limits<double>::infinity();
  refused(c, "must be finite");
  c = good;
  c.segment = static_cast<Segment>(42);
  refused(c, "is not a segment");
  c = good;
  c.frame.attached = false;
  c.segment = Segment::kMove;
  refused(c, "parent: 'palm' while not attached");

  dut.dut.resume(good);
  EXPECT_EQ(dut.dut.segment(), good.segment);
  EXPECT_TRUE(dut.dut.object_frame().attached());
  EXPECT_EQ(dut.dut.object_frame().parent(), "palm");
}

TEST(StabilityFilter, EntersAboveAndLeavesBelowTheBand) {
  StabilityFilter dut;
  ConditionReport report;
  report.gate_count = 1;
  report.gates[0] = {"(b) balance, capacity", 0.0, "N", 0.05};
  const auto apply = [&](double t, double margin) {
    report.gates[0].margin = margin;
    return dut.update(t, report);
  };
  EXPECT_FALSE(apply(0.0, 0.04));  // inside the band: stays not stable
  EXPECT_FALSE(dut.stable());
  EXPECT_TRUE(apply(0.1, 0.05));  // reaches +h
  EXPECT_TRUE(dut.stable());
  EXPECT_FALSE(apply(0.2, -0.05));  // at -h: still stable
  EXPECT_NEAR(dut.held_for_s(0.2), 0.1, 1e-15);
  EXPECT_TRUE(apply(0.3, -0.06));  // below -h
  EXPECT_FALSE(dut.stable());
  EXPECT_NE(dut.reason().find("(b) balance, capacity margin -0.06 N < -0.05 N"), std::string::npos)
      << dut.reason();
  EXPECT_DOUBLE_EQ(dut.since_s(), 0.3);
}

}  // namespace
}  // namespace vdr::grasp
