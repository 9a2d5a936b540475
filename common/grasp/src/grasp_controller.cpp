#include <vdr/grasp/grasp_controller.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

namespace vdr::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Durations are differences of timestamps: 10 cycles of 0.01 s may add up to
// 0.0999999999 s. Hold times are met within this, s.
constexpr double kTimeSlackS = 1e-9;

std::string num(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

std::string seconds(double value) { return num(value) + " s"; }
std::string metres(double value) { return num(value) + " m"; }

[[noreturn]] void fail_contact(std::size_t index, const ContactInput& contact,
                               std::string_view field, const std::string& problem) {
  throw InputError("contact " + std::to_string(index) + " (" + contact.link + "/" + contact.object +
                   "): " + std::string{field} + " " + problem);
}

void check_contact(std::size_t index, const ContactInput& c) {
  if (c.link.empty()) fail_contact(index, c, "link", "must not be empty");
  if (c.object.empty()) fail_contact(index, c, "object", "must not be empty");
  if (!c.point_world.allFinite()) fail_contact(index, c, "point_world", "must be finite");
  if (!c.normal_world.allFinite()) fail_contact(index, c, "normal_world", "must be finite");
  const double norm = c.normal_world.norm();
  if (std::abs(norm - 1.0) > 1e-6) {
    fail_contact(index, c, "normal_world", "must be a unit vector, norm " + num(norm));
  }
  if (!std::isfinite(c.normal_force_n) || c.normal_force_n < 0.0) {
    fail_contact(index, c, "normal_force_n",
                 "must be a finite number >= 0, got " + num(c.normal_force_n));
  }
  if (!std::isfinite(c.total_force_n) || c.total_force_n < 0.0) {
    fail_contact(index, c, "total_force_n",
                 "must be a finite number >= 0, got " + num(c.total_force_n));
  }
  if (!std::isfinite(c.theta_rad) || c.theta_rad < 0.0 || !(c.theta_rad < kPi / 2.0)) {
    fail_contact(index, c, "theta_rad", "must lie in [0, pi/2), got " + num(c.theta_rad));
  }
  if (c.mu && (!std::isfinite(*c.mu) || *c.mu < 0.0)) {
    fail_contact(index, c, "mu", "must be a finite number >= 0, got " + num(*c.mu));
  }
}

}  // namespace

GraspController::GraspController(const Parameters& parameters, ObjectModel model,
                                 const Eigen::Isometry3d& T_world_object)
    : parameters_(parameters),
      evaluator_(parameters, model),
      frame_(std::move(model), T_world_object, parameters.gravity_mps2) {}

void GraspController::reset(const Eigen::Isometry3d& T_world_object) {
  ObjectFrame frame(frame_.model(), T_world_object, parameters_.gravity_mps2);
  frame_ = std::move(frame);
  stability_ = StabilityFilter{};
  segment_ = core::Segment::kIdle;
  last_time_s_ = 0.0;
  last_contact_time_s_ = 0.0;
  approach_armed_ = true;
  lifted_ = false;
  output_ = GraspOutput{};
}

GraspController::Checkpoint GraspController::checkpoint() const {
  Checkpoint c;
  c.segment = segment_;
  c.last_time_s = last_time_s_;
  c.last_contact_time_s = last_contact_time_s_;
  c.approach_armed = approach_armed_;
  c.lifted = lifted_;
  c.stability = stability_.snapshot();
  c.frame = frame_.snapshot();
  return c;
}

void GraspController::resume(const Checkpoint& c) {
  if (static_cast<int>(c.segment) < 0 || c.segment > core::Segment::kRelease) {
    throw InputError("segment: " + std::to_string(static_cast<int>(c.segment)) +
                     " is not a segment");
  }
  if (!std::isfinite(c.last_time_s) || !std::isfinite(c.last_contact_time_s) ||
      !std::isfinite(c.stability.since_s)) {
    throw InputError("last_time_s, last_contact_time_s, stability.since_s: must be finite");
  }
  const bool carrying =
      c.segment == core::Segment::kTranslate || c.segment == core::Segment::kPlace;
  if (carrying != c.frame.attached) {
    throw InputError(std::string("frame.attached: ") + (c.frame.attached ? "true" : "false") +
                     " in segment " + std::string(core::to_string(c.segment)) +
                     " (the object is attached exactly in translate and place)");
  }
  if (c.frame.attached && c.frame.parent != parameters_.palm_link) {
    throw InputError("frame.parent: '" + c.frame.parent + "' is not the palm link '" +
                     parameters_.palm_link + "'");
  }
  ObjectFrame frame = frame_;
  frame.restore(c.frame);  // throws before anything changed
  frame_ = std::move(frame);
  segment_ = c.segment;
  last_time_s_ = c.last_time_s;
  last_contact_time_s_ = c.last_contact_time_s;
  approach_armed_ = c.approach_armed;
  lifted_ = c.lifted;
  stability_ = StabilityFilter(c.stability);
  output_ = GraspOutput{};
}

