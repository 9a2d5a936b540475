// compute_metrics() on hand-made recordings whose figures are known.

#include <vdr/experiment/metrics.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace vdr::experiment {
namespace {

constexpr std::int64_t kT0 = 1'800'000'000'000'000'000LL;  // a source stamp, ns
constexpr std::int64_t kPeriodNs = 10'000'000;             // 100 Hz

std::int64_t stamp(std::uint64_t sequence) {
  return kT0 + static_cast<std::int64_t>(sequence) * kPeriodNs;
}

// Fingertips close on the object from sample 10 on: the thumb's overlap grows
// 0.1 mm per sample up to 1.5 mm (sample 25), the index touches at 15 and
// grows 0.1 mm per sample up to 1.0 mm (24). Force: 10 N per mm summed over
// both. The target of 15 N is first reached at sample 20 (thumb 1.0 mm, index
// 0.5 mm). Attached at 30, detached at 60; the object starts at (0, 0, 0.06)
// and ends 0.1 m along +x, at rest under the world.
RunRecording grasp_recording() {
  RunRecording r;
  for (std::uint64_t s = 1; s <= 80; ++s) {
    ContactRecord c;
    c.sequence = s;
    c.stamp_ns = stamp(s);
    const double thumb_mm =
        s >= 10 && s < 60 ? std::min(1.5, 0.1 * static_cast<double>(s - 10)) : 0.0;
    const double index_mm =
        s >= 15 && s < 60 ? std::min(1.0, 0.1 * static_cast<double>(s - 14)) : 0.0;
    if (s >= 10 && s < 60) c.tips.push_back({"thumb_tip", thumb_mm * 1e-3});
    if (s >= 15 && s < 60) c.tips.push_back({"index_tip", index_mm * 1e-3});
    r.contacts.push_back(c);
    r.forces.push_back({s, stamp(s), 10.0 * (thumb_mm + index_mm)});
  }
  r.events.push_back({12, stamp(12), EventKind::kSegmentChanged});
  r.events.push_back({30, stamp(30), EventKind::kAttached});
  r.events.push_back({60, stamp(60), EventKind::kDetached});
  r.events.push_back({61, stamp(61), EventKind::kObjectResting});
  r.objects.push_back({0, Eigen::Vector3d(0, 0, 0.06), "world", false, true});
  r.objects.push_back({40, Eigen::Vector3d(0.05, 0, 0.09), "palm", true, false});
  r.objects.push_back({80, Eigen::Vector3d(0.1, 0, 0.06), "world", false, true});
  return r;
}

RunTask task() {
  RunTask t;
  t.target_force_n = 15.0;
  t.commanded_displacement_m = Eigen::Vector3d(0.1, 0.0, 0.0);
  t.displacement_tolerance_m = 0.002;
  return t;
}

TEST(ExperimentMetrics, FiguresOfAGraspAndCarry) {
  const RunMetrics m = compute_metrics(grasp_recording(), task());
  // Peak: thumb 1.5 + index 1.0 mm = 25 N.
  EXPECT_NEAR(m.peak_force_n, 25.0, 1e-9);
  EXPECT_NEAR(m.force_overshoot_n, 10.0, 1e-9);
  EXPECT_NEAR(m.max_depth_m, 1.5e-3, 1e-12);
  // At sample 20: thumb 1.0, index 0.6 mm (deepest 1.0); afterwards the thumb
  // goes 0.5 mm deeper, the index 0.4 mm.
  EXPECT_NEAR(m.depth_at_target_m, 1.0e-3, 1e-12);
  EXPECT_NEAR(m.penetration_overshoot_m, 0.5e-3, 1e-12);
  // First fingertip contact at 10, attached at 30: 20 samples.
  EXPECT_NEAR(m.time_to_stable_s, 0.2, 1e-9);
  ASSERT_TRUE(m.first_contact_stamp_ns.has_value());
  EXPECT_EQ(*m.first_contact_stamp_ns, stamp(10));
  EXPECT_EQ(m.attach_count, 1);
  EXPECT_EQ(m.detach_count, 1);
  EXPECT_EQ(m.spurious_transitions, 0);
  EXPECT_TRUE(m.object_resting);
  EXPECT_TRUE(m.object_under_world);
  EXPECT_TRUE(m.displacement_m.isApprox(Eigen::Vector3d(0.1, 0, 0), 1e-12));
  EXPECT_NEAR(m.displacement_error_m, 0.0, 1e-12);
  EXPECT_TRUE(m.success) << m.failure;
  EXPECT_EQ(m.failure, "");
}

TEST(ExperimentMetrics, ArrivalOrderDoesNotMatter) {
  RunRecording r = grasp_recording();
  std::reverse(r.forces.begin(), r.forces.end());
  std::reverse(r.contacts.begin(), r.contacts.end());
  std::reverse(r.events.begin(), r.events.end());
  std::swap(r.objects.front(), r.objects.back());
  const RunMetrics m = compute_metrics(r, task());
  EXPECT_NEAR(m.depth_at_target_m, 1.0e-3, 1e-12);
  EXPECT_NEAR(m.penetration_overshoot_m, 0.5e-3, 1e-12);
  EXPECT_NEAR(m.time_to_stable_s, 0.2, 1e-9);
  EXPECT_TRUE(m.success) << m.failure;
}

TEST(ExperimentMetrics, AFingertipTouchingOnlyAfterTheTargetCountsWholly) {
  RunRecording r = grasp_recording();
  // A middle tip that touches at 40, 2 mm deep, after the target at 20.
  for (auto& c : r.contacts) {
    if (c.sequence == 40) c.tips.push_back({"middle_tip", 2.0e-3});
  }
  const RunMetrics m = compute_metrics(r, task());
  EXPECT_NEAR(m.penetration_overshoot_m, 2.0e-3, 1e-12);
  EXPECT_NEAR(m.max_depth_m, 2.0e-3, 1e-12);
}

TEST(ExperimentMetrics, TheContactSetBeforeAMissingOneStandsIn) {
  RunRecording r = grasp_recording();
  r.contacts.erase(r.contacts.begin() + 19);  // sample 20
  const RunMetrics m = compute_metrics(r, task());
  // Sample 19: thumb 0.9 mm, index 0.5 mm.
  EXPECT_NEAR(m.depth_at_target_m, 0.9e-3, 1e-12);
  EXPECT_NEAR(m.penetration_overshoot_m, 0.6e-3, 1e-12);
}

TEST(ExperimentMetrics, NoAttachNoStableGraspNoSuccess) {
  RunRecording r = grasp_recording();
  r.events.clear();
  r.objects.resize(1);  // never moved
  const RunMetrics m = compute_metrics(r, task());
  EXPECT_TRUE(std::isnan(m.time_to_stable_s));
  EXPECT_EQ(m.attach_count, 0);
  EXPECT_EQ(m.spurious_transitions, 0);
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.failure, "attached 0 times (expected once)");
  EXPECT_NEAR(m.displacement_error_m, 0.1, 1e-12);
}

