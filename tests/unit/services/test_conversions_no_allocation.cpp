// Every stage's conversions, in the steady state, touch no heap: once the
// outgoing message (and the library-side vectors) have their size, a cycle
// only assigns fields. This binary links a counting global operator new
// (tests/unit/support); each test warms up with one cycle, then counts 100.

#include "collision/conversions.hpp"
#include "force/conversions.hpp"
#include "glove/conversions.hpp"
#include "grasp/conversions.hpp"
#include "kinematics/conversions.hpp"

#include <gtest/gtest.h>

#include "conversion_inputs.hpp"
#include "counting_new.hpp"

namespace vdr {
namespace {

constexpr int kCycles = 100;

TEST(ServiceConversionsHeap, CounterSeesAMessageThatGrows) {
  // The counter sees the allocations of a generated sequence: the test can fail.
  msg::HandState state;
  const long before = test::allocation_count();
  state.links().resize(10);
  EXPECT_GE(test::allocation_count() - before, 1);
}

TEST(ServiceConversionsHeap, Glove) {
  const model::Model hand = test::shipped_hand();
  glove::GloveSample sample = test::glove_sample(hand, 0.1, 0.3);
  msg::HandCommand cmd;
  glove_service::to_hand_command(sample, "glove", 1, 1, 1, cmd);
  const long before = test::allocation_count();
  for (int n = 0; n < kCycles; ++n) {
    sample.joints[0].position_rad = 0.001 * n;
    glove_service::to_hand_command(sample, "glove", 2 + n, 100 + n, 200 + n, cmd);
  }
  EXPECT_EQ(test::allocation_count() - before, 0);
  EXPECT_DOUBLE_EQ(cmd.joints()[0].position_rad(), 0.001 * (kCycles - 1));
}

TEST(ServiceConversionsHeap, Kinematics) {
  const model::Model hand = test::shipped_hand();
  const glove::GloveSample sample = test::glove_sample(hand, 0.2, 0.3);
  msg::HandCommand cmd;
  glove_service::to_hand_command(sample, "glove", 1, 1, 1, cmd);
  kinematics_service::CommandMapper mapper(hand);
  kinematics::Workspace ws(hand);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  std::vector<bool> clamped(static_cast<std::size_t>(hand.num_positions()), false);
  msg::HandState state;
  auto cycle = [&] {
    ASSERT_FALSE(mapper.apply(cmd, q, T).has_value());
    kinematics::forward_kinematics(hand, T, q, ws);
    kinematics_service::to_hand_state(hand, ws, clamped, state);
  };
  cycle();
  const long before = test::allocation_count();
  for (int n = 0; n < kCycles; ++n) {
    cmd.joints()[0].position_rad(0.001 * n);
    cycle();
  }
  EXPECT_EQ(test::allocation_count() - before, 0);
  EXPECT_EQ(state.links().size(), hand.links().size());
}

TEST(ServiceConversionsHeap, CollisionForceAndGrasp) {
  const model::Model hand = test::shipped_hand();
  kinematics::Workspace ws(hand);
  Eigen::VectorXd q = 0.5 * (hand.lower_limits() + hand.upper_limits());
  kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), q, ws);
  std::vector<bool> clamped(static_cast<std::size_t>(hand.num_positions()), false);
  msg::HandState state;
  kinematics_service::to_hand_state(hand, ws, clamped, state);

  // Names past std::string's small-string buffer (15 characters), as
  // published hands have them: a copy of one into a fresh string allocates.
  test::ContactNames names;
  names.links = {"right_hand_thumb_distal_tip", "right_hand_index_distal_tip",
                 "right_hand_middle_distal_tip"};
  names.object = "cylinder_of_the_side_grasp";
  const collision::ContactSet contacts = test::contact_set(names, 0.002);
  const std::vector<Eigen::Isometry3d> T_world_body(2, Eigen::Isometry3d::Identity());
  const force_service::SurfaceDistances distances{{names.object, 0.03}};
  force_service::Fingertips tips;
  for (const std::string& link : names.links) tips.emplace(link, Eigen::Vector3d::UnitZ());
  collision_service::HandStateReader reader(hand);
  kinematics::Workspace read_back(hand);
  msg::Header header;
  msg::ContactSet set, filled;
  collision_service::ContactSetFiller filler;
  std::vector<force::ContactSample> samples;
  std::vector<force::ContactForceResult> results(3);
  msg::ContactForces forces;
  std::vector<grasp::ContactInput> inputs;
  grasp::GraspOutput output;
  output.object.parent = "right_hand_palm_link_frame";
  grasp::GraspEvent event;
  event.reason = "stable for 0.1 s >= hold_s 0.1 s: (a) contact count margin 1 contacts";
  msg::GraspStatus status;
  msg::GraspEvent event_msg;
  msg::ObjectState object;
  const std::string source = "collision_on_the_space_segment", cylinder = names.object;

  auto cycle = [&](int n) {
    header.sequence_number(static_cast<std::uint64_t>(n));
    ASSERT_FALSE(reader.read(state, read_back).has_value());
    collision_service::to_contact_set(contacts, T_world_body, source, header, set);
    filler.fill(contacts, T_world_body, source, header, filled);
    force_service::to_samples(set, distances, tips, samples);
    ASSERT_EQ(samples.size(), 3u);
    force_service::to_contact_forces(set, samples, results, source, forces);
    grasp_service::to_contact_inputs(forces, inputs);
    grasp_service::to_grasp_status(output, source, cylinder, header, status);
    grasp_service::to_grasp_event(event, source, cylinder, header, event_msg);
    grasp_service::to_object_state(output.object, source, cylinder, header, object);
  };
  cycle(0);
  const long before = test::allocation_count();
  for (int n = 1; n <= kCycles; ++n) cycle(n);
  EXPECT_EQ(test::allocation_count() - before, 0);
  EXPECT_EQ(inputs.size(), 3u);
  EXPECT_EQ(object.header().sequence_number(), static_cast<std::uint64_t>(kCycles));
}

}  // namespace
}  // namespace vdr