void GraspController::validate_inputs(double time_s, const std::vector<ContactInput>& contacts,
                                      const Eigen::Isometry3d& T_world_palm,
                                      const SupportState& support) const {
  if (!std::isfinite(time_s)) throw InputError("time_s: must be finite, got " + num(time_s));
  if (segment_ != core::Segment::kIdle && time_s < last_time_s_) {
    throw InputError("time_s: " + seconds(time_s) + " is before the previous cycle's " +
                     seconds(last_time_s_));
  }
  if (!T_world_palm.matrix().allFinite()) throw InputError("T_world_palm: non-finite entry");
  const Eigen::Matrix3d R = T_world_palm.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0.0) {
    throw InputError("T_world_palm: rotation is not orthonormal and right-handed");
  }
  if (!std::isfinite(support.top_z_m)) {
    throw InputError("support.top_z_m: must be finite, got " + num(support.top_z_m));
  }
  for (std::size_t i = 0; i < contacts.size(); ++i) check_contact(i, contacts[i]);
}

const GraspOutput& GraspController::update(double time_s, const std::vector<ContactInput>& contacts,
                                           const Eigen::Isometry3d& T_world_palm,
                                           const SupportState& support) {
  validate_inputs(time_s, contacts, T_world_palm, support);
  output_.events.clear();
  if (segment_ == core::Segment::kIdle) last_contact_time_s_ = time_s;

  // The object moves first (with the palm, or under gravity), so that the
  // conditions see the pose the contacts were computed against.
  if (frame_.attached()) {
    frame_.follow(T_world_palm, time_s);
  } else if (const auto landing = frame_.step(time_s, support)) {
    add_landing_event(time_s, *landing, support);
  }

  const ConditionReport& report = evaluator_.evaluate(contacts, frame_.T_world_object());
  stability_.update(time_s, report);
  if (report.plane.contact_count > 0) last_contact_time_s_ = time_s;

  step_segment(time_s, T_world_palm, support);
  last_time_s_ = time_s;

  output_.time_s = time_s;
  output_.segment = segment_;
  output_.conditions = report;
  output_.force_closure = report.quality.force_closure;
  output_.epsilon = report.quality.epsilon;
  output_.stable = stability_.stable();
  output_.stable_state_for_s = stability_.held_for_s(time_s);
  output_.attached = frame_.attached();
  output_.object = frame_.state(support);
  return output_;
}

