#pragma once
// The six segments of the grasp task (paper, section 6), plus idle, and the
// kinds of grasp event; the one set of their names. Same order and values as
// vdr::msg::Segment in idl/common.idl and vdr::msg::GraspEventKind in
// idl/grasp.idl.

#include <vdr/core/enum_names.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace vdr::core {

enum class Segment { kIdle = 0, kMove, kApproach, kGrasp, kTranslate, kPlace, kRelease };

inline constexpr auto kSegmentNames =
    enum_names<Segment>("idle", "move", "approach", "grasp", "translate", "place", "release");
static_assert(kSegmentNames.size() == static_cast<std::size_t>(Segment::kRelease) + 1);

// "idle", "move", "approach", "grasp", "translate", "place", "release".
std::string_view to_string(Segment segment);
// Inverse of to_string(); nullopt for any other text.
std::optional<Segment> segment_from_string(std::string_view text);

enum class EventKind {
  kSegmentChanged = 0,  // a segment change without a change of the object's parent
  kAttached,            // grasp -> translate: the object is now a child of the palm
  kDetached,            // translate/place -> release: the object is back under the world
  kObjectResting,       // the object came to rest on the support (segment unchanged)
};

inline constexpr auto kEventKindNames =
    enum_names<EventKind>("segment_changed", "attached", "detached", "object_resting");
static_assert(kEventKindNames.size() == static_cast<std::size_t>(EventKind::kObjectResting) + 1);

// "segment_changed", "attached", "detached", "object_resting".
std::string_view to_string(EventKind kind);
// Inverse of to_string(); nullopt for any other text.
std::optional<EventKind> event_kind_from_string(std::string_view text);

// The IDL enumerator's name: "SEGMENT_" or "EVENT_" and the name in capitals,
// e.g. "SEGMENT_APPROACH", "EVENT_OBJECT_RESTING"; "..._UNKNOWN" out of range.
std::string idl_name(Segment segment);
std::string idl_name(EventKind kind);

}  // namespace vdr::core
