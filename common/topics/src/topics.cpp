#include <vdr/topics/topics.hpp>

#include <cstddef>

namespace vdr::topics {

namespace {
constexpr std::array<std::string_view, 5> kQosNames{"stream", "state", "event", "lockstep",
                                                    "monitor"};
}  // namespace

std::string_view to_string(QosClass qos) { return kQosNames[static_cast<std::size_t>(qos)]; }

std::optional<QosClass> qos_class_from_string(std::string_view text) {
  for (std::size_t i = 0; i < kQosNames.size(); ++i) {
    if (kQosNames[i] == text) return static_cast<QosClass>(i);
  }
  return std::nullopt;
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