void GraspController::step_segment(double time_s, const Eigen::Isometry3d& T_world_palm,
                                   const SupportState& support) {
  const Parameters& p = parameters_;
  const ConditionReport& report = evaluator_.last_report();
  const int contacts = report.plane.contact_count;
  const double no_contact_for_s = time_s - last_contact_time_s_;
  const double palm_distance =
      distance_to_solid_m(frame_.model(), frame_.T_world_object(), T_world_palm.translation());
  output_.palm_distance_m = palm_distance;
  const double gap = frame_.bottom_gap_m(support);
  const double approach_exit = p.approach_distance_m + p.approach_exit_margin_m;
  const double place_exit = p.place_distance_m + p.place_exit_margin_m;
  const bool stable = stability_.stable();
  const double held_s = stability_.held_for_s(time_s);
  const std::string& object = frame_.model().name;

  if (!approach_armed_ && palm_distance > approach_exit) approach_armed_ = true;
  if (frame_.attached() && gap > place_exit) lifted_ = true;

  using core::Segment;
  switch (segment_) {
    case Segment::kIdle:
      change(time_s, Segment::kMove, EventKind::kSegmentChanged, "first cycle");
      break;
    case Segment::kMove:
      if (contacts > 0) {
        change(time_s, Segment::kApproach, EventKind::kSegmentChanged,
               "contact with " + object + " (" + std::to_string(contacts) + " above " +
                   num(p.min_contact_force_n) + " N)");
      } else if (approach_armed_ && palm_distance <= p.approach_distance_m) {
        change(time_s, Segment::kApproach, EventKind::kSegmentChanged,
               "palm " + metres(palm_distance) + " from " + object + " <= approach_distance_m " +
                   metres(p.approach_distance_m));
      }
      break;
    case Segment::kApproach:
      if (contacts > 0) {
        change(time_s, Segment::kGrasp, EventKind::kSegmentChanged,
               std::to_string(contacts) + " contact(s) with " + object +
                   ", conditions evaluated: " + describe_margins(report));
      } else if (palm_distance > approach_exit) {
        change(time_s, Segment::kMove, EventKind::kSegmentChanged,
               "palm " + metres(palm_distance) + " from " + object +
                   " > approach_distance_m + approach_exit_margin_m " + metres(approach_exit));
      }
      break;
    case Segment::kGrasp:
      if (stable && held_s + kTimeSlackS >= p.hold_s) {
        frame_.attach(p.palm_link, T_world_palm, time_s);
        lifted_ = false;
        change(time_s, Segment::kTranslate, EventKind::kAttached,
               "stable for " + seconds(held_s) + " >= hold_s " + seconds(p.hold_s) + " (" +
                   describe_margins(report) + "): " + object + " attached to " + p.palm_link);
      } else if (contacts == 0 && no_contact_for_s + kTimeSlackS >= p.contact_loss_s) {
        change(time_s, Segment::kApproach, EventKind::kSegmentChanged,
               "no contact with " + object + " for " + seconds(no_contact_for_s) +
                   " >= contact_loss_s " + seconds(p.contact_loss_s));
      }
      break;
    case Segment::kTranslate:
    case Segment::kPlace:
      if (!stable && held_s + kTimeSlackS >= p.release_s) {
        const std::string reason = "not stable for " + seconds(held_s) + " >= release_s " +
                                   seconds(p.release_s) + " (" + stability_.reason() +
                                   "): " + object + " detached from " + frame_.parent();
        const auto landing = frame_.detach(time_s, support, p.inherit_release_velocity);
        approach_armed_ = false;
        change(time_s, Segment::kRelease, EventKind::kDetached, reason);
        if (landing) add_landing_event(time_s, *landing, support);
      } else if (segment_ == Segment::kTranslate && lifted_ && gap <= p.place_distance_m) {
        change(time_s, Segment::kPlace, EventKind::kSegmentChanged,
               "bottom " + metres(gap) + " above the support <= place_distance_m " +
                   metres(p.place_distance_m) + " after a lift");
      } else if (segment_ == Segment::kPlace && gap > place_exit) {
        change(time_s, Segment::kTranslate, EventKind::kSegmentChanged,
               "bottom " + metres(gap) + " above the support > place_distance_m + " +
                   "place_exit_margin_m " + metres(place_exit));
      }
      break;
    case Segment::kRelease:
      if (contacts == 0 && no_contact_for_s + kTimeSlackS >= p.contact_loss_s) {
        change(time_s, Segment::kMove, EventKind::kSegmentChanged,
               "no contact with " + object + " for " + seconds(no_contact_for_s) +
                   " >= contact_loss_s " + seconds(p.contact_loss_s));
      } else if (stable) {
        change(time_s, Segment::kGrasp, EventKind::kSegmentChanged,
               "stable again (" + stability_.reason() + ")");
      }
      break;
  }
}

void GraspController::change(double time_s, core::Segment to, EventKind kind, std::string reason) {
  output_.events.push_back({time_s, segment_, to, kind, std::move(reason)});
  segment_ = to;
}

void GraspController::add_landing_event(double time_s, const Landing& landing,
                                        const SupportState& support) {
  std::string reason;
  if (landing.lifted_m > 0.0) {
    reason = "released " + metres(landing.lifted_m) + " below the support top (z " +
             metres(support.top_z_m) + "): placed on it";
  } else if (landing.fall_m > 0.0) {
    reason = "landed on the support (top z " + metres(support.top_z_m) + ") after falling " +
             metres(landing.fall_m) + ", at t = " + seconds(landing.time_s);
  } else {
    reason = "released on the support (top z " + metres(support.top_z_m) + ")";
  }
  output_.events.push_back(
      {time_s, segment_, segment_, EventKind::kObjectResting, std::move(reason)});
}

}  // namespace vdr::grasp
