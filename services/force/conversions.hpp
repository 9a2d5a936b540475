#pragma once
// ContactSet -> force::ContactSample, force::ContactForceResult -> ContactForces:
// the force service's only contact with the IDL types.

#include <vdr/force/contact.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/model/model.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/force.h>

#include <map>
#include <string>
#include <vector>

namespace vdr::force_service {

// D_o of eq. (2) per object name, m (from the objects' models).
using SurfaceDistances = std::map<std::string, double, std::less<>>;

// D_o of an object model: the distance from its origin to its surface along
// the approach direction, from its first collision primitive (sphere or
// cylinder: the radius; box: half its x edge). Throws std::invalid_argument
// naming the model's file when it has none of these.
double surface_distance_m(const model::Model& object);
// D_o of each object URDF, keyed by its root link's name (the object name in
// ContactSet). Throws what the loader throws, or as surface_distance_m.
SurfaceDistances load_surface_distances(const std::vector<std::string>& object_paths);

// The push axis (unit, link frame) of every fingertip link, from the hand
// description (docs/hand_model.md). Any other link is taken to push along the
// inward contact normal, so that its friction angle is 0.
using Fingertips = std::map<std::string, Eigen::Vector3d, std::less<>>;
Fingertips fingertips_of(const model::HandDescription& hand);

// One ContactSample per hand contact of `set` (object-support contacts are
// skipped: they carry no operator force). Time is the set's source stamp, s.
// Throws std::invalid_argument naming the object for an object without D_o.
void to_samples(const msg::ContactSet& set, const SurfaceDistances& surface_distances,
                const Fingertips& fingertips, std::vector<force::ContactSample>& out);

// ContactForces from the results, in the order of `samples`.
void to_contact_forces(const msg::ContactSet& set, const std::vector<force::ContactSample>& samples,
                       const std::vector<force::ContactForceResult>& results,
                       const std::string& source_id, msg::ContactForces& out);

}  // namespace vdr::force_service
