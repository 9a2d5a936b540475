#include "world.hpp"

#include <vdr/model/model.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vdr::grasp_service {

grasp::ObjectModel object_model(const scene::Body& body) {
  using Kind = model::Geometry::Kind;
  const auto model = model::Model::from_urdf_file(body.model_path);
  grasp::ObjectModel out;
  out.name = body.name;
  out.mass_kg = body.mass_kg > 0 ? body.mass_kg : model.total_mass_kg();
  for (const auto& shape : model.root().collisions) {
    const auto& g = shape.geometry;
    if (g.kind != Kind::kCylinder && g.kind != Kind::kSphere) continue;
    out.shape =
        g.kind == Kind::kCylinder ? grasp::ObjectShape::kCylinder : grasp::ObjectShape::kSphere;
    out.radius_m = g.radius_m;
    out.half_length_m = 0.5 * g.length_m;
    out.axis_object = shape.T_link_shape.linear() * Eigen::Vector3d::UnitZ();
    out.centre_object = shape.T_link_shape.translation();
    return out;
  }
  throw std::invalid_argument(body.model_path + ": object '" + body.name +
                              "' has no cylinder or sphere collision element");
}

Supports::Supports(const scene::Scene& scene, double floor_z_m) : floor_z_m_(floor_z_m) {
  using Kind = model::Geometry::Kind;
  for (const auto& s : scene.supports) {
    const auto model = model::Model::from_urdf_file(s.model_path);
    for (const auto& shape : model.root().collisions) {
      if (shape.geometry.kind != Kind::kBox) continue;
      const Eigen::Isometry3d T = s.T_world_body * shape.T_link_shape;
      boxes_.push_back({T, 0.5 * shape.geometry.box_size_m});
    }
  }
}

grasp::SupportState Supports::below(const Eigen::Vector3d& p_world) const {
  double top = floor_z_m_;
  for (const auto& b : boxes_) {
    const Eigen::Vector3d local = b.T_world_box.inverse() * p_world;
    if (std::abs(local.x()) <= b.half_m.x() && std::abs(local.y()) <= b.half_m.y()) {
      top = std::max(top, (b.T_world_box * Eigen::Vector3d(0, 0, b.half_m.z())).z());
    }
  }
  return {top};
}

void PalmHistory::add(std::uint64_t sequence, std::uint64_t stamp_ns,
                      const Eigen::Isometry3d& T_world_palm) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = T_world_palm;
    ring_[sequence % kSize] = {sequence, stamp_ns, T_world_palm};
    have_palm_ = true;
  }
  arrived_.notify_all();
}

PalmHistory::Lookup PalmHistory::palm_for(std::uint64_t sequence, std::uint64_t stamp_ns,
                                          std::chrono::milliseconds wait) {
  std::unique_lock<std::mutex> lock(mutex_);
  const Slot& slot = ring_[sequence % kSize];
  // A slot stamped at or after the sample holds it, or a sample after it.
  if (wait.count() > 0) arrived_.wait_for(lock, wait, [&] { return slot.stamp_ns >= stamp_ns; });
  using Kind = Lookup::Kind;
  if (!have_palm_) return {Kind::kNone, {}};
  if (slot.sequence == sequence && slot.stamp_ns == stamp_ns)
    return {Kind::kExact, slot.T_world_palm};
  if (slot.stamp_ns > stamp_ns) return {Kind::kPassed, {}};
  return {Kind::kLatest, latest_};
}

}  // namespace vdr::grasp_service
