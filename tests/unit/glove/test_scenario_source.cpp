#include "test_support.hpp"

#include <vdr/glove/error.hpp>
#include <vdr/glove/scenario_source.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace vdr::glove {
namespace {

using core::Segment;
using test::error_of;

// move [0, 2), grasp [2, 3), translate [3, 4.5), release [4.5, 5].
constexpr const char* kScenario = R"(profile: minimum_jerk
hand:
  open: {thumb_a: 0.0, thumb_b: 0.1, index_a: 0.0, index_b: -0.2}
  closed: {thumb_a: 1.0, thumb_b: 0.5, index_a: 1.5, index_b: 0.8}
initial:
  wrist: {position_m: [0.0, 0.0, 0.3], rpy_rad: [0.0, 0.0, 0.0]}
  closure: 0.0
segments:
  - segment: move
    duration_s: 2.0
    wrist: {position_m: [0.1, 0.0, 0.2]}
  - segment: grasp
    duration_s: 1.0
    closure: 1.0
    closure_by_joint_prefix: {thumb: 0.5}
  - segment: translate
    duration_s: 1.5
    wrist: {position_m: [0.1, 0.1, 0.25], rpy_rad: [0.0, 0.0, 1.5707963267948966]}
  - segment: release
    duration_s: 0.5
    closure: 0.0
)";

double joint(const GloveSample& s, const std::string& name) {
  for (const auto& j : s.joints) {
    if (j.joint == name) return j.position_rad;
  }
  ADD_FAILURE() << "no joint " << name;
  return std::nan("");
}

// Largest absolute difference over wrist position, rotation entries, closure and joints.
double max_difference(const GloveSample& a, const GloveSample& b) {
  double d = (a.T_world_wrist.matrix() - b.T_world_wrist.matrix()).cwiseAbs().maxCoeff();
  d = std::max(d, std::abs(a.closure - b.closure));
  for (std::size_t i = 0; i < a.joints.size(); ++i) {
    d = std::max(d, std::abs(a.joints[i].position_rad - b.joints[i].position_rad));
  }
  return d;
}

TEST(GloveProfile, EndpointsAreExactAndMidpointIsHalf) {
  for (const Profile p : {Profile::kMinimumJerk, Profile::kSmoothstep}) {
    EXPECT_EQ(profile_value(p, 0.0), 0.0);
    EXPECT_EQ(profile_value(p, 1.0), 1.0);
    EXPECT_DOUBLE_EQ(profile_value(p, 0.5), 0.5);
    EXPECT_EQ(profile_value(p, -0.5), 0.0);
    EXPECT_EQ(profile_value(p, 1.5), 1.0);
    // Zero slope at both ends: a difference quotient over h is O(h).
    const double h = 1e-4;
    EXPECT_LT(profile_value(p, h) / h, 1e-3);
    EXPECT_LT((1.0 - profile_value(p, 1.0 - h)) / h, 1e-3);
  }
  // Minimum jerk has zero acceleration at the ends too: s(h) is O(h^3).
  EXPECT_NEAR(profile_value(Profile::kMinimumJerk, 0.01), 10e-6 - 15e-8 + 6e-10, 1e-15);
  EXPECT_NEAR(profile_value(Profile::kSmoothstep, 0.25), 3.0 / 16.0 - 2.0 / 64.0, 1e-15);
}

TEST(GloveScenarioSource, ReadsSegmentsAndTimes) {
  auto dut = ScenarioSource::from_yaml_string(kScenario, "s.yaml");
  EXPECT_DOUBLE_EQ(dut.duration_s(), 5.0);
  ASSERT_EQ(dut.segments().size(), 4U);
  EXPECT_EQ(dut.segments()[1].segment, Segment::kGrasp);
  EXPECT_DOUBLE_EQ(dut.segments()[2].start_s, 3.0);
  EXPECT_EQ(dut.profile(), Profile::kMinimumJerk);
  EXPECT_EQ(dut.rejects().total(), 0U);
  EXPECT_EQ(
      dut.describe(),
      "scenario s.yaml: 4 segments (move grasp translate release), 5 s, 4 joints, minimum_jerk");

  EXPECT_EQ(dut.segment_index_at(-1.0), 0U);
  EXPECT_EQ(dut.segment_index_at(0.0), 0U);
  EXPECT_EQ(dut.segment_index_at(1.999), 0U);
  EXPECT_EQ(dut.segment_index_at(2.0), 1U);
  EXPECT_EQ(dut.segment_index_at(3.2), 2U);
  EXPECT_EQ(dut.segment_index_at(4.5), 3U);
  EXPECT_EQ(dut.segment_index_at(5.0), 3U);
  EXPECT_EQ(dut.segment_index_at(99.0), 3U);

  EXPECT_EQ(dut.sample_at(0.5)->segment, Segment::kMove);
  EXPECT_EQ(dut.sample_at(2.5)->segment, Segment::kGrasp);
  EXPECT_EQ(dut.sample_at(3.0)->segment, Segment::kTranslate);
  EXPECT_EQ(dut.sample_at(4.9)->segment, Segment::kRelease);
  EXPECT_EQ(dut.sample_at(7.0)->segment, Segment::kRelease);
  EXPECT_THROW(dut.sample_at(std::nan("")), std::invalid_argument);
}

