#include <vdr/viz/predictive.hpp>

#include <vdr/stats/stats.hpp>
#include <vdr/viz/conversions.hpp>

#include <algorithm>
#include <cmath>

namespace vdr::viz {

using nlohmann::json;

double position_distance_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm();
}

double rotation_angle_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  // q and -q are one rotation: the angle of a^-1 b from |<a, b>|.
  const double dot = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(dot);
}

void PredictiveDisplay::RoundTrips::add(double value_ms) {
  ms[count % kWindow] = value_ms;
  ++count;
  last_ms = value_ms;
}

json PredictiveDisplay::RoundTrips::last() const {
  return count == 0 ? json(nullptr) : json(last_ms);
}

json PredictiveDisplay::RoundTrips::median() const {
  const auto n = static_cast<std::ptrdiff_t>(std::min<std::uint64_t>(count, kWindow));
  const auto m = stats::median(std::vector<double>(ms.begin(), ms.begin() + n));
  return m ? json(*m) : json(nullptr);
}

void PredictiveDisplay::on_command(std::uint64_t sequence, std::uint64_t source_stamp_ns,
                                   std::int64_t reception_ns) {
  if (sequence == 0) return;
  commands_[sequence % kHistory] = Command{sequence, source_stamp_ns, reception_ns};
}

std::optional<std::int64_t> PredictiveDisplay::command_reception(
    std::uint64_t sequence, std::uint64_t source_stamp_ns) const {
  if (sequence == 0) return std::nullopt;
  const Command& c = commands_[sequence % kHistory];
  if (c.sequence != sequence || c.source_stamp_ns != source_stamp_ns) return std::nullopt;
  return c.reception_ns;
}

void PredictiveDisplay::on_ve_object(const std::string& object, std::uint64_t sequence,
                                     std::uint64_t source_stamp_ns,
                                     const Eigen::Isometry3d& T_world_object) {
  VeObject& o = objects_[object];
  VeObjectState state{sequence, source_stamp_ns, T_world_object.translation(),
                      Eigen::Quaterniond(T_world_object.rotation())};
  // The grasp service's first state (sequence 0) is the newest pose, but of
  // no command.
  if (sequence != 0) o.history[sequence % kHistory] = state;
  o.newest = state;
}

void PredictiveDisplay::on_ack(const msg::CommandAck& ack, std::int64_t reception_ns) {
  last_ack_ = command_ack_json(ack);
  const auto sent = command_reception(ack.command_sequence(), ack.header().source_stamp_ns());
  if (sent) acks_.add(static_cast<double>(reception_ns - *sent) * 1e-6);
}

json PredictiveDisplay::on_robot_state(const msg::RobotState& s, std::int64_t reception_ns) {
  const std::uint64_t sequence = s.last_command_sequence();
  const std::uint64_t stamp = s.header().source_stamp_ns();
  if (sequence != 0 && (sequence != reported_sequence_ || stamp != reported_stamp_ns_)) {
    if (const auto sent = command_reception(sequence, stamp)) {
      telemetry_.add(static_cast<double>(reception_ns - *sent) * 1e-6);
    }
    reported_sequence_ = sequence;
    reported_stamp_ns_ = stamp;
  }

  json divergence = json::array();
  for (const auto& measured : s.objects()) {
    const auto it = objects_.find(measured.object().to_string());
    if (it == objects_.end()) continue;
    VeObject& o = it->second;
    const auto& p = measured.T_world_object().position_m();
    const auto& q = measured.T_world_object().orientation();
    const Eigen::Vector3d p_robot(p.x(), p.y(), p.z());
    const Eigen::Quaterniond q_robot(q.w(), q.x(), q.y(), q.z());
    if (sequence != 0) {
      const VeObjectState& ve = o.history[sequence % kHistory];
      if (ve.sequence == sequence && ve.source_stamp_ns == stamp) {
        o.same_command = Divergence{sequence, position_distance_m(ve.p_world_m, p_robot),
                                    rotation_angle_rad(ve.q_world, q_robot)};
      }
    }
    const bool found = o.same_command.sequence != 0;
    divergence.push_back({{"object", it->first},
                          {"sequence", found ? json(o.same_command.sequence) : json(nullptr)},
                          {"position_m", found ? json(o.same_command.position_m) : json(nullptr)},
                          {"angle_rad", found ? json(o.same_command.angle_rad) : json(nullptr)},
                          {"now_position_m", position_distance_m(o.newest.p_world_m, p_robot)},
                          {"now_angle_rad", rotation_angle_rad(o.newest.q_world, q_robot)}});
  }
  return {{"round_trip_ms", telemetry_.last()},
          {"round_trip_ms_p50", telemetry_.median()},
          {"round_trips", telemetry_.count},
          {"ack_round_trip_ms", acks_.last()},
          {"ack_round_trip_ms_p50", acks_.median()},
          {"ack_round_trips", acks_.count},
          {"command_sequence", sequence},
          {"telemetry_sequence", s.telemetry_sequence()},
          {"holding", s.holding()},
          {"ack", last_ack_},
          {"divergence", std::move(divergence)}};
}

}  // namespace vdr::viz
