#include "conversions.hpp"

#include <vdr/service/common.hpp>

#include <algorithm>
#include <cmath>

namespace vdr::collision_service {

HandStateReader::HandStateReader(const model::Model& hand) : hand_(hand) {}

std::optional<std::string> HandStateReader::read(const msg::HandState& state,
                                                 kinematics::Workspace& ws) {
  const auto& links = state.links();
  bool same = links.size() == cached_names_.size();
  for (std::size_t i = 0; same && i < links.size(); ++i) same = links[i].link() == cached_names_[i];
  if (!same) {
    std::vector<std::string> names;
    std::vector<int> indices;
    std::vector<bool> seen(hand_.links().size(), false);
    for (const auto& l : links) {
      names.push_back(l.link().to_string());
      const int index = hand_.link_index(names.back());
      indices.push_back(index);
      if (index >= 0) seen[static_cast<std::size_t>(index)] = true;
    }
    for (const auto& link : hand_.links()) {
      if (!seen[static_cast<std::size_t>(link.index)]) {
        return "HandState has no pose for link '" + link.name + "' of " + hand_.name();
      }
    }
    cached_names_ = std::move(names);
    cached_index_ = std::move(indices);
  }
  for (const auto& l : links) {
    const auto& p = l.T_world_link();
    if (!service::is_finite(p)) return "link '" + l.link().to_string() + "': pose is not finite";
    if (auto problem = service::workspace_problem(p.position_m())) {
      return "link '" + l.link().to_string() + "': " + *problem;
    }
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (cached_index_[i] < 0) continue;
    ws.T_world_link[static_cast<std::size_t>(cached_index_[i])] =
        service::from_msg(links[i].T_world_link());
  }
  return std::nullopt;
}

namespace {
void fill_contact(const collision::Contact& c, const Eigen::Isometry3d& T_world_object,
                  msg::Contact& m) {
  service::assign_name(m.link(), c.link);
  service::assign_name(m.object(), c.object);
  service::to_msg(c.point_world_m, m.point_world_m());
  service::to_msg(c.normal_world, m.normal_world());
  m.depth_m(c.depth_m);
  service::to_msg(c.T_object_link, m.T_object_link());
  service::to_msg(T_world_object, m.T_world_object());
}

bool same_contact(const collision::Contact& a, const collision::Contact& b) {
  return a.kind == b.kind && a.link_index == b.link_index && a.object_index == b.object_index &&
         a.link.data() == b.link.data() && a.link.size() == b.link.size() &&
         a.object.data() == b.object.data() && a.object.size() == b.object.size() &&
         a.depth_m == b.depth_m && a.point_world_m == b.point_world_m &&
         a.normal_world == b.normal_world && a.T_object_link.matrix() == b.T_object_link.matrix();
}

// Common to both forms: header, the bound, the links in contact. Returns the
// number of contacts carried.
std::size_t fill_frame(const collision::ContactSet& contacts, const std::string& source_id,
                       const msg::Header& header, msg::ContactSet& out) {
  out.source_id(source_id);
  out.header(header);
  // Over the IDL bound the first kMaxContacts go (hand-object contacts are
  // sorted first) and the rest are counted, never silently cut.
  const std::size_t carried = std::min<std::size_t>(contacts.contacts.size(), msg::kMaxContacts);
  out.dropped_contacts(static_cast<std::uint32_t>(contacts.contacts.size() - carried));
  // Filled in place: resize keeps the elements' storage, fields are assigned.
  out.contacts().resize(carried);
  auto& red = out.links_in_contact();
  // At most one entry per hand link, and the model has at most kMaxLinks.
  red.resize(std::min<std::size_t>(contacts.links_in_contact.size(), msg::kMaxLinks));
  for (std::size_t i = 0; i < red.size(); ++i) {
    service::assign_name(red[i], contacts.links_in_contact[i]);
  }
  return carried;
}
}  // namespace

void to_contact_set(const collision::ContactSet& contacts,
                    const std::vector<Eigen::Isometry3d>& T_world_body,
                    const std::string& source_id, const msg::Header& header, msg::ContactSet& out) {
  const std::size_t carried = fill_frame(contacts, source_id, header, out);
  for (std::size_t i = 0; i < carried; ++i) {
    const auto& c = contacts.contacts[i];
    fill_contact(c, T_world_body[static_cast<std::size_t>(c.object_index)], out.contacts()[i]);
  }
}

void ContactSetFiller::fill(const collision::ContactSet& contacts,
                            const std::vector<Eigen::Isometry3d>& T_world_body,
                            const std::string& source_id, const msg::Header& header,
                            msg::ContactSet& out) {
  const std::size_t carried = fill_frame(contacts, source_id, header, out);
  if (previous_.size() < carried) {
    previous_.resize(carried);
    previous_T_world_object_.resize(carried);
    valid_.resize(carried, false);
  }
  for (std::size_t i = 0; i < carried; ++i) {
    const auto& c = contacts.contacts[i];
    const Eigen::Isometry3d& T = T_world_body[static_cast<std::size_t>(c.object_index)];
    // Element i already holds exactly this contact: objects at rest on a
    // support give the same contacts cycle after cycle.
    if (valid_[i] && same_contact(previous_[i], c) &&
        previous_T_world_object_[i].matrix() == T.matrix()) {
      continue;
    }
    fill_contact(c, T, out.contacts()[i]);
    previous_[i] = c;
    previous_T_world_object_[i] = T;
    valid_[i] = true;
  }
  // Elements past the end were dropped by the resize: a later one at that
  // index is new, whatever it held before.
  for (std::size_t i = carried; i < valid_.size(); ++i) valid_[i] = false;
}

std::optional<std::string> check_object_state(const msg::ObjectState& state) {
  if (!service::is_finite(state.T_world_object()) || !service::is_finite(state.T_parent_object())) {
    return std::string("pose is not finite");
  }
  return service::workspace_problem(state.T_world_object().position_m());
}

}  // namespace vdr::collision_service
