#pragma once
// The grasp service's world from a scene file: the target object as the grasp
// library sees it, the supports below it, and the palm poses by sample.

#include <vdr/grasp/grasp_controller.hpp>
#include <vdr/scene/scene.hpp>

#include <Eigen/Geometry>

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

namespace vdr::grasp_service {

// The grasp library's view of an object: its model's first cylinder or sphere
// collision element gives shape, axis and centre; the mass comes from the
// scene, else from the model. Throws std::invalid_argument naming the model
// file when it has no cylinder or sphere.
grasp::ObjectModel object_model(const scene::Body& body);

// The support top below a point: the highest support box whose footprint
// (in x and y of the box) holds it, else the floor.
class Supports {
 public:
  Supports(const scene::Scene& scene, double floor_z_m);
  grasp::SupportState below(const Eigen::Vector3d& p_world) const;
  std::size_t size() const { return boxes_.size(); }

 private:
  struct Box {
    Eigen::Isometry3d T_world_box;
    Eigen::Vector3d half_m;
  };
  std::vector<Box> boxes_;  // the supports' box collision elements
  double floor_z_m_;
};

// Palm poses by sequence number, written by the HandState listener and read
// by the ContactForces handler: the ContactForces of sample n is judged with
// the palm of sample n (a ring, so a late stage never reads a newer palm).
class PalmHistory {
 public:
  static constexpr std::size_t kSize = 256;
  void add(std::uint64_t sequence, const Eigen::Isometry3d& T_world_palm);
  // The palm of sample `sequence`; if it is not in the ring, the latest palm;
  // nullopt before any palm arrived. With `wait` > 0, first waits that long
  // for sample `sequence` (lockstep: it is sure to come; a slot already
  // holding a later sample means it came and went).
  std::optional<Eigen::Isometry3d> palm_for(std::uint64_t sequence, std::chrono::milliseconds wait);

 private:
  std::mutex mutex_;  // guards every member below
  std::condition_variable arrived_;
  std::array<std::pair<std::uint64_t, Eigen::Isometry3d>, kSize> ring_{};
  Eigen::Isometry3d latest_{Eigen::Isometry3d::Identity()};
  bool have_palm_{false};
};

}  // namespace vdr::grasp_service
