#pragma once
// The grasp cycle of the paper's section 6 (move -> approach -> grasp ->
// translate -> place -> release -> move) driven by the stable grasping
// conditions of section 5, with the object's parent frame. One instance per
// target object; update() once per cycle. Transitions and guards:
// docs/grasp.md, "State machine".

#include <vdr/core/segment.hpp>
#include <vdr/grasp/conditions.hpp>
#include <vdr/grasp/object_frame.hpp>
#include <vdr/grasp/parameters.hpp>
#include <vdr/grasp/stability.hpp>
#include <vdr/grasp/types.hpp>

#include <Eigen/Geometry>

#include <string>
#include <string_view>
#include <vector>

namespace vdr::grasp {

// The kinds of event and their names are vdr_core's, shared with the services and tools.
using core::EventKind;

struct GraspEvent {
  double time_s{0.0};  // the cycle's time (a landing carries its exact time in `reason`)
  core::Segment from{core::Segment::kIdle};
  core::Segment to{core::Segment::kIdle};  // == from for kObjectResting
  EventKind kind{EventKind::kSegmentChanged};
  // Names the guard that fired with its value and threshold, e.g. "stable for
  // 0.1 s >= hold_s 0.1 s: (a) contact count margin 1 contacts, ...".
  std::string reason;
};

struct GraspOutput {
  double time_s{0.0};
  core::Segment segment{core::Segment::kIdle};
  ConditionReport conditions;      // (a), (b), (c) with margins, quality, gates
  bool force_closure{false};       // = conditions.quality.force_closure
  double epsilon{0.0};             // = conditions.quality.epsilon
  bool stable{false};              // the hysteresis verdict on the gating margins
  double stable_state_for_s{0.0};  // how long `stable` has had its current value, s
  bool attached{false};
  ObjectState object;
  double palm_distance_m{0.0};     // palm origin to the object's surface, m
  std::vector<GraspEvent> events;  // this cycle's transitions, in order
};

class GraspController {
 public:
  // The controller's whole state apart from its parameters and model: taken
  // after a cycle and given to resume(), the next update() does exactly what
  // it would have done in the controller it was taken from (docs/grasp.md,
  // "Surviving a restart").
  struct Checkpoint {
    core::Segment segment{core::Segment::kIdle};
    double last_time_s{0.0};
    double last_contact_time_s{0.0};
    bool approach_armed{true};
    bool lifted{false};
    StabilityFilter::Snapshot stability;
    ObjectFrame::Snapshot frame;
  };

  // The object starts resting under the world at T_world_object. Throws
  // ParameterError (source "parameters") or InputError for invalid arguments.
  GraspController(const Parameters& parameters, ObjectModel model,
                  const Eigen::Isometry3d& T_world_object);

  // One cycle at time_s (s, the source timestamp; not before the previous
  // cycle's). `contacts` are this cycle's contacts with forces (any object;
  // only those with the target count), T_world_palm the palm link's pose,
  // `support` the support below the object. Validates every input before
  // changing any state: throws InputError naming the input and field. At
  // most one segment change per cycle. The reference stays valid until the
  // next update().
  const GraspOutput& update(double time_s, const std::vector<ContactInput>& contacts,
                            const Eigen::Isometry3d& T_world_palm, const SupportState& support);

  // Starts over with the object resting under the world at T_world_object
  // (a scene reset): segment idle, nothing attached, no history. Throws
  // InputError for an invalid pose, leaving the state unchanged.
  void reset(const Eigen::Isometry3d& T_world_object);

  Checkpoint checkpoint() const;
  // Takes over `checkpoint` (from a controller with the same parameters and
  // model). Throws InputError naming the field when it is inconsistent: an
  // attached object outside the carrying segments (translate, place) or the
  // reverse, a parent other than parameters().palm_link, non-finite times;
  // the state is then unchanged.
  void resume(const Checkpoint& checkpoint);

  core::Segment segment() const { return segment_; }
  const ObjectFrame& object_frame() const { return frame_; }
  const StabilityFilter& stability() const { return stability_; }
  bool approach_armed() const { return approach_armed_; }
  bool lifted() const { return lifted_; }
  const Parameters& parameters() const { return parameters_; }
  const GraspOutput& last_output() const { return output_; }

 private:
  void validate_inputs(double time_s, const std::vector<ContactInput>& contacts,
                       const Eigen::Isometry3d& T_world_palm, const SupportState& support) const;
  void step_segment(double time_s, const Eigen::Isometry3d& T_world_palm,
                    const SupportState& support);
  void change(double time_s, core::Segment to, EventKind kind, std::string reason);
  void add_landing_event(double time_s, const Landing& landing, const SupportState& support);

  Parameters parameters_;
  ConditionEvaluator evaluator_;
  ObjectFrame frame_;
  StabilityFilter stability_;
  core::Segment segment_{core::Segment::kIdle};  // kIdle iff update() never ran
  double last_time_s_{0.0};                      // time of the last update (valid unless kIdle)
  // Time of the last cycle with a counted contact, or of the first update.
  double last_contact_time_s_{0.0};
  // The approach guard on the palm's distance is armed except between a
  // release and the palm's withdrawal beyond approach_distance + exit margin.
  bool approach_armed_{true};
  // While attached: the object has been lifted clear of the support
  // (bottom above place_distance + exit margin) since the attach.
  bool lifted_{false};
  GraspOutput output_;
};

}  // namespace vdr::grasp
