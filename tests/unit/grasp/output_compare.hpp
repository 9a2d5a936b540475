#pragma once
// Compares the outputs of two GraspControllers fed the same inputs, one
// building the wrench-space hull every cycle (the reference) and one reusing
// it (wrench.reuse_hull): every field must be equal, except that a reused
// hull may report the epsilon and facet count of the cycle that built it.
// Then its epsilon lies within GraspQuality::wrench_change (<= the tolerance)
// of the reference's: the support function of a hull moves by at most the
// largest move of a wrench, and epsilon is the minimum of the support
// function over unit directions. kQhullRoundOff allows for Qhull's own
// round-off in the two facet planes compared (both 1e-15 at a wrench scale of 1).

#include <vdr/grasp/grasp_controller.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace vdr::grasp::test {

constexpr double kQhullRoundOff = 1e-12;

// Adds a failure naming `where` and the field for every difference; returns
// whether there was none.
inline bool same_output(const GraspOutput& ref, const GraspOutput& out, double tolerance,
                        const std::string& where) {
  bool same = true;
  const auto check = [&](bool equal, const char* field) {
    if (!equal) {
      same = false;
      ADD_FAILURE() << where << ": " << field << " differs";
    }
  };
  check(ref.time_s == out.time_s, "time_s");
  check(ref.segment == out.segment, "segment");
  const ConditionReport& a = ref.conditions;
  const ConditionReport& b = out.conditions;
  check(a.plane.contact_count == b.plane.contact_count, "plane.contact_count");
  check(a.plane.count_margin == b.plane.count_margin, "plane.count_margin");
  check(a.plane.plane_normal_world == b.plane.plane_normal_world, "plane.plane_normal_world");
  check(a.plane.max_distance_m == b.plane.max_distance_m, "plane.max_distance_m");
  check(a.plane.plane_margin_m == b.plane.plane_margin_m, "plane.plane_margin_m");
  check(a.plane.spread_rad == b.plane.spread_rad, "plane.spread_rad");
  check(a.plane.spread_margin_rad == b.plane.spread_margin_rad, "plane.spread_margin_rad");
  check(a.plane.satisfied == b.plane.satisfied, "plane.satisfied");
  check(a.balance.external_force_world_n == b.balance.external_force_world_n,
        "balance.external_force_world_n");
  check(a.balance.sum_total_force_n == b.balance.sum_total_force_n, "balance.sum_total_force_n");
  check(a.balance.literal_margin_n == b.balance.literal_margin_n, "balance.literal_margin_n");
  check(a.balance.literal_satisfied == b.balance.literal_satisfied, "balance.literal_satisfied");
  check(a.balance.capacity_n == b.balance.capacity_n, "balance.capacity_n");
  check(a.balance.capacity_margin_n == b.balance.capacity_margin_n, "balance.capacity_margin_n");
  check(a.balance.capacity_satisfied == b.balance.capacity_satisfied, "balance.capacity_satisfied");
  check(a.balance.gate == b.balance.gate, "balance.gate");
  check(a.balance.satisfied == b.balance.satisfied, "balance.satisfied");
  check(a.friction.margin == b.friction.margin, "friction.margin");
  check(a.friction.worst_link == b.friction.worst_link, "friction.worst_link");
  check(a.friction.reported_violations == b.friction.reported_violations,
        "friction.reported_violations");
  check(a.friction.satisfied == b.friction.satisfied, "friction.satisfied");
  check(a.quality.force_closure == b.quality.force_closure, "quality.force_closure");
  check(a.quality.wrench_rank == b.quality.wrench_rank, "quality.wrench_rank");
  check(a.quality.note == b.quality.note, "quality.note");
  check(!a.quality.reused, "quality.reused of the reference");
  if (b.quality.reused) {
    check(b.quality.wrench_change <= tolerance, "quality.wrench_change above the tolerance");
    check(
        std::abs(a.quality.epsilon - b.quality.epsilon) <= b.quality.wrench_change + kQhullRoundOff,
        "quality.epsilon (beyond wrench_change)");
    if (b.quality.wrench_change == 0.0) {
      check(a.quality.epsilon == b.quality.epsilon, "quality.epsilon (identical wrenches)");
      check(a.quality.facet_count == b.quality.facet_count,
            "quality.facet_count (identical wrenches)");
    }
  } else {
    check(b.quality.wrench_change == 0.0, "quality.wrench_change of a rebuilt hull");
    check(a.quality.epsilon == b.quality.epsilon, "quality.epsilon");
    check(a.quality.facet_count == b.quality.facet_count, "quality.facet_count");
  }
  check(a.all_satisfied == b.all_satisfied, "all_satisfied");
  check(a.gate_count == b.gate_count, "gate_count");
  for (std::size_t i = 0; i < a.gate_count && i < b.gate_count; ++i) {
    check(a.gates[i].name == b.gates[i].name, "gates[].name");
    check(a.gates[i].margin == b.gates[i].margin, "gates[].margin");
    check(a.gates[i].unit == b.gates[i].unit, "gates[].unit");
    check(a.gates[i].hysteresis == b.gates[i].hysteresis, "gates[].hysteresis");
  }
  check(ref.force_closure == out.force_closure, "force_closure");
  check(out.epsilon == b.quality.epsilon, "epsilon (= conditions.quality.epsilon)");
  check(ref.stable == out.stable, "stable");
  check(ref.stable_state_for_s == out.stable_state_for_s, "stable_state_for_s");
  check(ref.attached == out.attached, "attached");
  check(ref.object.parent == out.object.parent, "object.parent");
  check(ref.object.T_parent_object.matrix() == out.object.T_parent_object.matrix(),
        "object.T_parent_object");
  check(ref.object.T_world_object.matrix() == out.object.T_world_object.matrix(),
        "object.T_world_object");
  check(ref.object.linear_velocity_world_mps == out.object.linear_velocity_world_mps,
        "object.linear_velocity_world_mps");
  check(ref.object.attached == out.object.attached, "object.attached");
  check(ref.object.resting == out.object.resting, "object.resting");
  check(ref.object.bottom_gap_m == out.object.bottom_gap_m, "object.bottom_gap_m");
  check(ref.palm_distance_m == out.palm_distance_m, "palm_distance_m");
  check(ref.events.size() == out.events.size(), "events.size()");
  for (std::size_t i = 0; i < ref.events.size() && i < out.events.size(); ++i) {
    check(ref.events[i].time_s == out.events[i].time_s, "events[].time_s");
    check(ref.events[i].from == out.events[i].from, "events[].from");
    check(ref.events[i].to == out.events[i].to, "events[].to");
    check(ref.events[i].kind == out.events[i].kind, "events[].kind");
    check(ref.events[i].reason == out.events[i].reason, "events[].reason");
  }
  return same;
}

}  // namespace vdr::grasp::test
