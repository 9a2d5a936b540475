// The services' conversions carry every value between the generated IDL
// types and the libraries' types: each is checked by a round trip or against
// the input it came from.

#include "collision/conversions.hpp"
#include "force/conversions.hpp"
#include "glove/conversions.hpp"
#include "grasp/conversions.hpp"
#include "kinematics/conversions.hpp"

#include <vdr/service/common.hpp>

#include <gtest/gtest.h>

#include "conversion_inputs.hpp"

namespace vdr {
namespace {

void expect_pose_near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_LT((a.translation() - b.translation()).norm(), 1e-12);
  EXPECT_LT((a.linear() - b.linear()).norm(), 1e-12);
}

TEST(ServiceConversions, PoseRoundTripInPlace) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.1, -2.0, 3.5);
  msg::Pose pose;
  service::to_msg(T, pose);
  expect_pose_near(service::from_msg(pose), T);
  expect_pose_near(service::from_msg(service::to_msg(T)), T);
}

TEST(ServiceConversions, AssignNameCutsAtTheBound) {
  msg::Name name;
  service::assign_name(name, std::string(60, 'x'));
  EXPECT_EQ(name.to_string(), std::string(48, 'x'));
  service::assign_name(name, "palm");  // shorter than before: no leftovers
  EXPECT_EQ(name.to_string(), "palm");
}

TEST(ServiceConversions, GloveSampleToHandCommandAndBack) {
  const model::Model hand = test::shipped_hand();
  const glove::GloveSample sample = test::glove_sample(hand, 0.25, 0.4);
  msg::HandCommand cmd;
  glove_service::to_hand_command(sample, "glove", 7, 1000, 2000, cmd);
  EXPECT_EQ(cmd.header().sequence_number(), 7u);
  EXPECT_EQ(cmd.header().source_stamp_ns(), 1000u);
  EXPECT_EQ(cmd.header().stages().glove_ns(), 2000u);
  EXPECT_EQ(cmd.header().stages().kinematics_ns(), 0u);
  ASSERT_EQ(cmd.joints().size(), sample.joints.size());
  EXPECT_EQ(cmd.segment(), msg::SEGMENT_GRASP);
  EXPECT_DOUBLE_EQ(cmd.closure(), 0.5);

  // Kinematics reads it back: every joint lands at its q index, the wrist is the sample's.
  kinematics_service::CommandMapper mapper(hand);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
  Eigen::Isometry3d T_world_root = Eigen::Isometry3d::Identity();
  ASSERT_FALSE(mapper.apply(cmd, q, T_world_root).has_value());
  for (Eigen::Index i = 0; i < q.size(); ++i) EXPECT_DOUBLE_EQ(q[i], 0.25);
  expect_pose_near(T_world_root, sample.T_world_wrist);
}

TEST(ServiceConversions, HandStateCarriesEveryLinkToCollision) {
  const model::Model hand = test::shipped_hand();
  kinematics::Workspace ws(hand);
  Eigen::VectorXd q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, 0.0, 0.2);
  kinematics::forward_kinematics(hand, T, q, ws);
  std::vector<bool> clamped(static_cast<std::size_t>(hand.num_positions()), false);
  clamped[0] = true;
  msg::HandState state;
  kinematics_service::to_hand_state(hand, ws, clamped, state);
  EXPECT_EQ(state.links().size(), hand.links().size());
  EXPECT_EQ(state.clamped_count(), 1u);

  kinematics::Workspace read_back(hand);
  collision_service::HandStateReader reader(hand);
  ASSERT_FALSE(reader.read(state, read_back).has_value());
  for (const auto& link : hand.links()) {
    const auto i = static_cast<std::size_t>(link.index);
    expect_pose_near(read_back.T_world_link[i], ws.T_world_link[i]);
  }
  // A second, different configuration reuses the message: names stay, values change.
  q.setZero();
  hand.clamp(q);
  kinematics::forward_kinematics(hand, T, q, ws);
  kinematics_service::to_hand_state(hand, ws, clamped, state);
  ASSERT_FALSE(reader.read(state, read_back).has_value());
  for (const auto& link : hand.links()) {
    const auto i = static_cast<std::size_t>(link.index);
    EXPECT_EQ(state.links()[i].link().to_string(), link.name);
    expect_pose_near(read_back.T_world_link[i], ws.T_world_link[i]);
  }
}

