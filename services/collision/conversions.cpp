#include "conversions.hpp"

#include <vdr/service/common.hpp>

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
    for (double v :
         {p.position_m().x(), p.position_m().y(), p.position_m().z(), p.orientation().x(),
          p.orientation().y(), p.orientation().z(), p.orientation().w()}) {
      if (!std::isfinite(v)) return "link '" + l.link().to_string() + "': pose is not finite";
    }
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (cached_index_[i] < 0) continue;
    ws.T_world_link[static_cast<std::size_t>(cached_index_[i])] =
        service::from_msg(links[i].T_world_link());
  }
  return std::nullopt;
}

void to_contact_set(const collision::ContactSet& contacts,
                    const std::vector<Eigen::Isometry3d>& T_world_body,
                    const std::string& source_id, const msg::Header& header, msg::ContactSet& out) {
  out.source_id(source_id);
  out.header(header);
  // Filled in place: resize keeps the elements' storage, fields are assigned.
  auto& list = out.contacts();
  list.resize(contacts.contacts.size());
  for (std::size_t i = 0; i < contacts.contacts.size(); ++i) {
    const auto& c = contacts.contacts[i];
    auto& m = list[i];
    service::assign_name(m.link(), c.link);
    service::assign_name(m.object(), c.object);
    service::to_msg(c.point_world_m, m.point_world_m());
    service::to_msg(c.normal_world, m.normal_world());
    m.depth_m(c.depth_m);
    service::to_msg(c.T_object_link, m.T_object_link());
    service::to_msg(T_world_body[static_cast<std::size_t>(c.object_index)], m.T_world_object());
  }
  auto& red = out.links_in_contact();
  red.resize(contacts.links_in_contact.size());
  for (std::size_t i = 0; i < contacts.links_in_contact.size(); ++i) {
    service::assign_name(red[i], contacts.links_in_contact[i]);
  }
}

}  // namespace vdr::collision_service
