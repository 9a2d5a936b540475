#include <vdr/config/keys.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace vdr::config {

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(15);
  out << value;
  return out.str();
}

void fail(std::string_view source, const YAML::Mark& mark, std::string_view key,
          std::string_view problem) {
  std::string message{source};
  if (mark.line >= 0) message += ":" + std::to_string(mark.line + 1);
  message += ": key '";
  message += key;
  message += "': ";
  message += problem;
  throw KeyError(message);
}

void fail(std::string_view source, std::string_view key, std::string_view problem) {
  fail(source, YAML::Mark::null_mark(), key, problem);
}

std::optional<std::string> range_problem(double value, Range range) {
  if (!std::isfinite(value)) return "must be a finite number, got " + format_number(value);
  if (range == Range::kPositive && !(value > 0.0)) {
    return "must be > 0, got " + format_number(value);
  }
  if (range == Range::kNonNegative && !(value >= 0.0)) {
    return "must be >= 0, got " + format_number(value);
  }
  return std::nullopt;
}

void check_range(double value, Range range, std::string_view source, std::string_view key) {
  if (auto problem = range_problem(value, range)) fail(source, key, *problem);
}

std::string scalar_text(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                        std::string_view key) {
  if (node.IsNull()) fail(source, at, key, "has no value");
  if (!node.IsScalar()) fail(source, at, key, "must be a scalar");
  return node.Scalar();
}

double read_number(const YAML::Node& node, const YAML::Mark& at, Range range,
                   std::string_view source, std::string_view key) {
  const std::string text = scalar_text(node, at, source, key);
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(source, at, key, "must be a number, got '" + text + "'");
  }
  if (auto problem = range_problem(value, range)) fail(source, at, key, *problem);
  return value;
}

int read_integer(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                 std::string_view key) {
  const std::string text = scalar_text(node, at, source, key);
  try {
    return node.as<int>();
  } catch (const YAML::Exception&) {
    fail(source, at, key, "must be an integer, got '" + text + "'");
  }
}

bool read_bool(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
               std::string_view key) {
  const std::string text = scalar_text(node, at, source, key);
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    fail(source, at, key, "must be true or false, got '" + text + "'");
  }
}

std::string read_name(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                      std::string_view key) {
  std::string name = scalar_text(node, at, source, key);
  if (name.empty()) fail(source, at, key, "must not be empty");
  return name;
}

std::optional<Eigen::Vector3d> read_optional_vector(const YAML::Node& node, const YAML::Mark& at,
                                                    std::string_view source, std::string_view key) {
  if (node.IsNull()) return std::nullopt;
  if (!node.IsSequence() || node.size() != 3) {
    fail(source, at, key, "must be null or a sequence of 3 numbers [x, y, z]");
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string element_key = std::string{key} + "[" + std::to_string(i) + "]";
    const YAML::Node element = node[i];
    const std::string text = scalar_text(element, at, source, element_key);
    double value = 0.0;
    try {
      value = element.as<double>();
    } catch (const YAML::Exception&) {
      fail(source, at, element_key, "must be a number, got '" + text + "'");
    }
    if (!std::isfinite(value)) {
      fail(source, at, element_key, "must be a finite number, got " + text);
    }
    v(static_cast<Eigen::Index>(i)) = value;
  }
  return v;
}

void for_each_entry(const YAML::Node& map, const YAML::Mark& at, std::string_view source,
                    std::string_view where, const KeySet* known, const EntryHandler& handler) {
  if (!map.IsMap()) fail(source, at, where.empty() ? "(top level)" : where, "must be a mapping");
  KeySet seen;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) fail(source, entry.first.Mark(), where, "keys must be scalars");
    const std::string key = entry.first.Scalar();
    const std::string full_key = where.empty() ? key : std::string{where} + "." + key;
    if (known != nullptr && known->count(key) == 0) {
      std::string expected;
      for (const auto& name : *known) expected += (expected.empty() ? "" : ", ") + name;
      fail(source, entry.first.Mark(), full_key, "unknown key (expected one of: " + expected + ")");
    }
    if (!seen.insert(key).second) fail(source, entry.first.Mark(), full_key, "duplicate key");
    handler(full_key, entry.second, entry.first.Mark());
  }
}

void read_section(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                  std::string_view section, const KeySet& known, const EntryHandler& handler) {
  if (node.IsNull()) return;
  for_each_entry(node, at, source, section, &known, handler);
}

YAML::Node parse_document(std::string_view yaml_text, std::string_view source) {
  try {
    return YAML::Load(std::string{yaml_text});
  } catch (const YAML::Exception& error) {
    std::string message{source};
    if (error.mark.line >= 0) message += ":" + std::to_string(error.mark.line + 1);
    throw KeyError(message + ": malformed YAML: " + error.msg);
  }
}

std::string read_file(const std::string& path, std::string_view what) {
  std::ifstream file(path);
  if (!file) throw KeyError(path + ": cannot open the " + std::string{what});
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw KeyError(path + ": cannot read the " + std::string{what});
  return text.str();
}

}  // namespace vdr::config