TEST(GloveScenarioSource, SegmentEndsReachTheirTargetsExactly) {
  auto dut = ScenarioSource::from_yaml_string(kScenario, "s.yaml");
  const auto start = dut.sample_at(0.0);
  ASSERT_TRUE(start);
  EXPECT_EQ(start->T_world_wrist.translation(), Eigen::Vector3d(0.0, 0.0, 0.3));
  EXPECT_EQ(start->closure, 0.0);
  EXPECT_EQ(joint(*start, "index_b"), -0.2);

  const auto after_move = dut.sample_at(2.0);
  EXPECT_EQ(after_move->T_world_wrist.translation(), Eigen::Vector3d(0.1, 0.0, 0.2));
  EXPECT_EQ(after_move->closure, 0.0);

  // Grasp: index joints to closed, thumb joints to 0.5 closure, wrist kept.
  const auto after_grasp = dut.sample_at(3.0);
  EXPECT_EQ(after_grasp->T_world_wrist.translation(), Eigen::Vector3d(0.1, 0.0, 0.2));
  EXPECT_EQ(after_grasp->closure, 1.0);
  EXPECT_EQ(joint(*after_grasp, "index_a"), 1.5);
  EXPECT_EQ(joint(*after_grasp, "index_b"), 0.8);
  EXPECT_EQ(joint(*after_grasp, "thumb_a"), 0.5);
  EXPECT_DOUBLE_EQ(joint(*after_grasp, "thumb_b"), 0.3);

  // Translate keeps every closure, turns the wrist 90 degrees about z.
  const auto after_translate = dut.sample_at(4.5);
  EXPECT_EQ(after_translate->T_world_wrist.translation(), Eigen::Vector3d(0.1, 0.1, 0.25));
  EXPECT_TRUE(after_translate->T_world_wrist.rotation().isApprox(
      Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_EQ(joint(*after_translate, "thumb_a"), 0.5);
  EXPECT_EQ(joint(*after_translate, "index_a"), 1.5);

  // Release: closure 0 applies to every joint, the thumb too.
  const auto end = dut.sample_at(5.0);
  EXPECT_EQ(end->closure, 0.0);
  EXPECT_EQ(joint(*end, "thumb_a"), 0.0);
  EXPECT_EQ(joint(*end, "thumb_b"), 0.1);
  EXPECT_EQ(joint(*end, "index_a"), 0.0);
  EXPECT_EQ(joint(*end, "index_b"), -0.2);
  EXPECT_DOUBLE_EQ(end->time_s, 5.0);
  EXPECT_DOUBLE_EQ(dut.sample_at(6.0)->time_s, 5.0);
}

TEST(GloveScenarioSource, MidSegmentFollowsTheProfile) {
  auto dut = ScenarioSource::from_yaml_string(kScenario, "s.yaml");
  // Half-way through move: s = 0.5.
  const auto s = dut.sample_at(1.0);
  EXPECT_TRUE(s->T_world_wrist.translation().isApprox(Eigen::Vector3d(0.05, 0.0, 0.25), 1e-12));
  // A quarter into grasp: s = minimum jerk(0.25); index_a = 1.5 s.
  const double sq = profile_value(Profile::kMinimumJerk, 0.25);
  const auto g = dut.sample_at(2.25);
  EXPECT_NEAR(g->closure, sq, 1e-12);
  EXPECT_NEAR(joint(*g, "index_a"), 1.5 * sq, 1e-12);
  EXPECT_NEAR(joint(*g, "thumb_a"), 0.5 * sq, 1e-12);
  // Half-way through translate: 45 degrees.
  const auto t = dut.sample_at(3.75);
  EXPECT_NEAR(Eigen::AngleAxisd(t->T_world_wrist.rotation()).angle(), M_PI / 4.0, 1e-12);
}

TEST(GloveScenarioSource, ContinuousAndAtRestAtSegmentBoundaries) {
  auto dut = ScenarioSource::from_yaml_string(kScenario, "s.yaml");
  for (const double boundary : {2.0, 3.0, 4.5}) {
    const auto at = dut.sample_at(boundary);
    const auto before = dut.sample_at(boundary - 1e-9);
    const auto later = dut.sample_at(boundary + 1e-3);
    ASSERT_TRUE(at && before && later);
    EXPECT_LT(max_difference(*at, *before), 1e-9) << "at t = " << boundary;
    // At rest: over 1 ms the state moves by O(1 ms^3), far below 1 ms x speed.
    EXPECT_LT(max_difference(*at, *later), 1e-6) << "at t = " << boundary;
  }
}

TEST(GloveScenarioSource, SmoothstepProfileIsSelectable) {
  const std::string yaml = std::string(kScenario).replace(
      0, std::string("profile: minimum_jerk").size(), "profile: smoothstep");
  auto dut = ScenarioSource::from_yaml_string(yaml, "s.yaml");
  EXPECT_EQ(dut.profile(), Profile::kSmoothstep);
  const auto g = dut.sample_at(2.25);
  EXPECT_NEAR(g->closure, profile_value(Profile::kSmoothstep, 0.25), 1e-12);
}

std::string scenario_error(const std::string& segments_yaml) {
  const std::string yaml = std::string(R"(hand:
  open: {thumb_a: 0.0, index_a: 0.0}
  closed: {thumb_a: 1.0, index_a: 1.5}
initial:
  wrist: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]}
  closure: 0.0
segments:
)") + segments_yaml;
  return error_of([&] { ScenarioSource::from_yaml_string(yaml, "bad.yaml"); });
}