TEST(ServiceConversions, ContactSetToForceSamples) {
  const test::ContactNames names;
  const collision::ContactSet contacts = test::contact_set(names, 0.002);
  std::vector<Eigen::Isometry3d> T_world_body(2, Eigen::Isometry3d::Identity());
  T_world_body[0].translation() = Eigen::Vector3d(0.5, 0.0, 0.1);
  msg::Header header;
  header.sequence_number(3);
  header.source_stamp_ns(2'500'000'000ULL);
  msg::ContactSet set;
  collision_service::to_contact_set(contacts, T_world_body, "collision", header, set);
  ASSERT_EQ(set.contacts().size(), 4u);
  ASSERT_EQ(set.links_in_contact().size(), 3u);
  EXPECT_EQ(set.links_in_contact()[1].to_string(), "index_tip");
  EXPECT_EQ(set.contacts()[3].object().to_string(), "table");
  EXPECT_EQ(set.header().sequence_number(), 3u);

  std::vector<force::ContactSample> samples;
  force_service::Fingertips tips;
  for (const std::string& link : names.links) tips.emplace(link, Eigen::Vector3d::UnitZ());
  force_service::to_samples(set, {{"cylinder", 0.03}}, tips, samples);
  ASSERT_EQ(samples.size(), 3u);  // the object on the table carries no operator force
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& c = contacts.contacts[i];
    EXPECT_EQ(samples[i].link, names.links[i]);
    EXPECT_EQ(samples[i].object, "cylinder");
    EXPECT_DOUBLE_EQ(samples[i].exact_depth_m, 0.002);
    EXPECT_DOUBLE_EQ(samples[i].time_s, 2.5);
    expect_pose_near(samples[i].T_object_link, c.T_object_link);
    EXPECT_LT((samples[i].normal_object - c.normal_world).norm(), 1e-12);
    EXPECT_EQ(samples[i].pushing_axis_link, Eigen::Vector3d::UnitZ());  // fingertips
  }

  std::vector<force::ContactForceResult> results(samples.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    results[i].normal_force_n = 1.0 + static_cast<double>(i);
    results[i].pushing_axis_object = Eigen::Vector3d::UnitX();
    results[i].samples = 2;
  }
  msg::ContactForces forces;
  force_service::to_contact_forces(set, samples, results, "force", forces);
  ASSERT_EQ(forces.forces().size(), 3u);
  EXPECT_EQ(forces.forces()[2].link().to_string(), "middle_tip");
  EXPECT_DOUBLE_EQ(forces.forces()[2].normal_force_n(), 3.0);
  EXPECT_EQ(forces.forces()[2].samples(), 2u);

  std::vector<grasp::ContactInput> inputs;
  grasp_service::to_contact_inputs(forces, inputs);
  ASSERT_EQ(inputs.size(), 3u);
  EXPECT_EQ(inputs[0].link, "thumb_tip");
  EXPECT_DOUBLE_EQ(inputs[1].normal_force_n, 2.0);
  EXPECT_LT((inputs[2].normal_world - contacts.contacts[2].normal_world).norm(), 1e-12);

  // Fewer contacts next cycle: the messages shrink, nothing stale is left.
  collision::ContactSet fewer = contacts;
  fewer.contacts.erase(fewer.contacts.begin());
  fewer.links_in_contact.erase(fewer.links_in_contact.begin());
  collision_service::to_contact_set(fewer, T_world_body, "collision", header, set);
  EXPECT_EQ(set.contacts().size(), 3u);
  force_service::to_samples(set, {{"cylinder", 0.03}}, tips, samples);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].link, "index_tip");
}

// Which links are fingertips, and the way each pushes, comes from the hand
// description: no name rule.
TEST(ServiceConversions, FingertipsPushAlongTheirDescribedAxisOtherLinksAlongTheNormal) {
  const test::ContactNames names;
  const collision::ContactSet contacts = test::contact_set(names, 0.002);
  const std::vector<Eigen::Isometry3d> T_world_body(2, Eigen::Isometry3d::Identity());
  msg::Header header;
  msg::ContactSet set;
  collision_service::to_contact_set(contacts, T_world_body, "collision", header, set);
  model::HandDescription hand;
  hand.fingertips.push_back({names.links[0], "thumb", Eigen::Vector3d::UnitX()});
  const force_service::Fingertips tips = force_service::fingertips_of(hand);
  std::vector<force::ContactSample> samples;
  force_service::to_samples(set, {{"cylinder", 0.03}}, tips, samples);
  ASSERT_EQ(samples.size(), 3u);
  EXPECT_EQ(samples[0].pushing_axis_link, Eigen::Vector3d::UnitX());
  for (std::size_t i = 1; i < 3; ++i) {  // "index_tip", "middle_tip": not in the description
    const Eigen::Vector3d inward =
        -(samples[i].T_object_link.linear().transpose() * samples[i].normal_object);
    EXPECT_LT((samples[i].pushing_axis_link - inward).norm(), 1e-12) << samples[i].link;
  }
}

