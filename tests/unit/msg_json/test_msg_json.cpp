// IDL samples as JSON in each style its readers use: the exact text, since
// vdr-monitor echo prints it and MCAP readers compare against it.

#include <vdr/msg_json/msg_json.hpp>

#include <gtest/gtest.h>

namespace vdr::msg_json {
namespace {

msg::Header header() {
  msg::Header h;
  h.sequence_number(9'007'199'254'740'993ULL);  // 2^53 + 1: a double would round it
  h.source_stamp_ns(1'700'000'000'000'000'001ULL);
  h.stages().glove_ns(5);
  h.stages().grasp_ns(7);
  return h;
}

msg::GraspEvent event() {
  msg::GraspEvent e;
  e.source_id("grasp");
  e.header(header());
  e.kind(msg::EVENT_ATTACHED);
  e.event_number(4);
  e.from_segment(msg::SEGMENT_GRASP);
  e.to_segment(msg::SEGMENT_TRANSLATE);
  e.object("cylinder");
  e.reason("stable \"0.3 s\"");
  return e;
}

const char* const kHeaderNumbers =
    R"({"sequence_number":9007199254740993,"source_stamp_ns":1700000000000000001,)"
    R"("stages":{"glove_ns":5,"kinematics_ns":0,"collision_ns":0,"force_ns":0,"grasp_ns":7}})";

TEST(MsgJson, IdlNamesAndNumbersForTheMonitor) {
  EXPECT_EQ(
      to_json(event()).dump(),
      std::string(R"({"source_id":"grasp","header":)") + kHeaderNumbers +
          R"(,"event_number":4,"kind":"EVENT_ATTACHED","from_segment":"SEGMENT_GRASP",)"
          R"("to_segment":"SEGMENT_TRANSLATE","object":"cylinder","reason":"stable \"0.3 s\""})");
}

TEST(MsgJson, NumbersAndTextForMcapReaders) {
  const Options mcap{EnumStyle::kNumber, U64Style::kText};
  EXPECT_EQ(to_json(event(), mcap).dump(),
            R"({"source_id":"grasp","header":{"sequence_number":"9007199254740993",)"
            R"("source_stamp_ns":"1700000000000000001","stages":{"glove_ns":"5",)"
            R"("kinematics_ns":"0","collision_ns":"0","force_ns":"0","grasp_ns":"7"}},)"
            R"("event_number":"4","kind":1,"from_segment":3,"to_segment":4,"object":"cylinder",)"
            R"("reason":"stable \"0.3 s\""})");
}

TEST(MsgJson, ShortNamesForTheViewer) {
  const Options viz{EnumStyle::kShortName, U64Style::kNumber};
  const Json j = to_json(event(), viz);
  EXPECT_EQ(j["kind"], "attached");
  EXPECT_EQ(j["from_segment"], "grasp");
  EXPECT_EQ(j["header"].dump(), kHeaderNumbers);
}

TEST(MsgJson, EveryEnumValueHasItsNameAndOthersAreMarked) {
  const char* segments[] = {"idle", "move", "approach", "grasp", "translate", "place", "release"};
  const char* idl[] = {"SEGMENT_IDLE",      "SEGMENT_MOVE",  "SEGMENT_APPROACH", "SEGMENT_GRASP",
                       "SEGMENT_TRANSLATE", "SEGMENT_PLACE", "SEGMENT_RELEASE"};
  for (std::uint32_t i = 0; i < 7; ++i) {
    EXPECT_EQ(segment_name(static_cast<msg::Segment>(i), EnumStyle::kShortName), segments[i]);
    EXPECT_EQ(segment_name(static_cast<msg::Segment>(i)), idl[i]);
  }
  EXPECT_EQ(segment_name(static_cast<msg::Segment>(7), EnumStyle::kShortName), "invalid(7)");
  EXPECT_EQ(segment_name(static_cast<msg::Segment>(7)), "SEGMENT_UNKNOWN");
  EXPECT_EQ(event_kind_name(msg::EVENT_SEGMENT_CHANGED, EnumStyle::kShortName), "segment_changed");
  EXPECT_EQ(event_kind_name(msg::EVENT_DETACHED, EnumStyle::kShortName), "detached");
  EXPECT_EQ(event_kind_name(msg::EVENT_OBJECT_RESTING), "EVENT_OBJECT_RESTING");
  EXPECT_EQ(event_kind_name(static_cast<msg::GraspEventKind>(40), EnumStyle::kShortName),
            "invalid(40)");
  EXPECT_EQ(event_kind_name(static_cast<msg::GraspEventKind>(40)), "EVENT_UNKNOWN");
  EXPECT_EQ(to_json(static_cast<msg::Segment>(9), {EnumStyle::kNumber, U64Style::kNumber}), 9);
}

TEST(MsgJson, SequencesAreArraysInIdlOrder) {
  msg::HandState s;
  s.source_id("kinematics");
  msg::JointPosition p;
  p.joint("index_pip");
  p.position_rad(1.25);
  p.clamped(true);
  s.joints().push_back(p);
  msg::LinkPose l;
  l.link("palm");
  l.T_world_link().orientation().w(1.0);
  s.links().push_back(l);
  s.clamped_count(1);
  EXPECT_EQ(to_json(s).dump(),
            R"({"source_id":"kinematics","header":{"sequence_number":0,"source_stamp_ns":0,)"
            R"("stages":{"glove_ns":0,"kinematics_ns":0,"collision_ns":0,"force_ns":0,)"
            R"("grasp_ns":0}},"joints":[{"joint":"index_pip","position_rad":1.25,"clamped":true}],)"
            R"("links":[{"link":"palm","T_world_link":{"position_m":{"x":0.0,"y":0.0,"z":0.0},)"
            R"("orientation":{"x":0.0,"y":0.0,"z":0.0,"w":1.0}}}],"clamped_count":1})");
  msg::ContactSet c;
  c.links_in_contact().push_back("thumb_tip");
  c.links_in_contact().push_back("index_tip");
  EXPECT_EQ(to_json(c)["links_in_contact"].dump(), R"(["thumb_tip","index_tip"])");
  EXPECT_EQ(to_json(c)["contacts"].dump(), "[]");
}

}  // namespace
}  // namespace vdr::msg_json
