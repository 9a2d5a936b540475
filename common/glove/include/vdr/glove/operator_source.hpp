#pragma once
// A closed-loop operator model: a glove source whose commands depend on the
// feedback it perceives (the fingertip contact force, the grasp status), as a
// human operator's do, with a reaction time. It reaches for the object,
// closes the hand at a constant rate until the perceived force reaches a
// target, holds until the grasp is perceived as attached (or gives up), lifts,
// carries, places, releases and retreats, then waits for the feedback of its
// last command. No middleware here: the glove service feeds it what its
// participant receives. docs/operator_model.md describes the model.

#include <vdr/core/segment.hpp>
#include <vdr/glove/profile.hpp>
#include <vdr/glove/source.hpp>

#include <Eigen/Geometry>

#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vdr::glove {

// One scripted step of the reach, as a scenario segment: from the previous
// step's end (the first from the initial state) to its targets over duration_s.
struct ReachStep {
  core::Segment segment{core::Segment::kMove};                     // move or approach
  double duration_s{0.0};                                          // > 0
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};             // wrist target, world frame
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  // wrist target, unit
  double closure{0.0};                                             // closure target, 0..1
};

// A wrist motion relative to the pose at its start: the wrist moves by
// offset_m (world frame, m) over duration_s (> 0), orientation unchanged.
struct WristMotion {
  Eigen::Vector3d offset_m{Eigen::Vector3d::Zero()};
  double duration_s{0.0};
};

// The model's parameters (deploy/glove/operator_cylinder.yaml documents each key).
struct OperatorConfig {
  std::string source;  // file name, for messages
  Profile profile{Profile::kMinimumJerk};
  // Joint j's target is open_rad[j] + c (closed_rad[j] - open_rad[j]) for
  // closure c; c > 1 extrapolates (the kinematics clamps at the joint limits).
  std::vector<std::string> joints;                                         // hand.open order
  std::vector<double> open_rad;                                            // per joints
  std::vector<double> closed_rad;                                          // per joints
  Eigen::Vector3d initial_position_m{Eigen::Vector3d::Zero()};             // wrist, world
  Eigen::Quaterniond initial_orientation{Eigen::Quaterniond::Identity()};  // wrist, unit
  double initial_closure{0.0};                                             // 0..1
  std::vector<ReachStep> reach;  // non-empty; its last step ends at the pre-grasp pose
  // A perception affects the commands only this long after it arrived, s (>= 0).
  double reaction_time_s{0.2};
  // What counts as the contact force: the sum of the normal forces of the
  // contacts between `object` and any of `fingertip_links`.
  std::string object;
  std::vector<std::string> fingertip_links;  // non-empty, unique
  double close_rate_per_s{0.05};             // closure per second while closing, > 0
  double target_force_n{15.0};     // stop closing once the perceived force reaches this, N, > 0
  double max_closure{1.2};         // never close beyond this; > the reach's last closure, <= 2
  double hold_timeout_s{15.0};     // no attach perceived this long after closing stopped: give up
  WristMotion lift;                // after the attach
  WristMotion carry;               // after the lift
  double place_duration_s{1.0};    // back down by the lift's offset
  double release_duration_s{1.0};  // open to closure 0 (also when giving up)
  WristMotion retreat;             // away from the object, hand open
  // After the retreat, wait at most this long for the feedback of the last
  // command (s, > 0): the sign that the remote side has executed everything.
  double feedback_timeout_s{20.0};

  // Throws GloveError naming the file, line, column and key: malformed YAML,
  // unknown or missing key, a value out of range (durations, rates, forces
  // and timeouts must be > 0, closures within their ranges, reaction time
  // within [0, 10] s), hand.open/hand.closed joint sets that differ.
  static OperatorConfig from_yaml_file(const std::string& path);
  static OperatorConfig from_yaml_string(const std::string& yaml, const std::string& source_name);

  // Sum of the reach steps' durations, s.
  double reach_duration_s() const;
};

// What the operator is doing. Segments reported in GloveSample::segment:
// reach steps their own (move, approach); close, hold: grasp; lift, carry:
// translate; place: place; release, give-up open: release; the rest: move.
enum class OperatorPhase {
  kReach,
  kClose,
  kHold,
  kLift,
  kCarry,
  kPlace,
  kRelease,
  kRetreat,
  kGiveUpOpen,
  kGiveUpRetreat,
  kAwaitFeedback,
  kDone,
};
// "reach", "close", "hold", "lift", "carry", "place", "release", "retreat",
// "give_up_open", "give_up_retreat", "await_feedback", "done".
std::string_view to_string(OperatorPhase phase);

enum class OperatorOutcome {
  kRunning,    // not done yet
  kCompleted,  // attach perceived, object carried, placed and released
  kGaveUp,     // no attach perceived within hold_timeout_s: opened and retreated
};
// "running", "completed", "gave_up".
std::string_view to_string(OperatorOutcome outcome);

