#include <vdr/experiment/metrics.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace vdr::experiment {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class T>
std::vector<T> by_sequence(std::vector<T> v) {
  std::stable_sort(v.begin(), v.end(),
                   [](const T& a, const T& b) { return a.sequence < b.sequence; });
  return v;
}

}  // namespace

double ContactRecord::max_depth_m() const {
  double d = 0.0;
  for (const auto& t : tips) d = std::max(d, t.depth_m);
  return d;
}

std::string EventSequence::describe() const {
  if (events == 0) return "none";
  std::ostringstream out;
  out << "1.." << last;
  if (ok()) {
    out << " ok";
    return out.str();
  }
  out << ':';
  const char* sep = " ";
  if (missing > 0) {
    out << sep << missing << " missing";
    sep = ", ";
  }
  if (duplicates > 0) {
    out << sep << duplicates << (duplicates == 1 ? " duplicate" : " duplicates");
    sep = ", ";
  }
  if (unnumbered > 0) out << sep << unnumbered << " numbered 0";
  return out.str();
}

EventSequence check_event_sequence(const std::vector<EventRecord>& events) {
  EventSequence s;
  std::set<std::uint64_t> seen;
  for (const auto& e : events) {
    ++s.events;
    if (e.event_number == 0) {
      ++s.unnumbered;
      continue;
    }
    if (!seen.insert(e.event_number).second) ++s.duplicates;
    s.last = std::max(s.last, e.event_number);
  }
  s.missing = static_cast<std::size_t>(s.last) - seen.size();
  return s;
}

RunMetrics compute_metrics(const RunRecording& recording, const RunTask& task) {
  if (!std::isfinite(task.target_force_n) || !(task.target_force_n > 0.0)) {
    throw std::invalid_argument("compute_metrics: the target force must be finite and > 0");
  }
  if (!(task.displacement_tolerance_m >= 0.0) || !task.commanded_displacement_m.allFinite()) {
    throw std::invalid_argument(
        "compute_metrics: the displacement and its tolerance must be finite, the tolerance >= 0");
  }
  RunMetrics m;
  const auto forces = by_sequence(recording.forces);
  const auto contacts = by_sequence(recording.contacts);

  // Force: the peak, and the first sample at or above the target.
  m.peak_force_n = forces.empty() ? kNaN : 0.0;
  const ForceRecord* first_at_target = nullptr;
  for (const auto& f : forces) {
    m.peak_force_n = std::max(m.peak_force_n, f.fingertip_force_n);
    if (!first_at_target && f.fingertip_force_n >= task.target_force_n) first_at_target = &f;
  }
  m.force_overshoot_n = m.peak_force_n - task.target_force_n;

  // Penetration: the deepest fingertip, and each fingertip's overlap at the
  // sample that first reached the target force (the last ContactSet at or
  // before it, in case that one sample did not reach the recorder).
  m.max_depth_m = contacts.empty() ? kNaN : 0.0;
  const ContactRecord* first_contact = nullptr;
  for (const auto& c : contacts) {
    m.max_depth_m = std::max(m.max_depth_m, c.max_depth_m());
    if (!first_contact && !c.tips.empty()) first_contact = &c;
  }
  m.depth_at_target_m = kNaN;
  m.penetration_overshoot_m = kNaN;
  if (first_at_target) {
    const ContactRecord* at_target = nullptr;
    for (const auto& c : contacts) {
      if (c.sequence > first_at_target->sequence) break;
      at_target = &c;
    }
    if (at_target) {
      m.depth_at_target_m = at_target->max_depth_m();
      const auto depth_of = [](const ContactRecord& c, const std::string& link) {
        for (const auto& t : c.tips) {
          if (t.link == link) return t.depth_m;
        }
        return 0.0;
      };
      m.penetration_overshoot_m = 0.0;
      for (const auto& c : contacts) {
        if (c.sequence <= at_target->sequence) continue;
        for (const auto& t : c.tips) {
          m.penetration_overshoot_m =
              std::max(m.penetration_overshoot_m, t.depth_m - depth_of(*at_target, t.link));
        }
      }
    }
  }

  // Events.
  const auto events = by_sequence(recording.events);
  const EventRecord* first_attach = nullptr;
  for (const auto& e : events) {
    if (e.kind == EventKind::kAttached) {
      ++m.attach_count;
      if (!first_attach) first_attach = &e;
    } else if (e.kind == EventKind::kDetached) {
      ++m.detach_count;
    }
  }
  if (first_contact) m.first_contact_stamp_ns = first_contact->stamp_ns;
  m.event_sequence = check_event_sequence(recording.events);
  m.spurious_transitions = std::max(0, m.attach_count - 1) + std::max(0, m.detach_count - 1);
  m.time_to_stable_s =
      first_contact && first_attach
          ? static_cast<double>(first_attach->stamp_ns - first_contact->stamp_ns) * 1e-9
          : kNaN;

  // The object: where it started (the initial state, else the earliest
  // received) and where it ended (the latest sequence, last received).
  m.displacement_error_m = kNaN;
  std::ostringstream why;
  if (recording.objects.empty()) {
    why << "no ObjectState recorded";
  } else {
    const ObjectRecord* start = &recording.objects.front();
    const ObjectRecord* end = &recording.objects.front();
    for (const auto& o : recording.objects) {
      if (o.sequence < start->sequence) start = &o;
      if (o.sequence >= end->sequence) end = &o;
    }
    m.object_resting = end->resting;
    m.object_under_world = end->parent_frame == "world" && !end->attached;
    m.displacement_m = end->position_m - start->position_m;
    m.displacement_error_m = (m.displacement_m - task.commanded_displacement_m).norm();
    if (m.attach_count != 1) {
      why << "attached " << m.attach_count << " times (expected once)";
    } else if (!m.object_under_world) {
      why << "the object ends attached to " << end->parent_frame;
    } else if (!m.object_resting) {
      why << "the object does not end at rest";
    } else if (!(m.displacement_error_m <= task.displacement_tolerance_m)) {
      why << "the object ends " << m.displacement_error_m * 1e3
          << " mm from the commanded displacement (tolerance "
          << task.displacement_tolerance_m * 1e3 << " mm)";
    }
  }
  m.failure = why.str();
  m.success = m.failure.empty();
  return m;
}

}  // namespace vdr::experiment
