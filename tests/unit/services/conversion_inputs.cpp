#include "conversion_inputs.hpp"

#include <cmath>

namespace vdr::test {

model::Model shipped_hand() {
  return model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf");
}

glove::GloveSample glove_sample(const model::Model& hand, double value, double x) {
  glove::GloveSample s;
  s.time_s = value;
  s.T_world_wrist.translation() = Eigen::Vector3d(x, 0.1, 0.2);
  s.T_world_wrist.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const auto& joint : hand.joints()) {
    if (joint.q_index >= 0) s.joints.push_back({joint.name, value});
  }
  s.segment = core::Segment::kGrasp;
  s.closure = 0.5;
  return s;
}

collision::ContactSet contact_set(const ContactNames& names, double depth) {
  collision::ContactSet set;
  for (std::size_t i = 0; i < names.links.size(); ++i) {
    collision::Contact c;
    c.kind = collision::ContactKind::kHandObject;
    c.link_index = static_cast<int>(i) + 3;
    c.object_index = 0;
    c.link = names.links[i];
    c.object = names.object;
    const double angle = 2.0 * M_PI * static_cast<double>(i) / 3.0;
    c.normal_world = Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
    c.point_world_m = Eigen::Vector3d(0.5, 0.0, 0.1) + 0.03 * c.normal_world;
    c.depth_m = depth;
    c.T_object_link.translation() = 0.03 * c.normal_world;
    set.contacts.push_back(c);
    set.links_in_contact.push_back(c.link);
  }
  collision::Contact rest;
  rest.kind = collision::ContactKind::kObjectSupport;
  rest.link_index = 0;
  rest.object_index = 1;
  rest.link = names.object;
  rest.object = names.support;
  rest.normal_world = Eigen::Vector3d::UnitZ();
  rest.depth_m = depth;
  set.contacts.push_back(rest);
  return set;
}

}  // namespace vdr::test
