#pragma once
// Where each graspable object is for the hand configuration being processed.
// The grasp service owns the objects' state (ObjectState); an object attached
// to a hand link is a child of that link in the paper's scene tree, so it is
// placed from the link's pose in the HandState being processed and its frozen
// pose relative to the link — it moves with the hand of the same glove
// sample, whereas the world pose in ObjectState is that of an earlier sample.

#include <vdr/kinematics/forward_kinematics.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <mutex>
#include <vector>

namespace vdr::collision {

class ObjectPlacement {
 public:
  // Every object at its initial world pose, attached to nothing.
  explicit ObjectPlacement(const std::vector<Eigen::Isometry3d>& T_world_object);

  std::size_t size() const { return poses_.size(); }
  // The owner's latest state of object `object`: its world pose, and the hand
  // link it is attached to (-1: the world; a link index of the hand model) with
  // its pose relative to that link. Thread-safe. Throws std::out_of_range for
  // an object index >= size().
  void set(std::size_t object, const Eigen::Isometry3d& T_world_object, int parent_link,
           const Eigen::Isometry3d& T_parent_object);
  // Writes the objects' poses for the configuration in `ws` into
  // T_world_body[0, size()) (which must hold at least size() poses; the rest,
  // the supports, is left alone). Thread-safe.
  void place(const kinematics::Workspace& ws, std::vector<Eigen::Isometry3d>& T_world_body) const;

 private:
  struct Pose {
    Eigen::Isometry3d T_world_object;
    int parent_link{-1};
    Eigen::Isometry3d T_parent_object{Eigen::Isometry3d::Identity()};
  };
  mutable std::mutex mutex_;  // guards poses_
  std::vector<Pose> poses_;
};

}  // namespace vdr::collision
