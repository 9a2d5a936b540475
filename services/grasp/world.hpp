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

// Palm poses by glove sample, written by the HandState listener and read by
// the ContactForces handler: the ContactForces of sample n is judged with the
// palm of sample n (a ring, so a late stage never reads a newer palm). A
// sample is its sequence number and source stamp together: after a glove
// restart the numbers start again from 1, the stamps do not.
class PalmHistory {
 public:
  // 41 s at 100 Hz, 4 s at 1 kHz: after an outage of the link or a stalled
  // stage the HandStates of the backlog arrive in a burst, long before their
  // ContactForces (three hops), and each must still be here when its
  // ContactForces comes (0.6 MB).
  static constexpr std::size_t kSize = 4096;

  struct Lookup {
    enum class Kind {
      kNone,    // no palm has arrived yet
      kExact,   // the sample's own palm
      kLatest,  // the sample's palm is not in (lost, or not yet): the latest one
      kPassed,  // the sample's palm came and was overwritten by one kSize or more samples later
    };
    Kind kind{Kind::kNone};
    Eigen::Isometry3d T_world_palm{Eigen::Isometry3d::Identity()};
  };

  void add(std::uint64_t sequence, std::uint64_t stamp_ns, const Eigen::Isometry3d& T_world_palm);
  // The palm of sample (`sequence`, `stamp_ns`). With `wait` > 0, first waits
  // that long for it (lockstep: it is sure to come).
  Lookup palm_for(std::uint64_t sequence, std::uint64_t stamp_ns, std::chrono::milliseconds wait);

 private:
  struct Slot {
    std::uint64_t sequence{0};
    std::uint64_t stamp_ns{0};
    Eigen::Isometry3d T_world_palm{Eigen::Isometry3d::Identity()};
  };
  std::mutex mutex_;  // guards every member below
  std::condition_variable arrived_;
  std::array<Slot, kSize> ring_{};
  Eigen::Isometry3d latest_{Eigen::Isometry3d::Identity()};
  bool have_palm_{false};
};

}  // namespace vdr::grasp_service
