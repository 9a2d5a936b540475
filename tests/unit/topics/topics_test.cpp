// The topic list: one row a topic, names and wire type names as the IDL
// generates them, the QoS class names.

#include <vdr/topics/topics.hpp>

#include <vdr_idl/contactPubSubTypes.h>
#include <vdr_idl/forcePubSubTypes.h>
#include <vdr_idl/glovePubSubTypes.h>
#include <vdr_idl/graspPubSubTypes.h>
#include <vdr_idl/handPubSubTypes.h>
#include <vdr_idl/robotPubSubTypes.h>

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace vdr::topics {
namespace {

TEST(Topics, EachNameOnceAndFound) {
  std::set<std::string> seen;
  for (const Topic& t : kAll) {
    EXPECT_TRUE(seen.insert(t.name).second) << t.name << " twice";
    ASSERT_NE(find(t.name), nullptr) << t.name;
    EXPECT_EQ(find(t.name)->type_name, std::string(t.type_name));
  }
  EXPECT_EQ(find("vdr/Nope"), nullptr);
  EXPECT_EQ(find("HandState"), nullptr) << "find() takes full names only";
  std::vector<std::string> in_order;
  for (const Topic& t : kAll) in_order.emplace_back(t.name);
  EXPECT_EQ(names(), in_order);
}

// The list's type names are those the middleware registers, so that a tool
// built from the list (vdr-record's schemas, foreign endpoints) matches.
TEST(Topics, TypeNamesAreTheGeneratedOnes) {
  const auto type_of = [](const char* topic) {
    const Topic* t = find(topic);
    return t == nullptr ? std::string("(not in kAll)") : std::string(t->type_name);
  };
  EXPECT_EQ(type_of(kHandCommand), msg::HandCommandPubSubType().getName());
  EXPECT_EQ(type_of(kHandState), msg::HandStatePubSubType().getName());
  EXPECT_EQ(type_of(kContactSet), msg::ContactSetPubSubType().getName());
  EXPECT_EQ(type_of(kContactForces), msg::ContactForcesPubSubType().getName());
  EXPECT_EQ(type_of(kGraspStatus), msg::GraspStatusPubSubType().getName());
  EXPECT_EQ(type_of(kGraspEvent), msg::GraspEventPubSubType().getName());
  EXPECT_EQ(type_of(kObjectState), msg::ObjectStatePubSubType().getName());
  EXPECT_EQ(type_of(kRobotState), msg::RobotStatePubSubType().getName());
  EXPECT_EQ(type_of(kCommandAck), msg::CommandAckPubSubType().getName());
}

TEST(Topics, WriterClassesOfDocsTopics) {
  for (const char* stream : {kHandCommand, kHandState, kContactSet, kContactForces, kGraspStatus,
                             kRobotState, kCommandAck}) {
    EXPECT_EQ(find(stream)->qos, QosClass::kStream) << stream;
  }
  EXPECT_EQ(find(kGraspEvent)->qos, QosClass::kEvent);
  EXPECT_EQ(find(kObjectState)->qos, QosClass::kState);
}

TEST(QosClassNames, RoundTrip) {
  for (const QosClass q : {QosClass::kStream, QosClass::kState, QosClass::kEvent,
                           QosClass::kLockstep, QosClass::kMonitor}) {
    EXPECT_EQ(qos_class_from_string(to_string(q)), q);
  }
  EXPECT_EQ(to_string(QosClass::kLockstep), "lockstep");
  EXPECT_FALSE(qos_class_from_string("Stream"));
  EXPECT_FALSE(qos_class_from_string(""));
}

}  // namespace
}  // namespace vdr::topics