// A duration of 1e300 s made the glove publish nothing and exit 0 (its tick
// count overflowed): durations are bounded by common/cli's 10^7 s.
TEST(GloveScenarioSource, DurationsBeyondTenMillionSecondsAreRefused) {
  EXPECT_EQ(scenario_error("  - {segment: move, duration_s: 1e300}\n"),
            "bad.yaml:8:33: segments[0].duration_s: duration 1e+300 s is beyond 1e+07 s, the "
            "longest a scripted source may last");
  EXPECT_EQ(scenario_error("  - {segment: move, duration_s: 6e6}\n"
                           "  - {segment: grasp, duration_s: 6e6}\n"),
            "bad.yaml:9:34: segments[1].duration_s: the segments up to this one last 1.2e+07 s, "
            "beyond 1e+07 s, the longest a scripted source may last");
}

TEST(GloveScenarioSource, ValidationErrorsNameFileLineAndKey) {
  EXPECT_EQ(scenario_error("  - {segment: grab, duration_s: 1}\n"),
            "bad.yaml:8:15: segments[0].segment: unknown segment 'grab' (expected one of move, "
            "approach, grasp, translate, place, release)");
  EXPECT_EQ(scenario_error("  - {segment: idle, duration_s: 1}\n"),
            "bad.yaml:8:15: segments[0].segment: unknown segment 'idle' (expected one of move, "
            "approach, grasp, translate, place, release)");
  EXPECT_EQ(scenario_error(
                "  - {segment: move, duration_s: 1}\n  - {segment: grasp, duration_s: -0.5}\n"),
            "bad.yaml:9:34: segments[1].duration_s: duration -0.5 s must be > 0");
  EXPECT_EQ(scenario_error("  - {segment: move, duration_s: 0}\n"),
            "bad.yaml:8:33: segments[0].duration_s: duration 0 s must be > 0");
  EXPECT_EQ(scenario_error("  - {segment: grasp, duration_s: 1, closure: 1.5}\n"),
            "bad.yaml:8:46: segments[0].closure: closure 1.5 outside [0, 1]");
  EXPECT_EQ(scenario_error("  - {segment: grasp, duration_s: 1, closur: 0.5}\n"),
            "bad.yaml:8:37: segments[0]: unknown key 'closur' (expected one of: segment, "
            "duration_s, wrist, closure, closure_by_joint_prefix)");
  EXPECT_EQ(scenario_error(
                "  - {segment: grasp, duration_s: 1, closure_by_joint_prefix: {pinky: 0.5}}\n"),
            "bad.yaml:8:63: segments[0].closure_by_joint_prefix: prefix 'pinky' matches no joint "
            "of hand.open");
  EXPECT_EQ(scenario_error("  - {segment: move, duration_s: 1, wrist: {position_m: [1, 2]}}\n"),
            "bad.yaml:8:56: segments[0].wrist.position_m: expected a list of 3 numbers, got 2 "
            "entries");
  EXPECT_EQ(scenario_error("  - {segment: move, duration_s: 1, wrist: {}}\n"),
            "bad.yaml:8:43: segments[0].wrist: give position_m, rpy_rad or both (omit wrist to "
            "keep the previous pose)");
  EXPECT_EQ(scenario_error("  - {segment: move}\n"),
            "bad.yaml:8:5: segments[0]: missing key 'duration_s'");
  EXPECT_EQ(scenario_error("  []\n"), "bad.yaml:8:3: segments: at least one segment is required");
}

