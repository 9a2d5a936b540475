// The logic the services drive, out of their mains: the kinematics stage, the
// collision world of a scene and the placement of attached objects, the force
// stage's surface distances, the grasp service's object model, supports and
// palm history, and the glove's perception inbox.

#include "collision/bodies.hpp"
#include "collision/conversions.hpp"
#include "collision/feedback_gate.hpp"
#include "force/conversions.hpp"
#include "glove/conversions.hpp"
#include "grasp/checkpoint.hpp"
#include "grasp/world.hpp"
#include "kinematics/conversions.hpp"

#include <vdr/collision/object_placement.hpp>
#include <vdr/glove/perception_inbox.hpp>
#include <vdr/scene/scene.hpp>
#include <vdr/service/common.hpp>
#include <vdr/service/package_path_option.hpp>

#include <vdr_idl/grasp.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "conversion_inputs.hpp"

namespace vdr {
namespace {

const std::string kModels = VDR_MODELS_DIR;
const std::string kScene = std::string(VDR_SOURCE_DIR) + "/deploy/scenes/cylinder_on_table.yaml";

Eigen::Isometry3d pose(double x, double y, double z, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(KinematicsStage, FillsEveryLinkFromForwardKinematics) {
  const model::Model hand = test::shipped_hand();
  kinematics_service::Stage stage(hand);
  const glove::GloveSample sample = test::glove_sample(hand, 0.3, 0.05);
  msg::HandCommand cmd;
  glove_service::to_hand_command(sample, "glove", 11, 100, 200, cmd);
  msg::HandState out;
  ASSERT_FALSE(stage.process(cmd, "kinematics", out));
  EXPECT_EQ(out.header().sequence_number(), 11u);
  EXPECT_EQ(out.source_id().to_string(), "kinematics");
  ASSERT_EQ(out.links().size(), hand.links().size());

  // The same configuration computed directly.
  kinematics::Workspace ws(hand);
  Eigen::VectorXd q(hand.num_positions());
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = 0.3;
  hand.clamp(q);
  kinematics::forward_kinematics(hand, sample.T_world_wrist, q, ws);
  for (const auto& l : out.links()) {
    const int index = hand.link_index(l.link().to_string());
    ASSERT_GE(index, 0) << l.link().to_string();
    const Eigen::Isometry3d expected = ws.T_world_link[static_cast<std::size_t>(index)];
    EXPECT_LT((service::from_msg(l.T_world_link()).translation() - expected.translation()).norm(),
              1e-12)
        << l.link().to_string();
  }
}

TEST(KinematicsStage, ARejectedCommandLeavesTheStateAsItWas) {
  const model::Model hand = test::shipped_hand();
  kinematics_service::Stage stage(hand);
  msg::HandCommand cmd;
  glove_service::to_hand_command(test::glove_sample(hand, 0.2, 0.0), "glove", 1, 1, 1, cmd);
  msg::HandState out;
  ASSERT_FALSE(stage.process(cmd, "kinematics", out));
  cmd.joints()[0].joint("no_such_joint");
  cmd.header().sequence_number(2);
  const auto error = stage.process(cmd, "kinematics", out);
  ASSERT_TRUE(error);
  EXPECT_NE(error->what.find("no_such_joint"), std::string::npos) << error->what;
  EXPECT_EQ(out.header().sequence_number(), 1u);
}

// A URDF chain of `links` links (revolute joints), the last named `last_name`.
// `links` links in a chain, or (`star`) every link a child of the first: a
// hand bigger than HandState carries while its tree stays within the
// loader's depth limit (64 joints).
std::string chain_urdf(int links, const std::string& last_name, bool star = false) {
  std::string urdf = "<robot name=\"chain\">\n";
  for (int i = 0; i < links; ++i) {
    const std::string name = i + 1 == links ? last_name : "l" + std::to_string(i);
    urdf += "<link name=\"" + name + "\"/>\n";
    if (i == 0) continue;
    const std::string parent = star ? "l0" : "l" + std::to_string(i - 1);
    urdf += "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"" +
            parent + "\"/><child link=\"" + name +
            "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
            "velocity=\"1\"/></joint>\n";
  }
  return urdf + "</robot>\n";
}

TEST(KinematicsStage, RefusesAHandThatDoesNotFitHandState) {
  const model::Model fits = model::Model::from_urdf_string(chain_urdf(40, "tip"), "fits.urdf");
  EXPECT_NO_THROW(kinematics_service::Stage{fits});
  const std::string long_name(49, 'n');
  const model::Model long_link =
      model::Model::from_urdf_string(chain_urdf(3, long_name), "long.urdf");
  try {
    kinematics_service::Stage stage(long_link);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("long.urdf"), std::string::npos) << what;
    EXPECT_NE(what.find("link '" + long_name + "' has 49 characters"), std::string::npos) << what;
  }
  // 70 links: more than a HandState carries (and 69 actuated joints, more than a HandCommand).
  const model::Model big =
      model::Model::from_urdf_string(chain_urdf(70, "tip", /*star=*/true), "big.urdf");
  try {
    kinematics_service::Stage stage(big);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("big.urdf: 70 links; a HandState carries at most 64"),
              std::string::npos)
        << e.what();
  }
}

dds::WriterGuid writer_guid(std::uint8_t id) {
  dds::WriterGuid g{};
  g.fill(0x01);
  g[15] = id;
  return g;
}

// A second HandCommand writer — with source_id glove, zero joints, or every
// sample numbered 1 — used to be interleaved with the glove's and drop the
// cylinder. Kinematics follows one writer by its GUID.
TEST(CommandSourceGate, FollowsOneWriterAndRejectsTheRest) {
  using V = kinematics_service::CommandSourceGate::Verdict;
  kinematics_service::CommandSourceGate dut(1.0);
  const auto glove = writer_guid(1);
  const auto rogue = writer_guid(2);
  double t = 100.0;
  EXPECT_EQ(dut.admit(glove, 1, t), V::kAccepted);
  for (std::uint64_t seq = 2; seq < 200; ++seq) {
    t += 0.01;
    EXPECT_EQ(dut.admit(rogue, 1, t), V::kOtherWriter);
    EXPECT_EQ(dut.admit(rogue, seq + 1000, t), V::kOtherWriter);
    EXPECT_EQ(dut.admit(glove, seq, t), V::kAccepted);
  }
  EXPECT_EQ(dut.writers_followed(), 1U);
  // The followed writer's numbers must increase.
  EXPECT_EQ(dut.admit(glove, 199, t), V::kSequenceNotAfter);
  EXPECT_EQ(dut.admit(glove, 5, t), V::kSequenceNotAfter);
  EXPECT_EQ(dut.admit(glove, 200, t), V::kAccepted);
}

TEST(CommandSourceGate, AnotherWriterIsFollowedOnlyOnceTheFollowedOneIsSilent) {
  using V = kinematics_service::CommandSourceGate::Verdict;
  kinematics_service::CommandSourceGate dut(1.0);
  const auto glove = writer_guid(1);
  const auto restarted_glove = writer_guid(3);
  ASSERT_EQ(dut.admit(glove, 500, 10.0), V::kAccepted);
  EXPECT_EQ(dut.admit(restarted_glove, 1, 10.9), V::kOtherWriter);
  // Rejected samples do not keep a writer alive: only accepted ones do.
  EXPECT_EQ(dut.admit(glove, 400, 10.95), V::kSequenceNotAfter);
  EXPECT_EQ(dut.admit(restarted_glove, 2, 11.0), V::kAccepted);  // silent for 1 s
  EXPECT_EQ(dut.writers_followed(), 2U);
  EXPECT_EQ(dut.admit(restarted_glove, 3, 11.01), V::kAccepted);  // its own numbering, from 1
  EXPECT_EQ(dut.admit(glove, 501, 11.02), V::kOtherWriter);
  EXPECT_THROW(kinematics_service::CommandSourceGate(0.0), std::invalid_argument);
}

TEST(Workspace, AWristOrLinkOutsideIsRejectedWhereItEnters) {
  const model::Model hand = test::shipped_hand();
  kinematics_service::Stage stage(hand);
  msg::HandCommand cmd;
  glove_service::to_hand_command(test::glove_sample(hand, 0.2, 0.0), "glove", 1, 1, 1, cmd);
  msg::HandState state;
  ASSERT_FALSE(stage.process(cmd, "kinematics", state));
  // Found by a hostile probe: a finite but huge wrist crashed FCL in vdr-collision.
  for (double x : {1e30, 1.7e308, -101.0}) {
    cmd.T_world_wrist().position_m().x(x);
    const auto error = stage.process(cmd, "kinematics", state);
    ASSERT_TRUE(error) << x;
    EXPECT_NE(error->what.find("outside the workspace"), std::string::npos) << error->what;
  }
  cmd.T_world_wrist().position_m().x(99.0);
  EXPECT_FALSE(stage.process(cmd, "kinematics", state));

  // The collision stage refuses such a HandState too (another writer's).
  collision_service::HandStateReader reader(hand);
  kinematics::Workspace ws(hand);
  cmd.T_world_wrist().position_m().x(0.0);
  ASSERT_FALSE(stage.process(cmd, "kinematics", state));
  ASSERT_FALSE(reader.read(state, ws));
  state.links()[3].T_world_link().position_m().z(1e30);
  const auto error = reader.read(state, ws);
  ASSERT_TRUE(error);
  EXPECT_NE(error->find("outside the workspace"), std::string::npos) << *error;
}

TEST(Workspace, AnObjectStateThatIsNotFiniteOrOutsideIsIgnored) {
  msg::ObjectState s;
  service::to_msg(pose(0.1, 0.0, 0.06), s.T_world_object());
  service::to_msg(Eigen::Isometry3d::Identity(), s.T_parent_object());
  EXPECT_FALSE(collision_service::check_object_state(s));
  s.T_world_object().position_m().y(std::nan(""));
  EXPECT_TRUE(collision_service::check_object_state(s));
  s.T_world_object().position_m().y(0.0);
  s.T_world_object().position_m().x(1e30);  // a teleported object
  EXPECT_TRUE(collision_service::check_object_state(s));
  s.T_world_object().position_m().x(0.1);
  s.T_parent_object().orientation().w(std::numeric_limits<double>::infinity());
  EXPECT_TRUE(collision_service::check_object_state(s));
}

TEST(FeedbackGate, WaitsForTheOwnersAnswerToTheLastHandStateThenLetsThrough) {
  collision_service::FeedbackGate gate;
  EXPECT_FALSE(gate.latest().has_value());
  // Nothing applied yet: the wait runs to its bound.
  EXPECT_FALSE(gate.wait_for(0, std::chrono::milliseconds(1)));
  gate.applied(0);  // the owner's initial state
  EXPECT_TRUE(gate.wait_for(0, std::chrono::milliseconds(0)));
  EXPECT_FALSE(gate.wait_for(7, std::chrono::milliseconds(1)));
  // Answered from another thread while waiting (the ObjectState listener).
  std::thread owner([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    gate.applied(6);
    gate.applied(7);
  });
  EXPECT_TRUE(gate.wait_for(7, std::chrono::seconds(30)));
  owner.join();
  // An older state arriving late (another writer, a replayed history) does not move it back.
  gate.applied(3);
  EXPECT_EQ(gate.latest(), 7u);
  EXPECT_TRUE(gate.wait_for(7, std::chrono::milliseconds(0)));
  EXPECT_FALSE(gate.wait_for(8, std::chrono::milliseconds(1)));
}

TEST(PackagePathOption, FoldersGoBeforeTheEnvironmentsInTheOrderGiven) {
  ::setenv("VDR_PACKAGE_PATH", "/from/vdr", 1);
  ::setenv("ROS_PACKAGE_PATH", "/from/ros:/from/ros2", 1);
  CLI::App app("test");
  service::add_package_path_option(app);
  const char* argv[] = {"test", "--package-path", "/a:/b", "--package-path", "/c"};
  app.parse(5, const_cast<char**>(argv));
  const std::vector<std::string> expected{"/a", "/b", "/c", "/from/vdr", "/from/ros", "/from/ros2"};
  EXPECT_EQ(model::package_search_path(), expected);
  ::unsetenv("VDR_PACKAGE_PATH");
  ::unsetenv("ROS_PACKAGE_PATH");
}

TEST(CollisionBodies, TheSceneGivesObjectsThenSupports) {
  const scene::Scene world = scene::load_scene(kScene, kModels);
  const collision_service::SceneBodies bodies = collision_service::load_bodies(world);
  ASSERT_EQ(bodies.num_objects, 1u);
  ASSERT_EQ(bodies.names.size(), 2u);
  EXPECT_EQ(bodies.names[0], "cylinder");
  EXPECT_EQ(bodies.names[1], "table");
  ASSERT_EQ(bodies.specs.size(), 2u);
  EXPECT_EQ(bodies.specs[0].role, collision::ObjectRole::kGraspable);
  EXPECT_EQ(bodies.specs[1].role, collision::ObjectRole::kSupport);
  EXPECT_EQ(bodies.specs[0].model, &bodies.models[0]);
  EXPECT_NEAR(bodies.T_world_body[0].translation().z(), 0.06, 1e-12);
  EXPECT_GT(bodies.hand.links().size(), 10u);
}

TEST(ObjectPlacement, AnAttachedObjectFollowsItsLinkAndTheOthersStay) {
  const model::Model hand = test::shipped_hand();
  kinematics::Workspace ws(hand);
  const int palm = hand.link_index("palm");
  ASSERT_GE(palm, 0);
  ws.T_world_link[static_cast<std::size_t>(palm)] = pose(0.1, 0.2, 0.3, 0.5);

  collision::ObjectPlacement placement({pose(1, 0, 0), pose(2, 0, 0)});
  std::vector<Eigen::Isometry3d> bodies{Eigen::Isometry3d::Identity(),
                                        Eigen::Isometry3d::Identity(), pose(9, 9, 9)};
  placement.place(ws, bodies);
  EXPECT_NEAR(bodies[0].translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(bodies[1].translation().x(), 2.0, 1e-12);
  EXPECT_NEAR(bodies[2].translation().x(), 9.0, 1e-12);  // a support: not the placement's

  const Eigen::Isometry3d T_palm_object = pose(0, 0, -0.05);
  placement.set(1, pose(5, 5, 5), palm, T_palm_object);
  placement.place(ws, bodies);
  const Eigen::Isometry3d expected =
      ws.T_world_link[static_cast<std::size_t>(palm)] * T_palm_object;
  EXPECT_LT((bodies[1].translation() - expected.translation()).norm(), 1e-12);
  EXPECT_LT((bodies[1].linear() - expected.linear()).norm(), 1e-12);
  EXPECT_NEAR(bodies[0].translation().x(), 1.0, 1e-12);

  // Released: its world pose again.
  placement.set(1, pose(3, 0, 0), -1, Eigen::Isometry3d::Identity());
  placement.place(ws, bodies);
  EXPECT_NEAR(bodies[1].translation().x(), 3.0, 1e-12);
  EXPECT_THROW(placement.set(2, pose(0, 0, 0), -1, pose(0, 0, 0)), std::out_of_range);
}

TEST(ForceSurfaceDistance, FromTheObjectsFirstPrimitive) {
  const auto distances = force_service::load_surface_distances(
      {kModels + "/cylinder.urdf", kModels + "/sphere_r10mm.urdf", kModels + "/table.urdf"});
  ASSERT_EQ(distances.size(), 3u);
  EXPECT_NEAR(distances.at("cylinder"), 0.025, 1e-12);
  EXPECT_NEAR(distances.at("sphere"), 0.010, 1e-12);
  EXPECT_NEAR(distances.at("table"), 0.4, 1e-12);  // a box: half its x edge
}

TEST(ForceSurfaceDistance, AModelWithoutPrimitivesIsRefusedNamingItsFile) {
  const auto dir = std::filesystem::temp_directory_path() / "vdr_surface_distance_test";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "no_primitive.urdf").string();
  std::ofstream(path) << "<robot name=\"r\"><link name=\"blob\"/></robot>\n";
  try {
    force_service::load_surface_distances({path});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_primitive.urdf"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(GraspWorld, TheCylinderAndTheTableTop) {
  const scene::Scene world = scene::load_scene(kScene, kModels);
  const grasp::ObjectModel object = grasp_service::object_model(world.objects.front());
  EXPECT_EQ(object.shape, grasp::ObjectShape::kCylinder);
  EXPECT_NEAR(object.radius_m, 0.025, 1e-12);
  EXPECT_NEAR(object.half_length_m, 0.06, 1e-12);
  EXPECT_NEAR(object.mass_kg, 0.2, 1e-12);
  EXPECT_LT((object.axis_object - Eigen::Vector3d::UnitZ()).norm(), 1e-12);

  const grasp_service::Supports supports(world, -1.0);
  EXPECT_EQ(supports.size(), 1u);
  EXPECT_NEAR(supports.below({0.0, 0.0, 0.5}).top_z_m, 0.0, 1e-12);    // over the table
  EXPECT_NEAR(supports.below({0.39, 0.29, 0.5}).top_z_m, 0.0, 1e-12);  // at its corner
  EXPECT_NEAR(supports.below({0.5, 0.0, 0.5}).top_z_m, -1.0, 1e-12);   // beside it: the floor
}

TEST(GraspPalmHistory, TheSamplesOwnPalmTheLatestForOneNotInAndNoneForOnePassed) {
  using Kind = grasp_service::PalmHistory::Lookup::Kind;
  constexpr auto kNow = std::chrono::milliseconds(0);
  constexpr std::uint64_t kMs = 1'000'000;  // stamps of samples 1 ms apart
  grasp_service::PalmHistory palms;
  EXPECT_EQ(palms.palm_for(1, kMs, kNow).kind, Kind::kNone);
  palms.add(1, 1 * kMs, pose(1, 0, 0));
  palms.add(2, 2 * kMs, pose(2, 0, 0));
  auto found = palms.palm_for(1, 1 * kMs, kNow);
  EXPECT_EQ(found.kind, Kind::kExact);
  EXPECT_NEAR(found.T_world_palm.translation().x(), 1.0, 0.0);
  EXPECT_NEAR(palms.palm_for(2, 2 * kMs, kNow).T_world_palm.translation().x(), 2.0, 0.0);
  // Not (yet) in: the latest, and said so.
  found = palms.palm_for(7, 7 * kMs, kNow);
  EXPECT_EQ(found.kind, Kind::kLatest);
  EXPECT_NEAR(found.T_world_palm.translation().x(), 2.0, 0.0);
  // Overwritten by a sample kSize later (a stage replaying old samples after
  // its restart): passed, never the newer sample's palm.
  constexpr std::uint64_t later = 1 + grasp_service::PalmHistory::kSize;
  palms.add(later, later * kMs, pose(3, 0, 0));
  EXPECT_EQ(palms.palm_for(1, 1 * kMs, kNow).kind, Kind::kPassed);
  // A glove that started again numbers from 1 with later stamps: its sample 2
  // is not the old sample 2.
  EXPECT_EQ(palms.palm_for(2, (later + 1) * kMs, kNow).kind, Kind::kLatest);
  palms.add(2, (later + 1) * kMs, pose(4, 0, 0));
  found = palms.palm_for(2, (later + 1) * kMs, kNow);
  EXPECT_EQ(found.kind, Kind::kExact);
  EXPECT_NEAR(found.T_world_palm.translation().x(), 4.0, 0.0);
}

TEST(GraspPalmHistory, AWaitEndsWhenTheSampleArrives) {
  grasp_service::PalmHistory palms;
  palms.add(1, 10, pose(1, 0, 0));
  std::thread writer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    palms.add(2, 20, pose(2, 0, 0));
  });
  // Waits for sample 2 (the test's timeout, not a wall-clock assertion, bounds it).
  const auto palm = palms.palm_for(2, 20, std::chrono::minutes(5));
  writer.join();
  ASSERT_EQ(palm.kind, grasp_service::PalmHistory::Lookup::Kind::kExact);
  EXPECT_NEAR(palm.T_world_palm.translation().x(), 2.0, 0.0);
}

