#include <vdr/core/segment.hpp>

#include <gtest/gtest.h>

namespace vdr::core {
namespace {

TEST(CoreNames, SegmentsRoundTrip) {
  for (std::size_t i = 0; i < kSegmentNames.size(); ++i) {
    const auto segment = static_cast<Segment>(i);
    EXPECT_EQ(segment_from_string(to_string(segment)), segment);
  }
  EXPECT_EQ(to_string(Segment::kTranslate), "translate");
  EXPECT_FALSE(segment_from_string("Grasp").has_value());
  EXPECT_EQ(to_string(static_cast<Segment>(9)), "unknown");
}

TEST(CoreNames, EventKindsRoundTrip) {
  for (std::size_t i = 0; i < kEventKindNames.size(); ++i) {
    const auto kind = static_cast<EventKind>(i);
    EXPECT_EQ(event_kind_from_string(to_string(kind)), kind);
  }
  EXPECT_EQ(to_string(EventKind::kObjectResting), "object_resting");
  EXPECT_FALSE(event_kind_from_string("attach").has_value());
}

TEST(CoreNames, IdlNamesAreTheEnumeratorsOfTheIdl) {
  EXPECT_EQ(idl_name(Segment::kIdle), "SEGMENT_IDLE");
  EXPECT_EQ(idl_name(Segment::kRelease), "SEGMENT_RELEASE");
  EXPECT_EQ(idl_name(static_cast<Segment>(7)), "SEGMENT_UNKNOWN");
  EXPECT_EQ(idl_name(EventKind::kSegmentChanged), "EVENT_SEGMENT_CHANGED");
  EXPECT_EQ(idl_name(EventKind::kObjectResting), "EVENT_OBJECT_RESTING");
}

TEST(CoreNames, JoinedListsTheNamesInOrder) {
  EXPECT_EQ(kEventKindNames.joined(), "segment_changed, attached, detached, object_resting");
  EXPECT_EQ(kSegmentNames.joined(" | ").substr(0, 13), "idle | move |");
}

}  // namespace
}  // namespace vdr::core
