#include "conversions.hpp"

#include <vdr/service/common.hpp>

namespace vdr::grasp_service {
namespace {
msg::Segment to_msg(core::Segment s) { return static_cast<msg::Segment>(static_cast<int>(s)); }

void set_condition(msg::Condition& c, bool satisfied, double margin) {
  c.satisfied(satisfied);
  c.margin(margin);
}
}  // namespace

void to_contact_inputs(const msg::ContactForces& forces, std::vector<grasp::ContactInput>& out) {
  // Filled in place: elements and their strings' storage are kept.
  out.resize(forces.forces().size());
  std::size_t i = 0;
  for (const auto& f : forces.forces()) {
    grasp::ContactInput& c = out[i++];
    c.link.assign(f.link().c_str());
    c.object.assign(f.object().c_str());
    c.point_world = service::from_msg(f.point_world_m());
    c.normal_world = service::from_msg(f.normal_world());
    c.normal_force_n = f.normal_force_n();
    c.total_force_n = f.total_force_n();
    c.theta_rad = f.theta_rad();
    c.mu = f.mu();
    c.cone_satisfied = f.cone_satisfied();
  }
}

void to_grasp_status(const grasp::GraspOutput& o, const std::string& source_id,
                     const std::string& object, const msg::Header& header, msg::GraspStatus& out) {
  const auto& c = o.conditions;
  out.source_id(source_id);
  out.header(header);
  out.segment(to_msg(o.segment));
  // (a): the smallest of its three margins (count in contacts, plane in m,
  // spread in rad) is reported; docs/topics.md gives the units.
  const double plane_margin =
      std::min({c.plane.count_margin, c.plane.plane_margin_m, c.plane.spread_margin_rad});
  set_condition(out.coplanar_axis(), c.plane.satisfied, plane_margin);
  set_condition(out.force_balance(), c.balance.satisfied,
                c.balance.gate == grasp::BalanceGate::kCapacity ? c.balance.capacity_margin_n
                                                                : c.balance.literal_margin_n);
  set_condition(out.friction_cone(), c.friction.satisfied, c.friction.margin);
  out.force_closure(o.force_closure);
  out.epsilon_quality(o.epsilon);
  out.stable(o.stable);
  out.attached(o.attached);
  out.object(object);
  out.parent_frame(o.object.parent);
  out.contact_count(static_cast<std::uint32_t>(c.plane.contact_count));
}

void to_grasp_event(const grasp::GraspEvent& e, const std::string& source_id,
                    const std::string& object, const msg::Header& header, msg::GraspEvent& out) {
  out.source_id(source_id);
  out.header(header);
  switch (e.kind) {
    case grasp::EventKind::kSegmentChanged:
      out.kind(msg::EVENT_SEGMENT_CHANGED);
      break;
    case grasp::EventKind::kAttached:
      out.kind(msg::EVENT_ATTACHED);
      break;
    case grasp::EventKind::kDetached:
      out.kind(msg::EVENT_DETACHED);
      break;
    case grasp::EventKind::kObjectResting:
      out.kind(msg::EVENT_OBJECT_RESTING);
      break;
  }
  out.from_segment(to_msg(e.from));
  out.to_segment(to_msg(e.to));
  out.object(object);
  // The reason is bounded (string<160>); keep its start, which names the guard.
  service::assign_name(out.reason(), e.reason);
}

void to_object_state(const grasp::ObjectState& s, const std::string& source_id,
                     const std::string& object, const msg::Header& header, msg::ObjectState& out) {
  out.object_id(object);
  out.source_id(source_id);
  out.header(header);
  out.parent_frame(s.parent);
  service::to_msg(s.T_parent_object, out.T_parent_object());
  service::to_msg(s.T_world_object, out.T_world_object());
  service::to_msg(s.linear_velocity_world_mps, out.linear_velocity_mps());
  out.attached(s.attached);
  out.resting(s.resting);
}

}  // namespace vdr::grasp_service
