#include <vdr/yaml/yaml.hpp>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace vdr::yaml {
namespace {

std::string location(const std::string& source, const YAML::Mark& mark) {
  std::string out = source;
  if (!mark.is_null()) {
    out += ':' + std::to_string(mark.line + 1) + ':' + std::to_string(mark.column + 1);
  }
  return out;
}

// Raise must throw; a Raise that returns would let a reader go on with a
// value it has refused.
[[noreturn]] void raise_with(Raise raise, const std::string& message) {
  raise(message);
  std::abort();
}

// YAML 1.2's spellings of the non-finite floats, which std::from_chars does not read.
std::optional<double> yaml_special_float(std::string_view s) {
  if (s == ".nan" || s == ".NaN" || s == ".NAN") return std::nan("");
  bool negative = false;
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  if (s == ".inf" || s == ".Inf" || s == ".INF") {
    return negative ? -HUGE_VAL : HUGE_VAL;
  }
  return std::nullopt;
}

}  // namespace

std::string read_file(const std::string& path, Raise raise) {
  std::ifstream in(path, std::ios::binary);
  if (!in) raise_with(raise, path + ": cannot read: " + std::strerror(errno));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) raise_with(raise, path + ": cannot read: I/O error");
  return contents.str();
}

YAML::Node parse(const std::string& text, const std::string& source, Raise raise) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    raise_with(raise, location(source, e.mark) + ": malformed YAML: " + e.msg);
  }
}

std::string join_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::string index_path(const std::string& parent, std::size_t index) {
  return parent + "[" + std::to_string(index) + "]";
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(15);
  out << value;
  return out.str();
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

std::optional<std::string> range_problem(double value, Range range) {
  if (!std::isfinite(value)) return "must be finite, got " + format_number(value);
  if (range == Range::kPositive && !(value > 0.0)) {
    return "must be > 0, got " + format_number(value);
  }
  if (range == Range::kNonNegative && !(value >= 0.0)) {
    return "must be >= 0, got " + format_number(value);
  }
  return std::nullopt;
}

std::optional<std::string> range_problem(double value, const Bounds& bounds) {
  if (!std::isfinite(value)) return "must be finite, got " + format_number(value);
  if (value >= bounds.lo && value <= bounds.hi) return std::nullopt;
  std::string problem = format_number(value) + " outside [" + format_number(bounds.lo) + ", " +
                        format_number(bounds.hi) + "]";
  if (!bounds.unit.empty()) problem += " " + std::string{bounds.unit};
  return problem;
}

Reader::Reader(std::string source, Raise raise, std::string root_label)
    : source_(std::move(source)),
      raise_(raise != nullptr ? raise : &yaml::raise<Error>),
      root_label_(std::move(root_label)) {}

std::string Reader::where(const YAML::Node& node) const {
  if (!node.IsDefined()) return source_;
  YAML::Mark mark = node.Mark();
  if (node.IsNull()) {
    for (const auto& [value, key_mark] : key_marks_) {
      if (value.is(node)) mark = key_mark;
    }
  }
  return location(source_, mark);
}

void Reader::fail(const YAML::Node& node, const std::string& path,
                  const std::string& problem) const {
  raise_with(raise_, where(node) + ": " + (path.empty() ? root_label_ : path) + ": " + problem);
}

void Reader::fail(const std::string& path, const std::string& problem) const {
  raise_with(raise_, source_ + ": " + (path.empty() ? root_label_ : path) + ": " + problem);
}

void Reader::check_range(double value, Range range, const std::string& path) const {
  if (auto problem = range_problem(value, range)) fail(path, *problem);
}

void Reader::check_range(double value, const Bounds& bounds, const std::string& path) const {
  if (auto problem = range_problem(value, bounds)) fail(path, *problem);
}

void Reader::require_map(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) fail(node, path, "expected a map, got " + describe(node));
}

void Reader::require_sequence(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) fail(node, path, "expected a list, got " + describe(node));
}

void Reader::remember_keys(const YAML::Node& map) const {
  for (const auto& entry : map) key_marks_.emplace_back(entry.second, entry.first.Mark());
}

