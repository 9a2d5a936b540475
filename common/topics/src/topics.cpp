#include <vdr/topics/topics.hpp>

#include <vdr/core/enum_names.hpp>

#include <cstddef>

namespace vdr::topics {

namespace {
constexpr auto kQosNames =
    core::enum_names<QosClass>("stream", "state", "event", "lockstep", "monitor");
static_assert(kQosNames.size() == static_cast<std::size_t>(QosClass::kMonitor) + 1);
}  // namespace

std::string_view to_string(QosClass qos) { return kQosNames(qos); }

std::optional<QosClass> qos_class_from_string(std::string_view text) {
  return kQosNames.parse(text);
}

const Topic* find(std::string_view name) {
  for (const Topic& t : kAll) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

std::vector<std::string> names() {
  std::vector<std::string> out;
  out.reserve(kAll.size());
  for (const Topic& t : kAll) out.emplace_back(t.name);
  return out;
}

}  // namespace vdr::topics
