#pragma once
// The figures of the predictive display beside the robot's ghost
// (docs/viz.md, "Predictive display"): the round trip across the link, the
// last acknowledged command, and how far the robot's objects are from the
// VE's. Everything is measured from the data vdr-viz receives, on its own
// clock alone (the reception stamps of its readers), so that no clock of
// another host enters:
//
//   round trip (telemetry) of command N = reception of the first RobotState
//     that reports N as the last command the robot executed
//     − reception of HandCommand N,
//   round trip (acknowledgement) of command N = reception of CommandAck N
//     − reception of HandCommand N.
//
// The first is the age of the ghost relative to the VE: uplink + the wait
// for the robot's next physics step and telemetry sample + downlink. The
// second leaves out the telemetry period. A command is known by its sequence
// number and source stamp together (a glove started again counts from 1
// again, with newer stamps); commands vdr-viz did not see, and telemetry
// that reports no new command, are not timed.
//
// Divergence of an object: the distance and the rotation angle between its
// pose in the VE and the robot's measurement of it, for the same command
// (the VE's ObjectState of glove sample N against the RobotState that has
// executed command N, the lag of the link taken out) and as shown now (the
// newest of each, the lag in it).
//
// Not thread-safe: the Exporter calls it under its lock.

#include <vdr_idl/robot.h>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vdr::viz {

class PredictiveDisplay {
 public:
  // Commands and VE object states kept, by sequence number: 20 s at the
  // glove's 100 Hz, about three times the longest round trip of the link
  // presets (ETS-VII, 7 s).
  static constexpr std::size_t kHistory = 2048;
  // Round trips kept for the median.
  static constexpr std::size_t kWindow = 256;

  // `reception_ns`: system clock, ns since the Unix epoch, when vdr-viz
  // received the sample.
  void on_command(std::uint64_t sequence, std::uint64_t source_stamp_ns, std::int64_t reception_ns);
  // The VE's pose of `object` for glove sample `sequence` (its ObjectState).
  void on_ve_object(const std::string& object, std::uint64_t sequence,
                    std::uint64_t source_stamp_ns, const Eigen::Isometry3d& T_world_object);
  void on_ack(const msg::CommandAck& ack, std::int64_t reception_ns);
  // Takes in one RobotState; returns the /robot/predictive payload:
  //   {"round_trip_ms", "round_trip_ms_p50", "round_trips", "ack_round_trip_ms",
  //    "ack_round_trip_ms_p50", "ack_round_trips", "command_sequence",
  //    "telemetry_sequence", "holding", "ack": {... as /robot/command_ack} | null,
  //    "divergence": [{"object", "sequence", "position_m", "angle_rad",
  //                    "now_position_m", "now_angle_rad"}]}
  // Times in ms (null before the first); divergences in m and rad, the
  // same-command ones null until a VE state of an executed command was found.
  nlohmann::json on_robot_state(const msg::RobotState& s, std::int64_t reception_ns);

 private:
  struct Command {
    std::uint64_t sequence{0};  // 0: empty slot
    std::uint64_t source_stamp_ns{0};
    std::int64_t reception_ns{0};
  };
  struct VeObjectState {
    std::uint64_t sequence{0};  // 0: empty slot
    std::uint64_t source_stamp_ns{0};
    Eigen::Vector3d p_world_m{Eigen::Vector3d::Zero()};
    Eigen::Quaterniond q_world{Eigen::Quaterniond::Identity()};
  };
  struct Divergence {
    std::uint64_t sequence{0};  // of the glove sample compared; 0: none yet
    double position_m{0.0};
    double angle_rad{0.0};
  };
  struct VeObject {
    std::vector<VeObjectState> history = std::vector<VeObjectState>(kHistory);
    VeObjectState newest;     // the newest state received (entries exist once one came)
    Divergence same_command;  // the last one found
  };
  // Round trips in ms: a ring of the last kWindow, the last one, how many.
  struct RoundTrips {
    std::array<double, kWindow> ms{};
    std::uint64_t count{0};
    double last_ms{0.0};
    void add(double value_ms);
    nlohmann::json last() const;
    nlohmann::json median() const;
  };

  // The reception of command (sequence, stamp), if it is still kept.
  std::optional<std::int64_t> command_reception(std::uint64_t sequence,
                                                std::uint64_t source_stamp_ns) const;

  std::array<Command, kHistory> commands_{};  // slot sequence % kHistory
  std::map<std::string, VeObject> objects_;
  RoundTrips telemetry_;
  RoundTrips acks_;
  nlohmann::json last_ack_;  // null until the first
  // The command the last RobotState reported: telemetry reporting it again
  // is not timed again.
  std::uint64_t reported_sequence_{0};
  std::uint64_t reported_stamp_ns_{0};
};

// The distance (m) and rotation angle (rad, 0..pi) between two poses.
double position_distance_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
double rotation_angle_rad(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace vdr::viz