TEST(GloveScenarioSource, HandAndInitialAreValidated) {
  const auto error = [](const std::string& yaml) {
    return error_of([&] { ScenarioSource::from_yaml_string(yaml, "bad.yaml"); });
  };
  const std::string tail =
      "initial: {wrist: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]}, closure: 0}\n"
      "segments: [{segment: move, duration_s: 1}]\n";
  EXPECT_EQ(error("hand: {open: {a: 0, b: 0}, closed: {a: 1}}\n" + tail),
            "bad.yaml:1:36: hand.closed: joint 'b' of hand.open is missing");
  EXPECT_EQ(error("hand: {open: {a: 0}, closed: {a: 1, c: 2}}\n" + tail),
            "bad.yaml:1:37: hand.closed.c: joint is not in hand.open");
  EXPECT_EQ(error("hand: {open: {a: 0}, closed: {a: 1}}\n"
                  "initial: {wrist: {position_m: [0, 0, 0]}, closure: 0}\n"
                  "segments: [{segment: move, duration_s: 1}]\n"),
            "bad.yaml:2:18: initial.wrist: missing key 'rpy_rad'");
  EXPECT_EQ(error("hand: {open: {a: 0}, closed: {a: 1}}\n"
                  "initial: {wrist: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]}, closure: -0.1}\n"
                  "segments: [{segment: move, duration_s: 1}]\n"),
            "bad.yaml:2:72: initial.closure: closure -0.1 outside [0, 1]");
  EXPECT_EQ(
      error("profile: cubic\nhand: {open: {a: 0}, closed: {a: 1}}\n" + tail),
      "bad.yaml:1:10: profile: unknown profile 'cubic' (expected minimum_jerk or smoothstep)");
  EXPECT_EQ(error("hand: {open: {a: 0}, closed: {a: 1}}\n" + tail + "extra: 1\n"),
            "bad.yaml:4:1: document: unknown key 'extra' (expected one of: profile, hand, initial, "
            "segments)");
  const std::string missing =
      error_of([] { ScenarioSource::from_yaml_file("/nonexistent/s.yaml"); });
  EXPECT_EQ(missing.rfind("/nonexistent/s.yaml: cannot read", 0), 0U) << missing;
}

TEST(GloveScenarioSource, LongestPrefixWins) {
  auto dut = ScenarioSource::from_yaml_string(R"(hand:
  open: {thumb_cmc: 0.0, thumb_ip: 0.0, index_pip: 0.0}
  closed: {thumb_cmc: 1.0, thumb_ip: 1.0, index_pip: 1.0}
initial: {wrist: {position_m: [0, 0, 0], rpy_rad: [0, 0, 0]}, closure: 0.1}
segments:
  - segment: grasp
    duration_s: 1
    closure_by_joint_prefix: {thumb: 0.6, thumb_ip: 0.9}
)",
                                              "prefix.yaml");
  const auto end = dut.sample_at(1.0);
  EXPECT_DOUBLE_EQ(joint(*end, "thumb_cmc"), 0.6);
  EXPECT_DOUBLE_EQ(joint(*end, "thumb_ip"), 0.9);
  // No segment closure: the index keeps the initial 0.1, and so does the
  // commanded closure.
  EXPECT_DOUBLE_EQ(joint(*end, "index_pip"), 0.1);
  EXPECT_DOUBLE_EQ(end->closure, 0.1);
}

}  // namespace
}  // namespace vdr::glove
