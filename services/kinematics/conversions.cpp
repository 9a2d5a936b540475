#include "conversions.hpp"

#include <vdr/service/common.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vdr::kinematics_service {

CommandMapper::CommandMapper(const model::Model& model) : model_(model) {}

std::optional<CommandError> CommandMapper::apply(const msg::HandCommand& command,
                                                 Eigen::VectorXd& q,
                                                 Eigen::Isometry3d& T_world_root) {
  const auto& joints = command.joints();
  bool same_names = joints.size() == cached_names_.size();
  for (std::size_t i = 0; same_names && i < joints.size(); ++i) {
    same_names = joints[i].joint() == cached_names_[i];
  }
  if (!same_names) {
    std::vector<std::string> names;
    std::vector<int> indices;
    for (const auto& j : joints) {
      const int index = model_.joint_index(j.joint().to_string());
      if (index < 0) return CommandError{"unknown joint '" + j.joint().to_string() + "'"};
      const int qi = model_.joints()[static_cast<std::size_t>(index)].q_index;
      if (qi < 0)
        return CommandError{"joint '" + j.joint().to_string() + "' is fixed or coupled (mimic)"};
      names.push_back(j.joint().to_string());
      indices.push_back(qi);
    }
    cached_names_ = std::move(names);
    cached_q_index_ = std::move(indices);
  }
  for (const auto& j : joints) {
    if (!std::isfinite(j.position_rad())) {
      return CommandError{"joint '" + j.joint().to_string() + "': position is not finite"};
    }
  }
  const auto& p = command.T_world_wrist();
  if (!service::is_finite(p)) return CommandError{"wrist pose is not finite"};
  const auto& o = p.orientation();
  const double norm2 = o.x() * o.x() + o.y() * o.y() + o.z() * o.z() + o.w() * o.w();
  if (std::abs(norm2 - 1.0) > 1e-6)
    return CommandError{"wrist orientation is not a unit quaternion"};
  if (auto problem = service::workspace_problem(p.position_m())) {
    return CommandError{"wrist " + *problem};
  }
  for (std::size_t i = 0; i < joints.size(); ++i) {
    q[cached_q_index_[i]] = joints[i].position_rad();
  }
  T_world_root = service::from_msg(p);
  return std::nullopt;
}

void to_hand_state(const model::Model& model, const kinematics::Workspace& ws,
                   const std::vector<bool>& clamped, msg::HandState& out) {
  // Filled in place: after the first sample the sequences keep their size
  // and the names are already there, so a cycle assigns numbers only.
  auto& joints = out.joints();
  std::size_t n = 0;
  for (const auto& joint : model.joints()) n += joint.type == model::JointType::kFixed ? 0 : 1;
  joints.resize(n);
  std::uint32_t clamped_count = 0;
  std::size_t i = 0;
  for (const auto& joint : model.joints()) {
    if (joint.type == model::JointType::kFixed) continue;
    auto& jp = joints[i++];
    if (!(jp.joint() == joint.name)) jp.joint() = joint.name;
    jp.position_rad(ws.joint_positions[joint.index]);
    const bool c = joint.q_index >= 0 && clamped[static_cast<std::size_t>(joint.q_index)];
    jp.clamped(c);
    clamped_count += c ? 1 : 0;
  }
  out.clamped_count(clamped_count);
  auto& links = out.links();
  links.resize(model.links().size());
  for (const auto& link : model.links()) {
    auto& lp = links[static_cast<std::size_t>(link.index)];
    if (!(lp.link() == link.name)) lp.link() = link.name;
    service::to_msg(ws.T_world_link[static_cast<std::size_t>(link.index)], lp.T_world_link());
  }
}

void check_fits_hand_state(const model::Model& hand) {
  const std::string where = hand.source() + ": ";
  if (hand.links().size() > msg::kMaxLinks) {
    throw std::invalid_argument(where + std::to_string(hand.links().size()) +
                                " links; a HandState carries at most " +
                                std::to_string(msg::kMaxLinks) + " (idl/common.idl kMaxLinks)");
  }
  if (hand.actuated_joints().size() > msg::kMaxJoints) {
    throw std::invalid_argument(where + std::to_string(hand.actuated_joints().size()) +
                                " actuated joints; a HandCommand carries at most " +
                                std::to_string(msg::kMaxJoints) + " (idl/common.idl kMaxJoints)");
  }
  const auto check_name = [&](const std::string& kind, const std::string& name) {
    if (name.size() > msg::kNameLength) {
      throw std::invalid_argument(where + kind + " '" + name + "' has " +
                                  std::to_string(name.size()) + " characters; names on the wire " +
                                  "have at most " + std::to_string(msg::kNameLength) +
                                  " (idl/common.idl kNameLength)");
    }
  };
  for (const auto& link : hand.links()) check_name("link", link.name);
  for (const auto& joint : hand.joints()) check_name("joint", joint.name);
}

Stage::Stage(const model::Model& hand)
    : hand_((check_fits_hand_state(hand), hand)),
      ws_(hand),
      mapper_(hand),
      q_(Eigen::VectorXd::Zero(hand.num_positions())),
      lower_(hand.lower_limits()),
      upper_(hand.upper_limits()),
      clamped_(static_cast<std::size_t>(hand.num_positions()), false) {
  hand.clamp(q_);
  q_clamped_ = q_;
}

std::optional<CommandError> Stage::process(const msg::HandCommand& command,
                                           const std::string& source_id, msg::HandState& out) {
  if (auto error = mapper_.apply(command, q_, T_world_root_)) return error;
  for (Eigen::Index i = 0; i < q_.size(); ++i) {
    q_clamped_[i] = std::clamp(q_[i], lower_[i], upper_[i]);
    clamped_[static_cast<std::size_t>(i)] = q_clamped_[i] != q_[i];
  }
  kinematics::forward_kinematics(hand_, T_world_root_, q_clamped_, ws_);
  out.source_id(source_id);
  out.header(command.header());
  to_hand_state(hand_, ws_, clamped_, out);
  return std::nullopt;
}

CommandSourceGate::CommandSourceGate(double takeover_after_s)
    : takeover_after_s_(takeover_after_s) {
  if (!(takeover_after_s > 0.0) || !std::isfinite(takeover_after_s)) {
    throw std::invalid_argument("CommandSourceGate: takeover_after_s must be > 0 and finite");
  }
}

CommandSourceGate::Verdict CommandSourceGate::admit(const dds::WriterGuid& writer,
                                                    std::uint64_t sequence, double now_s) {
  const bool followed_is_silent = !(now_s - last_accepted_s_ < takeover_after_s_);
  if (writers_followed_ == 0 || (writer != writer_ && followed_is_silent)) {
    ++writers_followed_;
    writer_ = writer;
  } else if (writer != writer_) {
    return Verdict::kOtherWriter;
  } else if (!(sequence > sequence_)) {
    return Verdict::kSequenceNotAfter;
  }
  sequence_ = sequence;
  last_accepted_s_ = now_s;
  return Verdict::kAccepted;
}

}  // namespace vdr::kinematics_service
