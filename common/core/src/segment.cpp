#include <vdr/core/segment.hpp>

#include <cctype>

namespace vdr::core {
namespace {

std::string capitals(std::string_view prefix, std::string_view name) {
  std::string out{prefix};
  for (const char c : name) out += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

}  // namespace

std::string_view to_string(Segment segment) { return kSegmentNames(segment); }

std::optional<Segment> segment_from_string(std::string_view text) {
  return kSegmentNames.parse(text);
}

std::string_view to_string(EventKind kind) { return kEventKindNames(kind); }

std::optional<EventKind> event_kind_from_string(std::string_view text) {
  return kEventKindNames.parse(text);
}

std::string idl_name(Segment segment) { return capitals("SEGMENT_", to_string(segment)); }

std::string idl_name(EventKind kind) { return capitals("EVENT_", to_string(kind)); }

}  // namespace vdr::core