// The filler skips elements it filled from the same contact last cycle: its
// message must always equal a fresh conversion, whatever changes between cycles.
TEST(ServiceConversions, ContactSetFillerEqualsAFreshConversionEveryCycle) {
  const test::ContactNames names;
  const collision::ContactSet base = test::contact_set(names, 0.002);
  std::vector<Eigen::Isometry3d> T_world_body(2, Eigen::Isometry3d::Identity());
  collision_service::ContactSetFiller filler;
  msg::ContactSet filled;
  msg::Header header;
  for (int cycle = 0; cycle < 12; ++cycle) {
    collision::ContactSet set = base;
    if (cycle % 3 == 1) set.contacts[1].depth_m += 1e-4 * cycle;       // a finger presses on
    if (cycle == 5) set.contacts.erase(set.contacts.begin());          // one lets go
    if (cycle == 7) set.contacts.push_back(set.contacts.back());       // one more touches
    if (cycle >= 9) T_world_body[1].translation().x() = 0.01 * cycle;  // the table moves
    header.sequence_number(static_cast<std::uint64_t>(cycle));
    filler.fill(set, T_world_body, "collision", header, filled);
    msg::ContactSet fresh;
    collision_service::to_contact_set(set, T_world_body, "collision", header, fresh);
    EXPECT_TRUE(filled == fresh) << "cycle " << cycle;
  }
}

TEST(ServiceConversions, AContactSetAboveTheBoundIsCutAndSaysSo) {
  const test::ContactNames names;
  collision::ContactSet contacts = test::contact_set(names, 0.001);
  const collision::Contact rest = contacts.contacts.back();
  while (contacts.contacts.size() < msg::kMaxContacts + 44) contacts.contacts.push_back(rest);
  const std::vector<Eigen::Isometry3d> T_world_body(2, Eigen::Isometry3d::Identity());
  msg::ContactSet set;
  collision_service::to_contact_set(contacts, T_world_body, "collision", msg::Header(), set);
  EXPECT_EQ(set.contacts().size(), msg::kMaxContacts);
  EXPECT_EQ(set.dropped_contacts(), 44u);
  // The hand contacts, sorted first, are all carried.
  for (std::size_t i = 0; i < names.links.size(); ++i) {
    EXPECT_EQ(set.contacts()[i].link().to_string(), names.links[i]);
  }
  contacts.contacts.resize(4);
  collision_service::to_contact_set(contacts, T_world_body, "collision", msg::Header(), set);
  EXPECT_EQ(set.contacts().size(), 4u);
  EXPECT_EQ(set.dropped_contacts(), 0u);
}

TEST(ServiceConversions, GraspOutputsToMessages) {
  grasp::GraspOutput o;
  o.segment = core::Segment::kTranslate;
  o.stable = true;
  o.attached = true;
  o.epsilon = 0.25;
  o.force_closure = true;
  o.object.parent = "palm";
  o.object.attached = true;
  o.object.T_parent_object.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  o.object.T_world_object.translation() = Eigen::Vector3d(0.5, 0.0, 0.2);
  msg::Header header;
  header.sequence_number(11);
  msg::GraspStatus status;
  grasp_service::to_grasp_status(o, "grasp", "cylinder", header, status);
  EXPECT_EQ(status.segment(), msg::SEGMENT_TRANSLATE);
  EXPECT_TRUE(status.attached());
  EXPECT_EQ(status.parent_frame().to_string(), "palm");
  EXPECT_DOUBLE_EQ(status.epsilon_quality(), 0.25);

  msg::ObjectState state;
  grasp_service::to_object_state(o.object, "grasp", "cylinder", header, state);
  EXPECT_EQ(state.object_id().to_string(), "cylinder");
  expect_pose_near(service::from_msg(state.T_parent_object()), o.object.T_parent_object);
  expect_pose_near(service::from_msg(state.T_world_object()), o.object.T_world_object);

  grasp::GraspEvent e;
  e.kind = grasp::EventKind::kAttached;
  e.from = core::Segment::kGrasp;
  e.to = core::Segment::kTranslate;
  e.reason = std::string(200, 'r');
  msg::GraspEvent event;
  grasp_service::to_grasp_event(e, "grasp", "cylinder", header, event);
  EXPECT_EQ(event.kind(), msg::EVENT_ATTACHED);
  EXPECT_EQ(event.to_segment(), msg::SEGMENT_TRANSLATE);
  EXPECT_EQ(event.reason().to_string(), std::string(160, 'r'));
}

}  // namespace
}  // namespace vdr
