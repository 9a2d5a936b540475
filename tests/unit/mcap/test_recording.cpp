// The schemas and topic table vdr-record writes (services/record): every
// IDL text stands alone, and topic lists are checked.

#include <vdr/record/recording.hpp>
#include <vdr/topics/topics.hpp>

#include <gtest/gtest.h>

#include <string>

namespace vdr::record {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(RecordingSchemas, IncludesAreResolvedOnceAndTheTypeIsThere) {
  for (const auto& t : system_topics()) {
    const std::string text = schema_text(t.idl_file);
    EXPECT_EQ(count(text, "#include"), 0U) << t.idl_file;
    EXPECT_EQ(count(text, "struct Header\n"), 1U) << t.idl_file;  // from common.idl, once
    const std::string name = t.type_name.substr(t.type_name.rfind(':') + 1);
    EXPECT_EQ(count(text, "struct " + name + "\n"), 1U) << t.idl_file;
    // common.idl's text comes before the file that includes it.
    EXPECT_LT(text.find("struct Header"), text.find("struct " + name)) << t.idl_file;
  }
  EXPECT_THROW(schema_text("nope.idl"), std::invalid_argument);
}

TEST(RecordingTopics, FullAndShortNamesAndClearErrors) {
  EXPECT_EQ(select_topics("").size(), topics::kAll.size());
  const auto two = select_topics("HandState,vdr/GraspEvent,HandState");
  ASSERT_EQ(two.size(), 2U);
  EXPECT_EQ(two[0].topic, "vdr/HandState");
  EXPECT_EQ(two[1].type_name, "vdr::msg::GraspEvent");
  EXPECT_EQ(qos_class_for(two[0], dds::QosClass::kLockstep), dds::QosClass::kLockstep);
  EXPECT_EQ(qos_class_for(two[1], dds::QosClass::kLockstep), dds::QosClass::kEvent);
  EXPECT_EQ(qos_class_for(*find_topic("ObjectState"), dds::QosClass::kStream),
            dds::QosClass::kState);
  try {
    select_topics("vdr/HandState,vdr/Nope");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown topic 'vdr/Nope' (known: vdr/HandCommand,"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(select_topics(","), std::invalid_argument);
}

}  // namespace
}  // namespace vdr::record