void Reader::check_keys(const YAML::Node& node, const std::string& path,
                        const std::string_view* first, const std::string_view* last) const {
  require_map(node, path);
  remember_keys(node);
  std::set<std::string, std::less<>> seen;
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar()) fail(key, path, "keys must be plain names, got " + describe(key));
    const std::string& name = key.Scalar();
    bool known = false;
    for (const auto* a = first; a != last; ++a) known = known || *a == name;
    if (!known) {
      std::string expected;
      for (const auto* a = first; a != last; ++a) {
        if (!expected.empty()) expected += ", ";
        expected += *a;
      }
      fail(key, path, "unknown key '" + name + "' (expected one of: " + expected + ")");
    }
    if (!seen.insert(name).second) fail(key, path, "duplicate key '" + name + "'");
  }
}

void Reader::check_unique_keys(const YAML::Node& node, const std::string& path) const {
  require_map(node, path);
  remember_keys(node);
  std::set<std::string, std::less<>> seen;
  for (const auto& entry : node) {
    const YAML::Node& key = entry.first;
    if (!key.IsScalar() || key.Scalar().empty()) {
      fail(key, path, "keys must be non-empty names, got " + describe(key));
    }
    if (!seen.insert(key.Scalar()).second) fail(key, path, "duplicate key '" + key.Scalar() + "'");
  }
}

YAML::Node Reader::require(const YAML::Node& node, const std::string& path,
                           const std::string& key) const {
  require_map(node, path);
  const YAML::Node child = node[key];
  if (!child.IsDefined()) fail(node, path, "missing key '" + key + "'");
  return child;
}

double Reader::number(const YAML::Node& node, const std::string& path, Range range) const {
  if (!node.IsScalar()) fail(node, path, "expected a number, got " + describe(node));
  const std::string& s = node.Scalar();
  double value = 0.0;
  if (const auto special = yaml_special_float(s)) {
    value = *special;
  } else {
    const char* first = s.data();
    const char* last = s.data() + s.size();
    if (first != last && *first == '+') ++first;
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec != std::errc{} || end != last || first == last) {
      fail(node, path, "expected a number, got '" + s + "'");
    }
  }
  if (auto problem = range_problem(value, range)) fail(node, path, *problem);
  return value;
}

double Reader::number(const YAML::Node& node, const std::string& path, const Bounds& bounds) const {
  const double value = number(node, path, Range::kAny);
  if (auto problem = range_problem(value, bounds)) fail(node, path, *problem);
  return value;
}

int Reader::integer(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, "expected an integer, got " + describe(node));
  const std::string& s = node.Scalar();
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  int value = 0;
  const auto [end, ec] = std::from_chars(first, last, value);
  if (ec != std::errc{} || end != last || first == last) {
    fail(node, path, "expected an integer, got '" + s + "'");
  }
  return value;
}

bool Reader::boolean(const YAML::Node& node, const std::string& path) const {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    fail(node, path, "expected true or false, got " + describe(node));
  }
  return value;
}

std::string Reader::scalar(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) fail(node, path, "expected a string, got " + describe(node));
  return node.Scalar();
}

std::string Reader::text(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar() || node.Scalar().empty()) {
    fail(node, path, "expected a name, got " + describe(node));
  }
  return node.Scalar();
}

Eigen::Vector3d Reader::vector3(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence() || node.size() != 3) {
    fail(node, path,
         "expected a list of 3 numbers, got " +
             (node.IsSequence() ? std::to_string(node.size()) + " entries" : describe(node)));
  }
  Eigen::Vector3d v;
  for (std::size_t i = 0; i < 3; ++i) {
    v[static_cast<Eigen::Index>(i)] = number(node[i], index_path(path, i));
  }
  return v;
}

Document parse_document(const std::string& text, const std::string& source, Raise raise,
                        std::string root_label) {
  YAML::Node root = parse(text, source, raise);
  return Document{Reader(source, raise, std::move(root_label)), std::move(root)};
}

}  // namespace vdr::yaml
