#include "conversions.hpp"

#include <vdr/service/common.hpp>

#include <stdexcept>

namespace vdr::force_service {

double surface_distance_m(const model::Model& object) {
  using Kind = model::Geometry::Kind;
  for (const auto& link : object.links()) {
    for (const auto& shape : link.collisions) {
      const auto& g = shape.geometry;
      if (g.kind == Kind::kSphere || g.kind == Kind::kCylinder) return g.radius_m;
      if (g.kind == Kind::kBox) return 0.5 * g.box_size_m.x();
    }
  }
  throw std::invalid_argument(object.source() +
                              ": no sphere, cylinder or box collision element "
                              "to take D_o (eq. 2) from");
}

SurfaceDistances load_surface_distances(const std::vector<std::string>& object_paths) {
  SurfaceDistances out;
  for (const auto& path : object_paths) {
    const auto object = model::Model::from_urdf_file(path);
    out[object.root().name] = surface_distance_m(object);
  }
  return out;
}

Fingertips fingertips_of(const model::HandDescription& hand) {
  Fingertips out;
  for (const model::Fingertip& f : hand.fingertips) out.emplace(f.link, f.push_axis_link);
  return out;
}

void to_samples(const msg::ContactSet& set, const SurfaceDistances& surface_distances,
                const Fingertips& fingertips, std::vector<force::ContactSample>& out) {
  // Filled in place: `out` keeps its elements (and their strings' storage)
  // from one cycle to the next; only the count changes.
  const double time_s = static_cast<double>(set.header().source_stamp_ns()) * 1e-9;
  std::size_t n = 0;
  for (const auto& c : set.contacts()) {
    const auto it = surface_distances.find(c.object().c_str());
    if (it == surface_distances.end()) continue;  // a support, not a grasped object
    if (n == out.size()) out.emplace_back();
    force::ContactSample& s = out[n++];
    s.link.assign(c.link().c_str());
    s.object.assign(c.object().c_str());
    s.time_s = time_s;
    s.exact_depth_m = c.depth_m();
    s.T_object_link = service::from_msg(c.T_object_link());
    const Eigen::Isometry3d T_world_object = service::from_msg(c.T_world_object());
    s.normal_object =
        (T_world_object.linear().transpose() * service::from_msg(c.normal_world())).normalized();
    const auto tip = fingertips.find(s.link);
    s.pushing_axis_link =
        tip != fingertips.end()
            ? tip->second
            : Eigen::Vector3d(-(s.T_object_link.linear().transpose() * s.normal_object));
    s.object_surface_distance_m = it->second;
  }
  out.resize(n);
}

void to_contact_forces(const msg::ContactSet& set, const std::vector<force::ContactSample>& samples,
                       const std::vector<force::ContactForceResult>& results,
                       const std::string& source_id, msg::ContactForces& out) {
  out.source_id(source_id);
  out.header(set.header());
  auto& forces = out.forces();
  // samples[i] came from the i-th hand contact of `set`, in order; at most
  // samples.size() forces come out.
  forces.resize(samples.size());
  std::size_t i = 0;
  for (const auto& c : set.contacts()) {
    if (i >= samples.size() || samples[i].link != c.link().c_str() ||
        samples[i].object != c.object().c_str()) {
      continue;
    }
    const auto& r = results[i];
    const Eigen::Isometry3d T_world_object = service::from_msg(c.T_world_object());
    msg::ContactForce& f = forces[i];
    f.link(c.link());
    f.object(c.object());
    f.point_world_m(c.point_world_m());
    f.normal_world(c.normal_world());
    service::to_msg(Eigen::Vector3d(T_world_object.linear() * r.pushing_axis_object),
                    f.pushing_axis_world());
    f.x_m(r.x_m);
    f.xdot_mps(r.xdot_mps);
    f.xddot_mps2(r.xddot_mps2);
    f.normal_force_n(r.normal_force_n);
    f.theta_rad(r.theta_rad);
    f.total_force_n(r.total_force_n);
    f.mu(r.mu);
    f.cone_satisfied(r.cone_satisfied);
    f.samples(static_cast<std::uint32_t>(r.samples));
    ++i;
  }
  forces.resize(i);
}

}  // namespace vdr::force_service
