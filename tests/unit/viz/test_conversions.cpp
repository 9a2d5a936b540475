// IDL samples to the channels' JSON payloads, field by field.

#include <vdr/viz/conversions.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace vdr::viz {
namespace {

using nlohmann::json;

msg::Pose make_pose(double x, double y, double z, double qx, double qy, double qz, double qw) {
  msg::Pose p;
  p.position_m().x(x);
  p.position_m().y(y);
  p.position_m().z(z);
  p.orientation().x(qx);
  p.orientation().y(qy);
  p.orientation().z(qz);
  p.orientation().w(qw);
  return p;
}

msg::Header header(std::uint64_t sequence, std::uint64_t stamp_ns) {
  msg::Header h;
  h.sequence_number(sequence);
  h.source_stamp_ns(stamp_ns);
  return h;
}

TEST(VizConversions, TimeSplitsIntoSecondsAndNanoseconds) {
  EXPECT_EQ(to_time_json(1'700'000'001'000'000'002ull),
            (json{{"sec", 1'700'000'001}, {"nsec", 2}}));
  EXPECT_EQ(to_time_json(999'999'999), (json{{"sec", 0}, {"nsec", 999'999'999}}));
}

TEST(VizConversions, HandStateGivesJointsAndOneTransformPerLink) {
  msg::HandState s;
  s.header(header(12, 5'000'000'123ull));
  msg::JointPosition j;
  j.joint("index_pip");
  j.position_rad(1.25);
  j.clamped(true);
  s.joints().push_back(j);
  j.joint("index_dip");
  j.position_rad(1.0);
  j.clamped(false);
  s.joints().push_back(j);
  s.clamped_count(1);
  for (const char* name : {"palm", "index_tip"}) {
    msg::LinkPose l;
    l.link(name);
    l.T_world_link(make_pose(0.1, -0.2, 0.3, 0.0, 0.0, std::sin(0.25), std::cos(0.25)));
    s.links().push_back(l);
  }

  const json state = hand_state_json(s);
  EXPECT_EQ(state["sequence"], 12);
  EXPECT_EQ(state["clamped_count"], 1);
  ASSERT_EQ(state["joints"].size(), 2u);
  EXPECT_EQ(state["joints"][0],
            (json{{"joint", "index_pip"}, {"position_rad", 1.25}, {"clamped", true}}));
  EXPECT_EQ(state["joints"][1]["clamped"], false);

  const json tf = hand_transforms(s);
  ASSERT_EQ(tf.size(), 2u);
  EXPECT_EQ(tf[1]["parent_frame_id"], "world");
  EXPECT_EQ(tf[1]["child_frame_id"], "index_tip");
  EXPECT_EQ(tf[1]["timestamp"], (json{{"sec", 5}, {"nsec", 123}}));
  EXPECT_EQ(tf[1]["translation"], (json{{"x", 0.1}, {"y", -0.2}, {"z", 0.3}}));
  EXPECT_EQ(tf[1]["rotation"]["z"], std::sin(0.25));
  EXPECT_EQ(tf[1]["rotation"]["w"], std::cos(0.25));
  // Doubles survive the text exactly.
  EXPECT_EQ(json::parse(dump_payload(tf))[1]["rotation"]["w"].get<double>(), std::cos(0.25));
}

TEST(VizConversions, HeldObjectIsInThePalmFrame) {
  msg::ObjectState s;
  s.header(header(40, 7'000'000'000ull));
  s.object_id("cylinder");
  s.parent_frame("palm");
  s.attached(true);
  s.resting(false);
  s.T_parent_object(make_pose(0.05, 0.0, -0.04, 0.0, 0.0, 0.0, 1.0));
  s.T_world_object(make_pose(0.0, 0.0, 0.09, 0.0, 0.0, 0.0, 1.0));
  const json t = object_transform(s);
  EXPECT_EQ(t["parent_frame_id"], "palm");
  EXPECT_EQ(t["child_frame_id"], "cylinder");
  EXPECT_EQ(t["translation"], (json{{"x", 0.05}, {"y", 0.0}, {"z", -0.04}}));
  EXPECT_EQ(t["timestamp"], (json{{"sec", 7}, {"nsec", 0}}));
  const json o = object_state_json(s);
  EXPECT_EQ(o["object_id"], "cylinder");
  EXPECT_EQ(o["parent_frame"], "palm");
  EXPECT_EQ(o["attached"], true);
  EXPECT_EQ(o["resting"], false);
  EXPECT_EQ(o["T_world_object"]["position"]["z"], 0.09);
  EXPECT_EQ(o["T_parent_object"]["orientation"],
            (json{{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}));
}

TEST(VizConversions, ContactSetAndForces) {
  msg::ContactSet c;
  c.header(header(3, 1));
  msg::Contact contact;
  contact.link("thumb_tip");
  contact.object("cylinder");
  contact.depth_m(0.0011);
  contact.point_world_m().x(0.01);
  c.contacts().push_back(contact);
  c.links_in_contact().push_back("thumb_tip");
  const json cj = contact_set_json(c);
  EXPECT_EQ(cj["sequence"], 3);
  EXPECT_EQ(cj["contacts"][0]["link"], "thumb_tip");
  EXPECT_EQ(cj["contacts"][0]["object"], "cylinder");
  EXPECT_EQ(cj["contacts"][0]["depth_m"], 0.0011);
  EXPECT_EQ(cj["contacts"][0]["point_world_m"]["x"], 0.01);
  EXPECT_EQ(cj["links_in_contact"], json::array({"thumb_tip"}));

  msg::ContactForces f;
  f.header(header(3, 1));
  msg::ContactForce force;
  force.link("thumb_tip");
  force.object("cylinder");
  force.normal_force_n(11.8);
  force.total_force_n(11.9);
  force.theta_rad(0.12);
  force.x_m(0.00118);
  force.xdot_mps(-0.001);
  force.mu(0.55);
  force.cone_satisfied(true);
  f.forces().push_back(force);
  const json fj = contact_forces_json(f);
  EXPECT_EQ(fj["forces"][0], (json{{"link", "thumb_tip"},
                                   {"object", "cylinder"},
                                   {"normal_force_n", 11.8},
                                   {"total_force_n", 11.9},
                                   {"theta_rad", 0.12},
                                   {"x_m", 0.00118},
                                   {"xdot_mps", -0.001},
                                   {"mu", 0.55},
                                   {"cone_satisfied", true}}));
}

TEST(VizConversions, GraspStatusAndEventUseNames) {
  msg::GraspStatus s;
  s.header(header(8, 1));
  s.segment(msg::SEGMENT_TRANSLATE);
  s.coplanar_axis().satisfied(true);
  s.coplanar_axis().margin(0.002);
  s.force_balance().margin(-1.5);
  s.force_closure(true);
  s.epsilon_quality(0.1);
  s.stable(true);
  s.attached(true);
  s.object("cylinder");
  s.parent_frame("palm");
  s.contact_count(3);
  const json g = grasp_status_json(s);
  EXPECT_EQ(g["segment"], "translate");
  EXPECT_EQ(g["coplanar_axis"], (json{{"satisfied", true}, {"margin", 0.002}}));
  EXPECT_EQ(g["force_balance"], (json{{"satisfied", false}, {"margin", -1.5}}));
  EXPECT_EQ(g["friction_cone"]["satisfied"], false);
  EXPECT_EQ(g["force_closure"], true);
  EXPECT_EQ(g["epsilon_quality"], 0.1);
  EXPECT_EQ(g["stable"], true);
  EXPECT_EQ(g["attached"], true);
  EXPECT_EQ(g["object"], "cylinder");
  EXPECT_EQ(g["parent_frame"], "palm");
  EXPECT_EQ(g["contact_count"], 3);
  EXPECT_EQ(g["sequence"], 8);

  msg::GraspEvent e;
  e.header(header(9, 1));
  e.event_number(3);
  e.kind(msg::EVENT_ATTACHED);
  e.from_segment(msg::SEGMENT_GRASP);
  e.to_segment(msg::SEGMENT_TRANSLATE);
  e.object("cylinder");
  e.reason("stable for 0.3 s");
  EXPECT_EQ(grasp_event_json(e), (json{{"sequence", 9},
                                       {"event_number", 3},
                                       {"kind", "attached"},
                                       {"from_segment", "grasp"},
                                       {"to_segment", "translate"},
                                       {"object", "cylinder"},
                                       {"reason", "stable for 0.3 s"}}));
}

TEST(VizConversions, NamesThatAreNotUtf8AndNaNsStillGiveJson) {
  msg::HandState s;
  msg::LinkPose l;
  l.link("bad\xff");
  l.T_world_link(make_pose(std::nan(""), 0, 0, 0, 0, 0, 1));
  s.links().push_back(l);
  const json back = json::parse(dump_payload({{"transforms", hand_transforms(s)}}));
  EXPECT_EQ(back["transforms"][0]["child_frame_id"], "bad\xef\xbf\xbd");
  EXPECT_TRUE(back["transforms"][0]["translation"]["x"].is_null());
}

TEST(VizConversions, EigenPoseGivesUnitQuaternion) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(1, 2, 3);
  const json p = pose_to_json(T);
  EXPECT_EQ(p["position"], (json{{"x", 1.0}, {"y", 2.0}, {"z", 3.0}}));
  EXPECT_NEAR(p["orientation"]["x"].get<double>(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(p["orientation"]["w"].get<double>(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(p["orientation"]["y"].get<double>(), 0.0, 1e-15);
}

}  // namespace
}  // namespace vdr::viz