TEST(ExperimentMetrics, ATargetNeverReachedLeavesThePenetrationFiguresOpen) {
  RunTask t = task();
  t.target_force_n = 30.0;
  const RunMetrics m = compute_metrics(grasp_recording(), t);
  EXPECT_NEAR(m.force_overshoot_n, -5.0, 1e-9);
  EXPECT_TRUE(std::isnan(m.depth_at_target_m));
  EXPECT_TRUE(std::isnan(m.penetration_overshoot_m));
  EXPECT_NEAR(m.max_depth_m, 1.5e-3, 1e-12);
}

TEST(ExperimentMetrics, SpuriousTransitionsAndTheirFailure) {
  RunRecording r = grasp_recording();
  r.events.push_back({62, stamp(62), EventKind::kAttached});
  r.events.push_back({70, stamp(70), EventKind::kDetached});
  r.events.push_back({72, stamp(72), EventKind::kAttached});
  const RunMetrics m = compute_metrics(r, task());
  EXPECT_EQ(m.attach_count, 3);
  EXPECT_EQ(m.detach_count, 2);
  EXPECT_EQ(m.spurious_transitions, 3);
  EXPECT_NEAR(m.time_to_stable_s, 0.2, 1e-9);  // the first attach
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.failure, "attached 3 times (expected once)");
}

TEST(ExperimentMetrics, WhereTheObjectEndsDecidesSuccess) {
  {
    RunRecording r = grasp_recording();
    r.objects.back().position_m.x() = 0.103;  // 3 mm beyond the commanded 0.1 m
    const RunMetrics m = compute_metrics(r, task());
    EXPECT_NEAR(m.displacement_error_m, 0.003, 1e-12);
    EXPECT_FALSE(m.success);
    EXPECT_EQ(m.failure, "the object ends 3 mm from the commanded displacement (tolerance 2 mm)");
  }
  {
    RunRecording r = grasp_recording();
    r.objects.back().position_m.z() = 0.0615;  // 1.5 mm up: within the tolerance
    EXPECT_TRUE(compute_metrics(r, task()).success);
  }
  {
    RunRecording r = grasp_recording();
    r.objects.back() = {80, Eigen::Vector3d(0.1, 0, 0.1), "palm", true, false};
    const RunMetrics m = compute_metrics(r, task());
    EXPECT_FALSE(m.object_under_world);
    EXPECT_EQ(m.failure, "the object ends attached to palm");
  }
  {
    RunRecording r = grasp_recording();
    r.objects.back().resting = false;
    EXPECT_EQ(compute_metrics(r, task()).failure, "the object does not end at rest");
  }
}

TEST(ExperimentMetrics, AnEmptyRecordingHasNoFiguresAndFails) {
  const RunMetrics m = compute_metrics(RunRecording{}, task());
  EXPECT_TRUE(std::isnan(m.peak_force_n));
  EXPECT_TRUE(std::isnan(m.force_overshoot_n));
  EXPECT_TRUE(std::isnan(m.max_depth_m));
  EXPECT_TRUE(std::isnan(m.time_to_stable_s));
  EXPECT_TRUE(std::isnan(m.displacement_error_m));
  EXPECT_FALSE(m.first_contact_stamp_ns.has_value());
  EXPECT_FALSE(m.success);
  EXPECT_EQ(m.failure, "no ObjectState recorded");
}

TEST(ExperimentMetrics, RefusesANonsenseTask) {
  RunTask t = task();
  t.target_force_n = 0.0;
  EXPECT_THROW(compute_metrics(RunRecording{}, t), std::invalid_argument);
  t.target_force_n = std::nan("");
  EXPECT_THROW(compute_metrics(RunRecording{}, t), std::invalid_argument);
  t = task();
  t.displacement_tolerance_m = -1e-3;
  EXPECT_THROW(compute_metrics(RunRecording{}, t), std::invalid_argument);
}

}  // namespace
}  // namespace vdr::experiment
