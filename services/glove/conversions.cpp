#include "conversions.hpp"

#include <vdr/service/common.hpp>

#include <algorithm>
#include <cmath>

namespace vdr::glove_service {

void to_hand_command(const glove::GloveSample& sample, const std::string& source_id,
                     std::uint64_t sequence_number, std::uint64_t source_stamp_ns,
                     std::uint64_t publish_stamp_ns, msg::HandCommand& out) {
  out.source_id(source_id);
  auto& header = out.header();
  header.sequence_number(sequence_number);
  header.source_stamp_ns(source_stamp_ns);
  header.stages() = msg::StageStamps();
  header.stages().glove_ns(publish_stamp_ns);
  service::to_msg(sample.T_world_wrist, out.T_world_wrist());
  auto& joints = out.joints();
  joints.resize(sample.joints.size());
  for (std::size_t i = 0; i < sample.joints.size(); ++i) {
    joints[i].joint(sample.joints[i].joint);
    joints[i].position_rad(sample.joints[i].position_rad);
  }
  out.segment(static_cast<msg::Segment>(static_cast<int>(sample.segment)));
  out.closure(std::isnan(sample.closure) ? -1.0 : sample.closure);
}

double fingertip_force_n(const msg::ContactForces& forces, const std::string& object,
                         const std::vector<std::string>& fingertip_links) {
  double sum_n = 0.0;
  for (const auto& f : forces.forces()) {
    if (f.object() != object) continue;
    const std::string link = f.link().to_string();
    if (std::find(fingertip_links.begin(), fingertip_links.end(), link) != fingertip_links.end()) {
      sum_n += f.normal_force_n();
    }
  }
  return sum_n;
}

}  // namespace vdr::glove_service