// A checkpoint of a carried object, with values whose decimal forms are long.
grasp_service::ServiceCheckpoint carried_checkpoint() {
  grasp_service::ServiceCheckpoint c;
  c.run_id = "4242-1765000000000000000";
  c.object = "cylinder";
  c.palm_link = "palm";
  c.last_sequence = 18446744073709551615ULL;  // the largest: JSON must keep it exact
  c.last_stamp_ns = 1765000000123456789ULL;
  c.first_stamp_ns = 1765000000000000001ULL;
  c.events = 4;
  c.written_unix_ns = 1765000000200000000ULL;
  auto& k = c.controller;
  k.segment = core::Segment::kTranslate;
  k.last_time_s = 1.0 / 3.0;
  k.last_contact_time_s = 0.1 + 0.2;
  k.approach_armed = false;
  k.lifted = true;
  k.stability = {true, true, 0.123456789012345678, "every margin above its band: (a) 0.1"};
  k.frame.parent = "palm";
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  T.translation() = Eigen::Vector3d(0.1, -0.0123456789, 1e-17);
  k.frame.T_parent_object = T;
  k.frame.T_world_object = T.inverse();
  k.frame.velocity_world_mps = {1e-300, -2.5, 3.0};
  k.frame.attached = true;
  k.frame.resting = false;
  k.frame.last_follow_time_s = 0.3;
  return c;
}

