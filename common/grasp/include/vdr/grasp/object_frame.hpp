#pragma once
// The object's parent frame (paper, section 6): the one owner of the object's
// parent (the world or the palm) and of its pose. Attaching re-parents the
// object under the palm with the relative pose frozen; detaching puts it back
// under the world where it is, after which it falls under gravity onto the
// support below it. The scene tree itself is never rebuilt.

#include <vdr/grasp/types.hpp>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <string_view>

namespace vdr::grasp {

// Name of the root parent.
inline constexpr std::string_view kWorldFrame{"world"};

// The object coming to rest on the support.
struct Landing {
  // When its bottom reached the support top, s: the exact time of the
  // analytic fall (between two cycles), or the current time when it was
  // released onto (or into) the support.
  double time_s{0.0};
  // > 0 when it was released below the support top (penetrating) and was
  // lifted by this much onto it, m; 0 otherwise.
  double lifted_m{0.0};
  // Height it fell, m (0 when it did not fall).
  double fall_m{0.0};
};

struct ObjectState {
  std::string parent{kWorldFrame};  // "world" or the palm link's name
  Eigen::Isometry3d T_parent_object{Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d T_world_object{Eigen::Isometry3d::Identity()};
  // Velocity of the object frame's origin, world frame, m/s: finite
  // difference of the palm-driven motion while attached, the fall's exact
  // velocity while falling, 0 at rest.
  Eigen::Vector3d linear_velocity_world_mps{Eigen::Vector3d::Zero()};
  bool attached{false};
  bool resting{true};  // under the world and not moving
  // Height of the object's lowest point above the support top, m (< 0:
  // penetrating). Filled by GraspController from the cycle's support.
  double bottom_gap_m{0.0};
};

class ObjectFrame {
 public:
  // Everything the frame holds beyond its model and gravity: what a restarted
  // or standby controller resumes from (GraspController::Checkpoint).
  struct Snapshot {
    std::string parent{kWorldFrame};
    Eigen::Isometry3d T_parent_object{Eigen::Isometry3d::Identity()};
    Eigen::Isometry3d T_world_object{Eigen::Isometry3d::Identity()};
    Eigen::Vector3d velocity_world_mps{Eigen::Vector3d::Zero()};
    bool attached{false};
    bool resting{true};
    double last_follow_time_s{0.0};
    double fall_start_time_s{0.0};
    Eigen::Vector3d fall_start_position_world{Eigen::Vector3d::Zero()};
    Eigen::Vector3d fall_start_velocity_world_mps{Eigen::Vector3d::Zero()};
  };

  // The object starts under the world, resting at T_world_object (the first
  // step() with a support makes it fall if it is above, or lifts it onto the
  // top if it is below). gravity_mps2 > 0 acts along world -z. Throws
  // InputError for an invalid model, pose or gravity.
  ObjectFrame(ObjectModel model, const Eigen::Isometry3d& T_world_object, double gravity_mps2);

  // Re-parents the object under `palm_link` with T_palm_object =
  // T_world_palm^-1 T_world_object, frozen until detach(). The world pose does
  // not change. Throws std::logic_error when already attached.
  void attach(std::string palm_link, const Eigen::Isometry3d& T_world_palm, double time_s);

  // While attached: T_world_object = T_world_palm T_palm_object. Throws
  // std::logic_error when not attached.
  void follow(const Eigen::Isometry3d& T_world_palm, double time_s);

  // Back under the world at the current pose (no jump). Then: released below
  // the support top it is lifted onto it; on the top and not moving up it
  // rests; otherwise it falls from its current pose with velocity 0 (or the
  // palm-driven velocity when inherit_velocity). Returns the landing when it
  // is at rest at once. Throws std::logic_error when not attached.
  std::optional<Landing> detach(double time_s, const SupportState& support, bool inherit_velocity);

  // Not attached: advances the fall to time_s with the exact kinematics
  // p(t) = p0 + v0 (t - t0) + g (t - t0)^2 / 2 (orientation unchanged) and
  // returns the landing in the call where the bottom reaches the support top
  // (the object is then placed with its bottom exactly on the top). A
  // resting object whose support has moved falls again (support lower) or is
  // lifted onto it (support higher). Without a change of time or support
  // nothing changes. Throws std::logic_error when attached.
  std::optional<Landing> step(double time_s, const SupportState& support);

  Snapshot snapshot() const;
  // Takes over `snapshot` whole, or throws InputError naming the field that
  // is inconsistent (non-finite, a rotation that is not one, a parent that
  // does not match `attached`, a world pose that is not parent * relative)
  // and leaves the frame unchanged.
  void restore(const Snapshot& snapshot);

  // Height of the lowest point above support.top_z_m, m.
  double bottom_gap_m(const SupportState& support) const;

  const std::string& parent() const { return parent_; }
  const Eigen::Isometry3d& T_parent_object() const { return T_parent_object_; }
  const Eigen::Isometry3d& T_world_object() const { return T_world_object_; }
  const Eigen::Vector3d& linear_velocity_world_mps() const { return velocity_world_mps_; }
  bool attached() const { return attached_; }
  bool resting() const { return resting_; }
  bool falling() const { return !attached_ && !resting_; }
  const ObjectModel& model() const { return model_; }
  // Snapshot of the accessors above (bottom_gap_m for `support`).
  ObjectState state(const SupportState& support) const;

 private:
  // Lifts the object by `lift_m` along world +z and marks it resting.
  void rest_lifted(double lift_m);
  void start_fall(double time_s, const Eigen::Vector3d& velocity_world_mps);

  ObjectModel model_;
  double gravity_mps2_;  // > 0
  // "world" when !attached_, else the palm link.
  std::string parent_{kWorldFrame};
  // T_world_object_ when !attached_; the frozen T_palm_object while attached.
  Eigen::Isometry3d T_parent_object_;
  // Always the object's world pose.
  Eigen::Isometry3d T_world_object_;
  Eigen::Vector3d velocity_world_mps_{Eigen::Vector3d::Zero()};
  bool attached_{false};
  bool resting_{true};  // false iff falling (when !attached_)
  // Time of the last attach()/follow(), s (velocity estimate while attached).
  double last_follow_time_s_{0.0};
  // Start of the current fall (valid iff falling()): time, s; origin
  // position, world, m; velocity, world, m/s.
  double fall_start_time_s_{0.0};
  Eigen::Vector3d fall_start_position_world_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d fall_start_velocity_world_mps_{Eigen::Vector3d::Zero()};
};

}  // namespace vdr::grasp
