#pragma once
// Strict reading of YAML documents, shared by every file the project reads:
// scenes, force and grasp parameters, glove files, deployments. Every problem
// reads "<source>:<line>:<col>: <path>: <problem>", where <path> is the key
// path of the offending node in the document ("channels[2].gain"), and is
// raised as the caller's own error type (see Raise).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vdr::yaml {

// The error of callers that have no error type of their own.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How a problem leaves the reader: throws the caller's error type with the
// whole message. It must not return.
using Raise = void (*)(const std::string& message);

template <typename E>
[[noreturn]] void raise(const std::string& message) {
  throw E(message);
}

// The whole file; raises "<path>: cannot read: <reason>" otherwise.
std::string read_file(const std::string& path, Raise raise = &yaml::raise<Error>);

// One document; raises "<source>:<line>:<col>: malformed YAML: <reason>" otherwise.
YAML::Node parse(const std::string& text, const std::string& source,
                 Raise raise = &yaml::raise<Error>);

// "a.b", or "b" when `parent` is empty.
std::string join_path(const std::string& parent, const std::string& key);
// "a[3]".
std::string index_path(const std::string& parent, std::size_t index);

// 15 significant digits, no trailing zeros.
std::string format_number(double value);

// What a node is, for "expected X, got Y": "nothing", "'text'", "a list", "a map".
std::string describe(const YAML::Node& node);

enum class Range { kAny, kPositive, kNonNegative };

// Why `value` lies outside `range` ("must be finite, got nan", "must be > 0,
// got -5", "must be >= 0, got -1"), or nullopt. Every range demands a finite value.
std::optional<std::string> range_problem(double value, Range range);

// A physical range: a value outside [lo, hi] (SI `unit`, e.g. "kg", "N/m"; empty
// for a dimensionless one) is not a parameter anyone means, and would be acted on
// (1e308 kg makes an infinite weight).
struct Bounds {
  double lo;
  double hi;
  std::string_view unit;
};

// "1e+308 outside [0, 1000] kg", "must be finite, got nan", or nullopt.
std::optional<std::string> range_problem(double value, const Bounds& bounds);

// Strict accessors of one document. `path` is the key path of `node`; the
// empty path is the whole document, shown as the root label ("document").
class Reader {
 public:
  explicit Reader(std::string source, Raise raise = &yaml::raise<Error>,
                  std::string root_label = "document");
  const std::string& source() const { return source_; }
  Raise raiser() const { return raise_; }

  // "<source>:<line>:<col>" of `node`, or "<source>" when it has no position.
  // An empty value ("key:") is placed at its key, once the key's map has been
  // through check_keys() or check_unique_keys().
  std::string where(const YAML::Node& node) const;
  // "<where>: <path>: <problem>".
  [[noreturn]] void fail(const YAML::Node& node, const std::string& path,
                         const std::string& problem) const;
  // A value that did not come from the document (e.g. set by a program):
  // "<source>: <path>: <problem>".
  [[noreturn]] void fail(const std::string& path, const std::string& problem) const;
  // fail(path, range_problem(...)) when `value` lies outside `range`.
  void check_range(double value, Range range, const std::string& path) const;
  void check_range(double value, const Bounds& bounds, const std::string& path) const;

  void require_map(const YAML::Node& node, const std::string& path) const;
  void require_sequence(const YAML::Node& node, const std::string& path) const;
  // `node` must be a map whose keys are plain names, all in `allowed`, none repeated.
  void check_keys(const YAML::Node& node, const std::string& path,
                  std::initializer_list<std::string_view> allowed) const {
    check_keys(node, path, allowed.begin(), allowed.end());
  }
  template <std::size_t N>
  void check_keys(const YAML::Node& node, const std::string& path,
                  const std::array<std::string_view, N>& allowed) const {
    check_keys(node, path, allowed.data(), allowed.data() + N);
  }
  void check_keys(const YAML::Node& node, const std::string& path,
                  const std::vector<std::string_view>& allowed) const {
    check_keys(node, path, allowed.data(), allowed.data() + allowed.size());
  }
  // Every key of a map is a non-empty name and appears once (for maps keyed by names).
  void check_unique_keys(const YAML::Node& node, const std::string& path) const;
  // For a map whose keys the caller checks itself: places its empty values at their keys.
  void remember_keys(const YAML::Node& map) const;
  // node[key]; fails naming `path` and `key` when absent. `node` must be a map.
  YAML::Node require(const YAML::Node& node, const std::string& path, const std::string& key) const;

  // A finite number inside `range` (YAML's .nan and .inf are numbers, but not finite).
  double number(const YAML::Node& node, const std::string& path, Range range = Range::kAny) const;
  // A finite number within `bounds`.
  double number(const YAML::Node& node, const std::string& path, const Bounds& bounds) const;
  // A decimal integer.
  int integer(const YAML::Node& node, const std::string& path) const;
  // true or false (and YAML's other spellings of them: yes, no, on, off).
  bool boolean(const YAML::Node& node, const std::string& path) const;
  // Any scalar, possibly empty.
  std::string scalar(const YAML::Node& node, const std::string& path) const;
  // A non-empty scalar.
  std::string text(const YAML::Node& node, const std::string& path) const;
  // A sequence of three finite numbers.
  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& path) const;

 private:
  void check_keys(const YAML::Node& node, const std::string& path, const std::string_view* first,
                  const std::string_view* last) const;

  std::string source_;
  Raise raise_;  // never null
  std::string root_label_;
  // Value nodes of the maps checked so far with their keys' marks: an empty
  // value is marked where the next token starts, its key is where to look.
  mutable std::vector<std::pair<YAML::Node, YAML::Mark>> key_marks_;
};

// A document and the reader of its source.
struct Document {
  Reader reader;
  YAML::Node root;
};

// parse() with a Reader for `source` that raises with `raise`.
Document parse_document(const std::string& text, const std::string& source,
                        Raise raise = &yaml::raise<Error>, std::string root_label = "document");

}  // namespace vdr::yaml