TEST(GraspCheckpoint, AFileRoundTripsEveryFieldBitForBit) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "vdr-checkpoint-test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "grasp-state.json";
  EXPECT_FALSE(grasp_service::read_checkpoint(path).has_value()) << "no file: nothing to resume";
  const auto c = carried_checkpoint();
  grasp_service::write_checkpoint(path, c);
  EXPECT_FALSE(std::filesystem::exists(dir / "grasp-state.json.tmp")) << "renamed into place";
  const auto back = grasp_service::read_checkpoint(path);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->run_id, c.run_id);
  EXPECT_EQ(back->object, c.object);
  EXPECT_EQ(back->palm_link, c.palm_link);
  EXPECT_EQ(back->last_sequence, c.last_sequence);
  EXPECT_EQ(back->last_stamp_ns, c.last_stamp_ns);
  EXPECT_EQ(back->first_stamp_ns, c.first_stamp_ns);
  EXPECT_EQ(back->events, c.events);
  EXPECT_EQ(back->written_unix_ns, c.written_unix_ns);
  const auto& a = c.controller;
  const auto& b = back->controller;
  EXPECT_EQ(b.segment, a.segment);
  EXPECT_EQ(b.last_time_s, a.last_time_s);
  EXPECT_EQ(b.last_contact_time_s, a.last_contact_time_s);
  EXPECT_EQ(b.approach_armed, a.approach_armed);
  EXPECT_EQ(b.lifted, a.lifted);
  EXPECT_EQ(b.stability.initialised, a.stability.initialised);
  EXPECT_EQ(b.stability.stable, a.stability.stable);
  EXPECT_EQ(b.stability.since_s, a.stability.since_s);
  EXPECT_EQ(b.stability.reason, a.stability.reason);
  EXPECT_EQ(b.frame.parent, a.frame.parent);
  EXPECT_TRUE(b.frame.T_parent_object.matrix() == a.frame.T_parent_object.matrix());
  EXPECT_TRUE(b.frame.T_world_object.matrix() == a.frame.T_world_object.matrix());
  EXPECT_TRUE(b.frame.velocity_world_mps == a.frame.velocity_world_mps);
  EXPECT_EQ(b.frame.attached, a.frame.attached);
  EXPECT_EQ(b.frame.resting, a.frame.resting);
  EXPECT_EQ(b.frame.last_follow_time_s, a.frame.last_follow_time_s);
  // A second write replaces the first whole.
  auto later = c;
  later.events = 5;
  grasp_service::write_checkpoint(path, later);
  EXPECT_EQ(grasp_service::read_checkpoint(path)->events, 5u);
  std::filesystem::remove_all(dir);
}

