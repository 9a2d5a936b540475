#include "yaml.hpp"

#include <sstream>

namespace vdr::monitor {

using json = nlohmann::ordered_json;

namespace {

std::string scalar(const json& v) {
  if (v.is_string()) return json(v.get<std::string>()).dump();  // quoted, escaped
  if (v.is_null()) return "null";
  return v.dump();
}

void yaml(const json& v, int indent, std::ostringstream& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (v.is_object()) {
    for (const auto& [key, value] : v.items()) {
      out << pad << key << ":";
      if ((value.is_object() || value.is_array()) && !value.empty()) {
        out << "\n";
        yaml(value, indent + 2, out);
      } else if (value.is_object()) {
        out << " {}\n";
      } else if (value.is_array()) {
        out << " []\n";
      } else {
        out << " " << scalar(value) << "\n";
      }
    }
  } else if (v.is_array()) {
    for (const auto& value : v) {
      if (value.is_object() && !value.empty()) {
        // The first member on the dash line, the rest aligned under it.
        std::ostringstream inner;
        yaml(value, indent + 2, inner);
        std::string text = inner.str();
        out << pad << "- " << text.substr(static_cast<std::size_t>(indent + 2));
      } else if (value.is_array() && !value.empty()) {
        out << pad << "-\n";
        yaml(value, indent + 2, out);
      } else {
        out << pad << "- " << scalar(value) << "\n";
      }
    }
  } else {
    out << pad << scalar(v) << "\n";
  }
}

}  // namespace

std::string to_yaml(const json& j) {
  std::ostringstream out;
  yaml(j, 0, out);
  return out.str();
}

}  // namespace vdr::monitor
