#include <vdr/collision/object_placement.hpp>

#include <stdexcept>
#include <string>

namespace vdr::collision {

ObjectPlacement::ObjectPlacement(const std::vector<Eigen::Isometry3d>& T_world_object) {
  poses_.reserve(T_world_object.size());
  for (const auto& T : T_world_object) poses_.push_back({T, -1, Eigen::Isometry3d::Identity()});
}

void ObjectPlacement::set(std::size_t object, const Eigen::Isometry3d& T_world_object,
                          int parent_link, const Eigen::Isometry3d& T_parent_object) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (object >= poses_.size()) {
    throw std::out_of_range("object index " + std::to_string(object) + " of " +
                            std::to_string(poses_.size()) + " objects");
  }
  poses_[object] = {T_world_object, parent_link, T_parent_object};
}

void ObjectPlacement::place(const kinematics::Workspace& ws,
                            std::vector<Eigen::Isometry3d>& T_world_body) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < poses_.size(); ++i) {
    const Pose& o = poses_[i];
    const bool attached =
        o.parent_link >= 0 && static_cast<std::size_t>(o.parent_link) < ws.T_world_link.size();
    T_world_body[i] =
        attached ? ws.T_world_link[static_cast<std::size_t>(o.parent_link)] * o.T_parent_object
                 : o.T_world_object;
  }
}

}  // namespace vdr::collision
