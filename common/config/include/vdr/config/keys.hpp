#pragma once
// Strict reading of parameter files: every value is looked up by key, checked
// for type and range, and every problem becomes a KeyError whose message reads
// "<source>:<line>: key '<key>': <problem>" (the line is left out when it is
// not known, e.g. for checks of values that did not come from a file).
// Libraries catch KeyError and rethrow it as their own error type.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vdr::config {

class KeyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using KeySet = std::set<std::string, std::less<>>;
// handler(full_key, value, mark of the key)
using EntryHandler = std::function<void(const std::string&, const YAML::Node&, const YAML::Mark&)>;

enum class Range { kPositive, kNonNegative };

// 15 significant digits, no trailing zeros.
std::string format_number(double value);

[[noreturn]] void fail(std::string_view source, const YAML::Mark& mark, std::string_view key,
                       std::string_view problem);
[[noreturn]] void fail(std::string_view source, std::string_view key, std::string_view problem);

// Why `value` is outside `range` (not finite, not > 0, not >= 0), or nullopt.
std::optional<std::string> range_problem(double value, Range range);
void check_range(double value, Range range, std::string_view source, std::string_view key);

// The value readers report at `at`, the mark of the key: a missing value has
// no useful mark of its own.
std::string scalar_text(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                        std::string_view key);
double read_number(const YAML::Node& node, const YAML::Mark& at, Range range,
                   std::string_view source, std::string_view key);
int read_integer(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                 std::string_view key);
bool read_bool(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
               std::string_view key);
// A non-empty scalar.
std::string read_name(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                      std::string_view key);
// null, or [x, y, z] of finite numbers.
std::optional<Eigen::Vector3d> read_optional_vector(const YAML::Node& node, const YAML::Mark& at,
                                                    std::string_view source, std::string_view key);

// Calls handler for each entry of a mapping; refuses a node that is not a
// mapping (reported at `at`), keys that are not scalars, keys not in `known`
// (when given) and duplicates. `where` prefixes the keys ("friction.mu").
void for_each_entry(const YAML::Node& map, const YAML::Mark& at, std::string_view source,
                    std::string_view where, const KeySet* known, const EntryHandler& handler);
// A section: empty (null), or a mapping of known keys.
void read_section(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                  std::string_view section, const KeySet& known, const EntryHandler& handler);

// One YAML document; KeyError "<source>:<line>: malformed YAML: ..." otherwise.
YAML::Node parse_document(std::string_view yaml_text, std::string_view source);
// The whole file; KeyError "<path>: cannot open the <what>" / "cannot read".
std::string read_file(const std::string& path, std::string_view what);

}  // namespace vdr::config