TEST(GraspCheckpoint, ABrokenFileIsRefusedNamingTheFileAndTheField) {
  const auto refused = [](const std::string& text, const std::string& expected) {
    try {
      grasp_service::parse_checkpoint(text, "run/grasp-state.json");
      ADD_FAILURE() << "accepted: " << text.substr(0, 80);
    } catch (const grasp_service::CheckpointError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  const std::string good = grasp_service::to_json_text(carried_checkpoint());
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
  };
  refused(good.substr(0, good.size() / 2), "run/grasp-state.json: not a checkpoint (JSON)");
  refused("[1, 2]", "run/grasp-state.json: the checkpoint: must be an object");
  refused(with("\"vdr-grasp-checkpoint\"", "\"other\""), "format: must be");
  refused(with("\"version\": 1", "\"version\": 2"), "version: must be 1");
  refused(with("\"translate\"", "\"flying\""), "controller.segment: 'flying' is not a segment");
  refused(with("\"events\": 4", "\"events\": -4"), "events: must be a whole number >= 0");
  refused(with("\"lifted\": true", "\"lifted\": 1"), "controller.lifted: must be true or false");
  refused(with("\"T_parent_object\": [", "\"T_parent_object\": [7, "),
          "controller.frame.T_parent_object: must be 12 numbers");
  refused(with("\"palm_link\": \"palm\",", ""), "palm_link: missing");
}

TEST(GlovePerceptionInbox, DropsWhatCameBeforeTheStartAndTakesTheMedianDelay) {
  glove::PerceptionInbox inbox;
  EXPECT_TRUE(std::isnan(inbox.median_delay_s()));
  inbox.add(0, 1.0, std::nullopt, 5'000'000'000);  // before start: no command sent yet
  EXPECT_TRUE(std::isnan(inbox.median_delay_s()));
  const std::uint64_t start_system_ns = 1'700'000'000'000'000'000ULL;
  inbox.start(1'000'000'000, start_system_ns);
  // Commands at 0.1, 0.2, 0.3 s; feedback 0.05, 0.50, 0.10 s later.
  inbox.add(start_system_ns + 100'000'000, 1.0, std::nullopt, 1'000'000'000 + 150'000'000);
  inbox.add(start_system_ns + 200'000'000, std::nullopt, true, 1'000'000'000 + 700'000'000);
  inbox.add(start_system_ns + 300'000'000, 2.0, std::nullopt, 1'000'000'000 + 400'000'000);
  EXPECT_NEAR(inbox.median_delay_s(), 0.10, 1e-9);
}

}  // namespace
}  // namespace vdr
