#pragma once
// HandState -> FK workspace, collision::ContactSet -> msg::ContactSet: the
// collision service's only contact with the IDL types.

#include <vdr/collision/contact.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>

#include <vdr_idl/contact.h>
#include <vdr_idl/grasp.h>
#include <vdr_idl/hand.h>

#include <optional>
#include <string>
#include <vector>

namespace vdr::collision_service {

// Copies the link poses of a HandState into `ws`, matching links by name (the
// name order is cached: a stream of one model costs one comparison per link).
// Returns an error text, leaving `ws` unchanged, when a link of the model is
// missing or a pose is not finite.
class HandStateReader {
 public:
  explicit HandStateReader(const model::Model& hand);
  std::optional<std::string> read(const msg::HandState& state, kinematics::Workspace& ws);

 private:
  const model::Model& hand_;
  std::vector<std::string> cached_names_;  // link names of the last accepted state, in its order
  std::vector<int> cached_index_;          // model link index of cached_names_[i], -1 if unknown
};

// Why an ObjectState must not move an object, or nullopt: a pose that is not
// finite, or a world position outside the workspace (vdr/core/workspace.hpp).
// Such a state is ignored and counted, never acted on.
std::optional<std::string> check_object_state(const msg::ObjectState& state);

// `T_world_body[i]` is the pose of scene object i (graspable objects, then
// supports). Above msg::kMaxContacts, the first kMaxContacts contacts (hand
// contacts are sorted first) are carried and `dropped_contacts` says how many
// were not.
void to_contact_set(const collision::ContactSet& contacts,
                    const std::vector<Eigen::Isometry3d>& T_world_body,
                    const std::string& source_id, const msg::Header& header, msg::ContactSet& out);

// The same, for one outgoing message filled cycle after cycle (the service's):
// an element whose contact and object pose are exactly those it was filled
// from last time is left as it is, so that objects resting on a table cost a
// comparison per cycle, not a conversion. `out` must be the message the
// previous call filled (or a fresh one with a fresh filler).
class ContactSetFiller {
 public:
  void fill(const collision::ContactSet& contacts,
            const std::vector<Eigen::Isometry3d>& T_world_body, const std::string& source_id,
            const msg::Header& header, msg::ContactSet& out);

 private:
  std::vector<collision::Contact> previous_;  // what element i was filled from
  std::vector<Eigen::Isometry3d> previous_T_world_object_;
  std::vector<bool> valid_;
};

}  // namespace vdr::collision_service
