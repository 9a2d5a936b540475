// The closed-loop operator model (OperatorSource): its phases, the reaction
// time, delayed perception and the overshoot it causes, the end of a run, bad
// perceptions and bad configuration files.

#include "test_support.hpp"

#include <vdr/glove/error.hpp>
#include <vdr/glove/operator_source.hpp>
#include <vdr/glove/scenario_source.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <stdexcept>
#include <string>

namespace vdr::glove {
namespace {

using core::Segment;
using Eigen::Vector3d;
using test::error_of;

// Reach: move [0, 1), approach [1, 2) to the pre-grasp pose (0.1, 0, 0.1),
// preshape [2, 2.5) to closure 0.5. Close at 0.1/s from t = 2.5 up to 1.0
// (t = 7.5 without a target). The hold times out after 2 s.
constexpr const char* kConfig = R"(profile: smoothstep
hand:
  open: {a: 0.0, b: 1.0}
  closed: {a: 1.0, b: 0.5}
initial:
  wrist: {position_m: [0.0, 0.0, 0.3], rpy_rad: [0.0, 0.0, 0.0]}
  closure: 0.0
reach:
  - {segment: move, duration_s: 1.0, wrist: {position_m: [0.1, 0.0, 0.2]}}
  - {segment: approach, duration_s: 1.0, wrist: {position_m: [0.1, 0.0, 0.1]}}
  - {segment: approach, duration_s: 0.5, closure: 0.5}
reaction_time_s: 0.2
perception: {object: ball, fingertip_links: [tip_a, tip_b]}
close: {rate_per_s: 0.1, target_force_n: 10.0, max_closure: 1.0}
hold: {timeout_s: 2.0}
lift: {offset_m: [0.0, 0.0, 0.05], duration_s: 1.0}
carry: {offset_m: [0.1, 0.0, 0.0], duration_s: 2.0}
place: {duration_s: 1.0}
release: {duration_s: 0.5}
retreat: {offset_m: [0.0, 0.0, 0.1], duration_s: 1.0}
finish: {feedback_timeout_s: 3.0}
)";
constexpr double kCloseStart = 2.5;
constexpr double kRate = 0.1;
constexpr double kPreshape = 0.5;
constexpr double kReaction = 0.2;
constexpr double kEps = 1e-9;

OperatorSource make_dut(const std::string& yaml = kConfig) {
  return OperatorSource(OperatorConfig::from_yaml_string(yaml, "op.yaml"));
}

// The same configuration with one line replaced.
std::string with(const std::string& from, const std::string& to) {
  std::string yaml = kConfig;
  const auto at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return yaml.replace(at, from.size(), to);
}

Perception force(double arrival_s, double command_time_s, double force_n) {
  Perception p;
  p.arrival_s = arrival_s;
  p.command_time_s = command_time_s;
  p.fingertip_force_n = force_n;
  return p;
}

Perception status(double arrival_s, double command_time_s, bool attached) {
  Perception p;
  p.arrival_s = arrival_s;
  p.command_time_s = command_time_s;
  p.attached = attached;
  return p;
}

Vector3d wrist(const GloveSample& s) { return s.T_world_wrist.translation(); }

TEST(GloveOperatorConfig, ReadsEveryKey) {
  const OperatorConfig c = OperatorConfig::from_yaml_string(kConfig, "op.yaml");
  EXPECT_EQ(c.profile, Profile::kSmoothstep);
  ASSERT_EQ(c.joints, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(c.open_rad, (std::vector<double>{0.0, 1.0}));
  EXPECT_EQ(c.closed_rad, (std::vector<double>{1.0, 0.5}));
  ASSERT_EQ(c.reach.size(), 3U);
  EXPECT_EQ(c.reach[0].segment, Segment::kMove);
  EXPECT_EQ(c.reach[2].segment, Segment::kApproach);
  // Targets left out keep the previous step's.
  EXPECT_TRUE(c.reach[2].position_m.isApprox(Vector3d(0.1, 0.0, 0.1)));
  EXPECT_DOUBLE_EQ(c.reach[1].closure, 0.0);
  EXPECT_DOUBLE_EQ(c.reach[2].closure, kPreshape);
  EXPECT_DOUBLE_EQ(c.reach_duration_s(), kCloseStart);
  EXPECT_DOUBLE_EQ(c.reaction_time_s, kReaction);
  EXPECT_EQ(c.object, "ball");
  EXPECT_EQ(c.fingertip_links, (std::vector<std::string>{"tip_a", "tip_b"}));
  EXPECT_DOUBLE_EQ(c.close_rate_per_s, kRate);
  EXPECT_DOUBLE_EQ(c.target_force_n, 10.0);
  EXPECT_DOUBLE_EQ(c.max_closure, 1.0);
  EXPECT_DOUBLE_EQ(c.hold_timeout_s, 2.0);
  EXPECT_TRUE(c.lift.offset_m.isApprox(Vector3d(0, 0, 0.05)));
  EXPECT_TRUE(c.carry.offset_m.isApprox(Vector3d(0.1, 0, 0)));
  EXPECT_DOUBLE_EQ(c.carry.duration_s, 2.0);
  EXPECT_DOUBLE_EQ(c.place_duration_s, 1.0);
  EXPECT_DOUBLE_EQ(c.release_duration_s, 0.5);
  EXPECT_DOUBLE_EQ(c.retreat.duration_s, 1.0);
  EXPECT_DOUBLE_EQ(c.feedback_timeout_s, 3.0);
  // Absent: the defaults.
  std::string defaults = with("reaction_time_s: 0.2\n", "");
  defaults.replace(defaults.find("profile: smoothstep\n"), 20, "");
  const OperatorConfig d = OperatorConfig::from_yaml_string(defaults, "op.yaml");
  EXPECT_EQ(d.profile, Profile::kMinimumJerk);
  EXPECT_DOUBLE_EQ(d.reaction_time_s, 0.2);
}

TEST(GloveOperatorConfig, RefusesNonsenseNamingFileLineAndKey) {
  const auto error = [](const std::string& yaml) {
    return error_of([&] { OperatorConfig::from_yaml_string(yaml, "op.yaml"); });
  };
  EXPECT_EQ(error(with("rate_per_s: 0.1", "rate_per_s: -0.1")),
            "op.yaml:14:21: close.rate_per_s: closing rate (closure per s) -0.1 must be > 0");
  EXPECT_EQ(error(with("max_closure: 1.0", "max_closure: 0.4")),
            "op.yaml:14:61: close.max_closure: closure 0.4 must be above the reach's last "
            "closure 0.5 and at most 2");
  EXPECT_EQ(error(with("max_closure: 1.0", "max_closure: 2.5")),
            "op.yaml:14:61: close.max_closure: closure 2.5 must be above the reach's last "
            "closure 0.5 and at most 2");
  EXPECT_EQ(error(with("reaction_time_s: 0.2", "reaction_time_s: -1")),
            "op.yaml:12:18: reaction_time_s: reaction time -1 s outside [0, 10]");
  EXPECT_EQ(error(with("{segment: move,", "{segment: grasp,")),
            "op.yaml:9:15: reach[0].segment: segment 'grasp' cannot be part of the reach "
            "(expected move or approach)");
  EXPECT_EQ(error(with("closure: 0.5}", "closure: 1.5}")),
            "op.yaml:11:51: reach[2].closure: closure 1.5 outside [0, 1]");
  EXPECT_EQ(error(with("duration_s: 1.0, wrist: {position_m: [0.1, 0.0, 0.2]}",
                       "duration_s: 0, wrist: {position_m: [0.1, 0.0, 0.2]}")),
            "op.yaml:9:33: reach[0].duration_s: duration 0 s must be > 0");
  EXPECT_EQ(error(with("duration_s: 1.0, wrist: {position_m: [0.1, 0.0, 0.2]}",
                       "duration_s: 1e300, wrist: {position_m: [0.1, 0.0, 0.2]}")),
            "op.yaml:9:33: reach[0].duration_s: duration 1e+300 s is beyond 1e+07 s, the longest "
            "a scripted source may last");
  EXPECT_EQ(error(with("hold: {timeout_s: 2.0}", "hold: {timeout_s: 1e300}")),
            "op.yaml:15:19: hold.timeout_s: timeout 1e+300 s is beyond 1e+07 s, the longest a "
            "scripted source may last");
  EXPECT_EQ(error(with("fingertip_links: [tip_a, tip_b]", "fingertip_links: [tip_a, tip_a]")),
            "op.yaml:13:53: perception.fingertip_links[1]: link 'tip_a' listed twice");
  EXPECT_EQ(error(with("hold: {timeout_s: 2.0}", "hold: {timeout: 2.0}")).substr(0, 60),
            "op.yaml:15:8: hold: unknown key 'timeout' (expected one of: ");
  EXPECT_EQ(error(with("target_force_n: 10.0", "target_force_n: nan")),
            "op.yaml:14:42: close.target_force_n: must be finite, got nan");
  EXPECT_EQ(error(with("lift: {offset_m: [0.0, 0.0, 0.05], duration_s: 1.0}\n", "")),
            "op.yaml:1:1: document: missing key 'lift'");
  EXPECT_EQ(error(with("closed: {a: 1.0, b: 0.5}", "closed: {a: 1.0}")),
            "op.yaml:4:11: hand.closed: joint 'b' of hand.open is missing");
  EXPECT_EQ(error(with("finish: {feedback_timeout_s: 3.0}", "finish: {feedback_timeout_s: [3]}")),
            "op.yaml:21:30: finish.feedback_timeout_s: expected a number, got a list");
  EXPECT_EQ(error("close: {rate_per_s: [1, 2"),
            "op.yaml:1:1: malformed YAML: end of sequence flow not found");
  EXPECT_EQ(error_of([] { OperatorConfig::from_yaml_file("/nonexistent/op.yaml"); }),
            "/nonexistent/op.yaml: cannot read: No such file or directory");
}

TEST(GloveOperatorConfig, ExampleFileReachesTheScenariosGraspPose) {
  const std::string dir = std::string(VDR_SOURCE_DIR) + "/deploy/glove/";
  const OperatorConfig c = OperatorConfig::from_yaml_file(dir + "operator_cylinder.yaml");
  auto scenario = ScenarioSource::from_yaml_file(dir + "scenario_cylinder.yaml");
  // The same hand: at closure 0 and 1 the joints of the scenario's open and closed hand.
  ASSERT_EQ(c.joints, scenario.joints());
  OperatorSource dut(c);
  const GloveSample first = *dut.sample_at(0.0);
  const GloveSample script_first = *scenario.sample_at(0.0);
  EXPECT_TRUE(first.T_world_wrist.isApprox(script_first.T_world_wrist, 1e-12));
  // The reach ends at the scenario's grasp pose (the end of its approach).
  std::size_t approach = 0;
  while (scenario.segments()[approach].segment != Segment::kApproach) ++approach;
  const ScenarioState& grasp_pose = scenario.segments()[approach].end;
  EXPECT_TRUE(c.reach.back().position_m.isApprox(grasp_pose.position_m, 1e-12));
  EXPECT_TRUE(c.reach.back().orientation.isApprox(grasp_pose.orientation, 1e-12));
  // Joint by joint, the closed scenario hand is the operator's closure 1.
  const GloveSample closed = *scenario.sample_at(scenario.segments()[approach + 1].start_s +
                                                 scenario.segments()[approach + 1].duration_s);
  ASSERT_DOUBLE_EQ(closed.closure, 1.0);
  for (std::size_t j = 0; j < c.joints.size(); ++j) {
    EXPECT_DOUBLE_EQ(c.closed_rad[j], closed.joints[j].position_rad) << c.joints[j];
    EXPECT_DOUBLE_EQ(c.open_rad[j], script_first.joints[j].position_rad) << c.joints[j];
  }
  // The preshape stops short of the thumb's first touch (at closure 0.77 in
  // the pipeline runs of docs/experiments.md).
  EXPECT_LT(c.reach.back().closure, 0.77);
  EXPECT_DOUBLE_EQ(c.carry.offset_m.norm(), 0.1);
}

TEST(GloveOperatorSource, ReachFollowsTheScriptedSteps) {
  auto dut = make_dut();
  const GloveSample s0 = *dut.sample_at(0.0);
  EXPECT_TRUE(wrist(s0).isApprox(Vector3d(0.0, 0.0, 0.3)));
  EXPECT_EQ(s0.segment, Segment::kMove);
  EXPECT_DOUBLE_EQ(s0.closure, 0.0);
  // Smoothstep: halfway through the move, halfway there.
  EXPECT_TRUE(wrist(*dut.sample_at(0.5)).isApprox(Vector3d(0.05, 0.0, 0.25), 1e-12));
  const GloveSample s1 = *dut.sample_at(1.5);
  EXPECT_EQ(s1.segment, Segment::kApproach);
  EXPECT_TRUE(wrist(s1).isApprox(Vector3d(0.1, 0.0, 0.15), 1e-12));
  const GloveSample s2 = *dut.sample_at(2.25);
  EXPECT_DOUBLE_EQ(s2.closure, 0.25);
  // Joints: open + c (closed - open).
  EXPECT_DOUBLE_EQ(s2.joints[0].position_rad, 0.25);
  EXPECT_DOUBLE_EQ(s2.joints[1].position_rad, 1.0 - 0.25 * 0.5);
  EXPECT_EQ(dut.phase(), OperatorPhase::kReach);
  EXPECT_EQ(dut.sample_at(kCloseStart)->segment, Segment::kGrasp);
  EXPECT_EQ(dut.phase(), OperatorPhase::kClose);
  EXPECT_TRUE(std::isinf(dut.duration_s()));
}

TEST(GloveOperatorSource, ClosesAtConstantRateAndGivesUpWithoutFeedback) {
  auto dut = make_dut();
  for (double t = 0.0; t < kCloseStart; t += 0.01) dut.sample_at(t);
  for (const double dt : {0.0, 0.5, 1.0, 3.7}) {
    const GloveSample s = *dut.sample_at(kCloseStart + dt);
    EXPECT_NEAR(s.closure, kPreshape + kRate * dt, kEps) << dt;
    EXPECT_TRUE(wrist(s).isApprox(Vector3d(0.1, 0.0, 0.1), 1e-12));
  }
  // Max closure 1.0 at t = 7.5; no force perceived: hold there, give up 2 s later.
  EXPECT_DOUBLE_EQ(dut.sample_at(7.6)->closure, 1.0);
  EXPECT_EQ(dut.phase(), OperatorPhase::kHold);
  EXPECT_NEAR(dut.stop_closure(), 1.0, kEps);
  EXPECT_EQ(dut.sample_at(9.4)->segment, Segment::kGrasp);
  const GloveSample opening = *dut.sample_at(9.75);  // halfway through the 0.5 s opening
  EXPECT_EQ(dut.phase(), OperatorPhase::kGiveUpOpen);
  EXPECT_EQ(opening.segment, Segment::kRelease);
  EXPECT_NEAR(opening.closure, 0.5, kEps);
  EXPECT_EQ(dut.outcome(), OperatorOutcome::kGaveUp);
  // Retreat 1 s up by 0.1 m, then wait for feedback (3 s at most), then done.
  const GloveSample up = *dut.sample_at(11.0);
  EXPECT_EQ(dut.phase(), OperatorPhase::kAwaitFeedback);
  EXPECT_DOUBLE_EQ(up.closure, 0.0);
  EXPECT_TRUE(wrist(up).isApprox(Vector3d(0.1, 0.0, 0.2), 1e-12));
  dut.sample_at(13.9);
  EXPECT_TRUE(std::isinf(dut.duration_s()));
  dut.sample_at(14.05);
  EXPECT_EQ(dut.phase(), OperatorPhase::kDone);
  EXPECT_EQ(dut.duration_s(), 14.05);
  EXPECT_EQ(dut.outcome(), OperatorOutcome::kGaveUp);
  // Every phase in order, at exact times.
  const std::vector<std::pair<OperatorPhase, double>> expected{
      {OperatorPhase::kReach, 0.0},          {OperatorPhase::kClose, 2.5},
      {OperatorPhase::kHold, 7.5},           {OperatorPhase::kGiveUpOpen, 9.5},
      {OperatorPhase::kGiveUpRetreat, 10.0}, {OperatorPhase::kAwaitFeedback, 11.0},
      {OperatorPhase::kDone, 14.0}};
  ASSERT_EQ(dut.history().size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(dut.history()[i].phase, expected[i].first) << i;
    EXPECT_NEAR(dut.history()[i].time_s, expected[i].second, kEps) << i;
  }
}

TEST(GloveOperatorSource, APerceptionActsOnlyAfterTheReactionTime) {
  auto dut = make_dut();
  dut.sample_at(3.0);
  // The target force arrives at t = 3.505 (from the command at 3.5).
  dut.perceive(force(3.505, 3.5, 12.0));
  EXPECT_NEAR(dut.sample_at(3.7)->closure, kPreshape + kRate * (3.7 - kCloseStart), kEps);
  EXPECT_EQ(dut.phase(), OperatorPhase::kClose);
  // It takes effect at 3.705, between two samples: closing stops exactly there.
  const double stop = kPreshape + kRate * (3.705 - kCloseStart);
  EXPECT_NEAR(dut.sample_at(3.71)->closure, stop, kEps);
  EXPECT_EQ(dut.phase(), OperatorPhase::kHold);
  EXPECT_NEAR(dut.history().back().time_s, 3.705, kEps);
  EXPECT_NEAR(dut.stop_closure(), stop, kEps);
  EXPECT_NEAR(dut.sample_at(5.0)->closure, stop, kEps);
  EXPECT_EQ(dut.perceived_force_n(), 12.0);
  // A force below the target does not stop the closing.
  auto weak = make_dut();
  weak.perceive(force(3.0, 2.99, 9.99));
  weak.sample_at(4.0);
  EXPECT_EQ(weak.phase(), OperatorPhase::kClose);
}

// A stand-in for the remote hand: the force rises by 100 N per unit of
// closure beyond 0.6. Commands reach it `delay_s` after they are sampled and
// its force reaches the operator `delay_s` later; 100 Hz throughout.
struct LoopResult {
  double stop_closure{0.0};
  double true_crossing_s{0.0};  // when the remote hand's force reached the target
};

LoopResult close_loop(double delay_s) {
  auto dut = make_dut();
  constexpr double kTouch = 0.6, kStiffness = 100.0, kPeriod = 0.01;
  struct Flight {
    double command_time_s, closure;
  };
  std::deque<Flight> uplink;
  LoopResult out;
  out.true_crossing_s = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 1500 && dut.phase() != OperatorPhase::kHold; ++k) {
    const double t = k * kPeriod;
    const GloveSample s = *dut.sample_at(t);
    uplink.push_back({t, s.closure});
    // The remote side executes what has arrived and sends the force back.
    while (!uplink.empty() && uplink.front().command_time_s + delay_s <= t + 1e-12) {
      const Flight f = uplink.front();
      uplink.pop_front();
      const double force_n = kStiffness * std::max(0.0, f.closure - kTouch);
      if (force_n >= 10.0 && std::isnan(out.true_crossing_s)) {
        out.true_crossing_s = f.command_time_s;
      }
      dut.perceive(force(f.command_time_s + 2.0 * delay_s, f.command_time_s, force_n));
    }
  }
  EXPECT_EQ(dut.phase(), OperatorPhase::kHold) << "delay " << delay_s;
  out.stop_closure = dut.stop_closure();
  return out;
}

TEST(GloveOperatorSource, DelayedPerceptionOvershootsByRateTimesReactionPlusRoundTrip) {
  // The target (10 N) is reached at closure 0.7; the operator stops
  // rate * (reaction + round trip) later, within one sample of the force.
  for (const double delay_s : {0.0, 0.1, 0.5, 1.0}) {
    const LoopResult r = close_loop(delay_s);
    const double expected = 0.7 + kRate * (kReaction + 2.0 * delay_s);
    EXPECT_NEAR(r.stop_closure, expected, kRate * 0.01 + kEps) << "delay " << delay_s;
    EXPECT_NEAR(r.true_crossing_s, kCloseStart + 2.0, 0.01 + kEps);
  }
}

TEST(GloveOperatorSource, LiftsOnlyOnceTheAttachIsPerceivedThenCarriesPlacesAndReleases) {
  auto dut = make_dut();
  // Attached perceived while still closing (at 3.1): noted, acted on once
  // closing stops (the target force, at 3.2).
  dut.perceive(status(2.9, 2.8, true));
  dut.perceive(force(3.0, 2.9, 11.0));
  dut.sample_at(3.15);
  EXPECT_EQ(dut.phase(), OperatorPhase::kClose);
  EXPECT_EQ(dut.perceived_attached(), true);
  const GloveSample lift_start = *dut.sample_at(3.2);
  EXPECT_EQ(dut.phase(), OperatorPhase::kLift);
  ASSERT_GE(dut.history().size(), 2U);
  EXPECT_EQ(dut.history()[dut.history().size() - 2].phase, OperatorPhase::kHold);
  EXPECT_NEAR(dut.history().back().time_s, 3.2, kEps);
  EXPECT_EQ(lift_start.segment, Segment::kTranslate);
  const double held = kPreshape + kRate * (3.2 - kCloseStart);
  EXPECT_NEAR(lift_start.closure, held, kEps);
  // Lift 0.05 m in 1 s, carry 0.1 m in 2 s, place 1 s, release 0.5 s.
  EXPECT_TRUE(wrist(*dut.sample_at(4.2)).isApprox(Vector3d(0.1, 0.0, 0.15), 1e-12));
  EXPECT_EQ(dut.phase(), OperatorPhase::kCarry);
  const GloveSample carried = *dut.sample_at(6.2);
  EXPECT_TRUE(wrist(carried).isApprox(Vector3d(0.2, 0.0, 0.15), 1e-12));
  EXPECT_NEAR(carried.closure, held, kEps);
  const GloveSample placing = *dut.sample_at(6.7);
  EXPECT_EQ(placing.segment, Segment::kPlace);
  EXPECT_TRUE(wrist(placing).isApprox(Vector3d(0.2, 0.0, 0.125), 1e-12));
  const GloveSample opening = *dut.sample_at(7.45);
  EXPECT_EQ(opening.segment, Segment::kRelease);
  EXPECT_TRUE(wrist(opening).isApprox(Vector3d(0.2, 0.0, 0.1), 1e-12));
  EXPECT_NEAR(opening.closure, 0.5 * held, kEps);
  const GloveSample away = *dut.sample_at(8.8);
  EXPECT_EQ(dut.phase(), OperatorPhase::kAwaitFeedback);
  EXPECT_EQ(away.segment, Segment::kMove);
  EXPECT_DOUBLE_EQ(away.closure, 0.0);
  EXPECT_TRUE(wrist(away).isApprox(Vector3d(0.2, 0.0, 0.2), 1e-12));
  EXPECT_EQ(dut.outcome(), OperatorOutcome::kRunning);
}

TEST(GloveOperatorSource, EndsWhenTheFeedbackOfItsLastCommandArrives) {
  auto dut = make_dut();
  dut.perceive(force(3.0, 2.9, 11.0));
  dut.perceive(status(3.0, 2.9, true));
  dut.sample_at(10.0);
  ASSERT_EQ(dut.phase(), OperatorPhase::kAwaitFeedback);
  const double retreated = dut.history().back().time_s;
  EXPECT_NEAR(retreated, 3.2 + 1.0 + 2.0 + 1.0 + 0.5 + 1.0, kEps);
  // Feedback of older commands does not end it, however late it arrives.
  dut.perceive(force(10.0, retreated - 0.01, 0.0));
  dut.sample_at(10.5);
  EXPECT_EQ(dut.phase(), OperatorPhase::kAwaitFeedback);
  dut.perceive(status(10.6, retreated + 0.005, false));
  dut.sample_at(10.75);
  EXPECT_EQ(dut.phase(), OperatorPhase::kAwaitFeedback);
  dut.sample_at(10.81);
  EXPECT_EQ(dut.phase(), OperatorPhase::kDone);
  EXPECT_EQ(dut.outcome(), OperatorOutcome::kCompleted);
  EXPECT_EQ(dut.duration_s(), 10.81);
  EXPECT_TRUE(wrist(*dut.sample_at(20.0)).isApprox(Vector3d(0.2, 0.0, 0.2), 1e-12));
  EXPECT_EQ(dut.duration_s(), 10.81);
}

TEST(GloveOperatorSource, PerceptionsActInArrivalOrderAndStaleOnesAreRejected) {
  auto dut = make_dut();
  // Fed out of order: the 9 N from 3.0 arrives after the 12 N from 2.95.
  dut.perceive(force(3.1, 3.0, 9.0));
  dut.perceive(force(3.05, 2.95, 12.0));
  dut.sample_at(3.26);
  EXPECT_EQ(dut.phase(), OperatorPhase::kHold);
  EXPECT_NEAR(dut.history().back().time_s, 3.25, kEps);
  EXPECT_EQ(dut.perceived_force_n(), 12.0);
  dut.sample_at(3.31);
  EXPECT_EQ(dut.perceived_force_n(), 9.0);
  // A force from an older command than the one in effect is stale.
  dut.perceive(force(3.3, 2.9, 20.0));
  dut.perceive(status(3.3, 2.9, true));
  dut.perceive(status(3.31, 2.8, false));
  dut.sample_at(3.6);
  EXPECT_EQ(dut.perceived_force_n(), 9.0);
  EXPECT_EQ(dut.perceived_attached(), true);
  EXPECT_EQ(dut.rejects().count(RejectReason::kStale), 2U);
}

TEST(GloveOperatorSource, BadPerceptionsAreCountedAndBadTimesRefused) {
  auto dut = make_dut();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  dut.perceive(force(3.0, 2.9, nan));
  dut.perceive(force(3.0, 2.9, inf));
  dut.perceive(force(3.0, 2.9, -1.0));
  dut.sample_at(4.0);
  EXPECT_EQ(dut.phase(), OperatorPhase::kClose);
  EXPECT_FALSE(dut.perceived_force_n().has_value());
  EXPECT_EQ(dut.rejects().count(RejectReason::kNotANumber), 1U);
  EXPECT_EQ(dut.rejects().count(RejectReason::kInfinite), 1U);
  EXPECT_EQ(dut.rejects().count(RejectReason::kOutOfRange), 1U);
  EXPECT_EQ(dut.rejects().total(), 3U);
  EXPECT_THROW(dut.perceive(force(nan, 2.9, 1.0)), std::invalid_argument);
  EXPECT_THROW(dut.perceive(force(3.0, inf, 1.0)), std::invalid_argument);
  EXPECT_THROW(dut.sample_at(nan), std::invalid_argument);
  EXPECT_THROW(dut.sample_at(3.99), std::invalid_argument);
  EXPECT_NO_THROW(dut.sample_at(4.0));
}

TEST(GloveOperatorSource, ClosesBeyondOneByExtrapolatingTheJoints) {
  auto dut = make_dut(with("max_closure: 1.0", "max_closure: 1.5"));
  const GloveSample s = *dut.sample_at(kCloseStart + 8.0);  // closure 1.3
  EXPECT_NEAR(s.closure, 1.3, kEps);
  EXPECT_NEAR(s.joints[0].position_rad, 1.3, kEps);
  EXPECT_NEAR(s.joints[1].position_rad, 1.0 - 1.3 * 0.5, kEps);
  EXPECT_NE(dut.describe().find("close at 0.1/s from closure 0.5 to 10 N"), std::string::npos)
      << dut.describe();
}

}  // namespace
}  // namespace vdr::glove