// One piece of feedback as it reached the operator's side.
struct Perception {
  // Source time at which it arrived, s (the operator's clock, as sample_at's t_s).
  double arrival_s{0.0};
  // Source time of the glove sample the feedback derives from, s: its
  // header's source stamp on the operator's clock. arrival_s - command_time_s
  // is the round trip plus the processing.
  double command_time_s{0.0};
  // ContactForces: the fingertip contact force (OperatorConfig::object,
  // fingertip_links), N, >= 0.
  std::optional<double> fingertip_force_n;
  // GraspStatus: whether the object is attached to the hand.
  std::optional<bool> attached;
};

class OperatorSource final : public Source {
 public:
  explicit OperatorSource(OperatorConfig config);
  static OperatorSource from_yaml_file(const std::string& path);

  // Queues a perception; it takes effect at arrival_s + reaction_time_s (at
  // the model's current time if that has passed already). Perceptions take
  // effect in arrival order, whatever order they are fed in. Rejected and
  // counted in rejects(): a force that is NaN (not_a_number), infinite
  // (infinite) or negative (out_of_range); a force or status whose
  // command_time_s is older than one of the same kind already taken (stale).
  // Throws std::invalid_argument for a non-finite arrival_s or command_time_s.
  void perceive(const Perception& perception);

  // The command at t_s, s since the start. The model is stateful: t_s must
  // not decrease from one call to the next (std::invalid_argument otherwise,
  // and for NaN). Always returns a sample.
  std::optional<GloveSample> sample_at(double t_s) override;
  // +inf while running; once done, the t_s of the sample_at call at which it
  // finished (so that sample is the last one).
  double duration_s() const override { return duration_s_; }
  const RejectCounts& rejects() const override { return rejects_; }
  std::string describe() const override;

  struct PhaseChange {
    double time_s;  // when the phase began, s (exact, not rounded to a sample)
    OperatorPhase phase;
    std::string reason;
  };
  // Every phase entered so far, the first (reach at 0) included.
  const std::vector<PhaseChange>& history() const { return history_; }

  OperatorPhase phase() const { return phase_; }
  OperatorOutcome outcome() const { return outcome_; }
  const OperatorConfig& config() const { return config_; }
  // The closure at which closing stopped; NaN until it has.
  double stop_closure() const { return stop_closure_; }
  // The latest perceived force and status that have taken effect.
  std::optional<double> perceived_force_n() const { return perceived_force_n_; }
  std::optional<bool> perceived_attached() const { return perceived_attached_; }

 private:
  // Advances the phase machine through every event (phase end, perception
  // taking effect) up to t_s.
  void advance_to(double t_s);
  // End time of the current phase if nothing is perceived; +inf if none.
  double phase_end_s() const;
  void end_phase(double t_s);
  void take_effect(const Perception& p, double t_s);
  // Enters `phase` at t_s from the state at t_s, then applies the triggers
  // that already hold (e.g. an attach perceived while closing).
  void enter(OperatorPhase phase, double t_s, std::string reason);
  void check_triggers(double t_s);
  // Wrist and closure at t_s within the current phase.
  void state_at(double t_s, Eigen::Vector3d& position_m, Eigen::Quaterniond& orientation,
                double& closure) const;
  core::Segment segment_now() const;

  OperatorConfig config_;
  OperatorPhase phase_{OperatorPhase::kReach};
  OperatorOutcome outcome_{OperatorOutcome::kRunning};
  double phase_start_s_{0.0};
  std::size_t reach_step_{0};  // index into config_.reach while phase_ == kReach
  // State at phase_start_s_ (for reach: at the current step's start).
  Eigen::Vector3d start_position_m_;
  Eigen::Quaterniond start_orientation_;
  double start_closure_{0.0};
  double reach_step_start_s_{0.0};
  double stop_closure_;  // NaN until closing stopped
  // Time up to which the machine has advanced; never decreases.
  double now_s_{0.0};
  bool sampled_{false};  // sample_at has been called
  // Perceptions not yet in effect, by arrival_s (ties in feeding order).
  std::deque<Perception> pending_;
  std::optional<double> perceived_force_n_;
  std::optional<bool> perceived_attached_;
  double force_command_time_s_;     // of the force in effect; -inf before
  double status_command_time_s_;    // of the status in effect; -inf before
  double feedback_command_time_s_;  // newest command time of any feedback in effect; -inf before
  double await_from_s_;  // kAwaitFeedback: feedback of a command at or after this ends it
  double duration_s_;    // +inf until done
  std::vector<PhaseChange> history_;
  RejectCounts rejects_;
};

}  // namespace vdr::glove
