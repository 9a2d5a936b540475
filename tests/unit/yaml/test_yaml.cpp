#include <vdr/yaml/yaml.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

namespace vdr::yaml {
namespace {

// A caller's own error type: the reader must raise it, not yaml::Error.
class CallerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

constexpr Raise kRaise = &raise<CallerError>;

// The message of the CallerError that `read` raises on the document `text`.
std::string error_of(const std::string& text,
                     const std::function<void(const Reader&, const YAML::Node&)>& read) {
  try {
    const Document d = parse_document(text, "f.yaml", kRaise);
    read(d.reader, d.root);
  } catch (const CallerError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(YamlReader, MalformedYamlNamesLineAndColumn) {
  EXPECT_EQ(error_of("a: [1,\n", [](const Reader&, const YAML::Node&) {}),
            "f.yaml:2:1: malformed YAML: end of sequence flow not found");
}

TEST(YamlReader, UnknownAndDuplicateKeysNameTheMapAndTheKey) {
  const auto keys = [](const Reader& r, const YAML::Node& root) {
    r.check_keys(root, "", {"a", "b"});
    r.check_keys(r.require(root, "", "b"), "b", {"c"});
  };
  EXPECT_EQ(error_of("a: 1\nz: 2\n", keys),
            "f.yaml:2:1: document: unknown key 'z' (expected one of: a, b)");
  EXPECT_EQ(error_of("a: 1\na: 2\n", keys), "f.yaml:2:1: document: duplicate key 'a'");
  EXPECT_EQ(error_of("b:\n  c: 1\n  d: 2\n", keys),
            "f.yaml:3:3: b: unknown key 'd' (expected one of: c)");
  EXPECT_EQ(error_of("a: 1\n", keys), "f.yaml:1:1: document: missing key 'b'");
  EXPECT_EQ(error_of("- 1\n", keys), "f.yaml:1:1: document: expected a map, got a list");
  EXPECT_EQ(error_of("", keys), "f.yaml: document: expected a map, got nothing");
}

TEST(YamlReader, AnEmptyValueIsPlacedAtItsKey) {
  const auto number = [](const Reader& r, const YAML::Node& root) {
    r.check_keys(root, "", {"a", "b"});
    r.number(root["b"], "b");
  };
  EXPECT_EQ(error_of("a: 1\nb:\n", number), "f.yaml:2:1: b: expected a number, got nothing");
}

TEST(YamlReader, NumbersAreStrictAndFinite) {
  const auto number = [](Range range) {
    return [range](const Reader& r, const YAML::Node& root) { r.number(root["x"], "x", range); };
  };
  EXPECT_EQ(error_of("x: 1.5kg\n", number(Range::kAny)),
            "f.yaml:1:4: x: expected a number, got '1.5kg'");
  EXPECT_EQ(error_of("x: .nan\n", number(Range::kAny)), "f.yaml:1:4: x: must be finite, got nan");
  EXPECT_EQ(error_of("x: -.inf\n", number(Range::kAny)), "f.yaml:1:4: x: must be finite, got -inf");
  EXPECT_EQ(error_of("x: 0\n", number(Range::kPositive)), "f.yaml:1:4: x: must be > 0, got 0");
  EXPECT_EQ(error_of("x: -2\n", number(Range::kNonNegative)),
            "f.yaml:1:4: x: must be >= 0, got -2");
  EXPECT_EQ(error_of("x: [1]\n", number(Range::kAny)),
            "f.yaml:1:4: x: expected a number, got a list");
  const Document d = parse_document("x: +2.5e-3\n", "f.yaml", kRaise);
  EXPECT_DOUBLE_EQ(d.reader.number(d.root["x"], "x", Range::kPositive), 2.5e-3);
}

TEST(YamlReader, PhysicalRangesNameTheValueTheBoundsAndTheUnit) {
  const auto number = [](const Reader& r, const YAML::Node& root) {
    r.number(root["mass_kg"], "mass_kg", yaml::Bounds{0.0, 1000.0, "kg"});
  };
  EXPECT_EQ(error_of("mass_kg: 1e308\n", number),
            "f.yaml:1:10: mass_kg: 1e+308 outside [0, 1000] kg");
  EXPECT_EQ(error_of("mass_kg: -0.5\n", number), "f.yaml:1:10: mass_kg: -0.5 outside [0, 1000] kg");
  EXPECT_EQ(error_of("mass_kg: .nan\n", number), "f.yaml:1:10: mass_kg: must be finite, got nan");
  const Document d = parse_document("mass_kg: 1000\n", "f.yaml", kRaise);
  EXPECT_DOUBLE_EQ(d.reader.number(d.root["mass_kg"], "mass_kg", yaml::Bounds{0.0, 1000.0, "kg"}),
                   1000.0);
  EXPECT_EQ(yaml::range_problem(2.0, yaml::Bounds{0.0, 1.0, ""}), "2 outside [0, 1]");
}

TEST(YamlReader, IntegersBooleansNamesAndVectors) {
  EXPECT_EQ(error_of("n: 2.5\n",
                     [](const Reader& r, const YAML::Node& root) { r.integer(root["n"], "n"); }),
            "f.yaml:1:4: n: expected an integer, got '2.5'");
  EXPECT_EQ(error_of("b: maybe\n",
                     [](const Reader& r, const YAML::Node& root) { r.boolean(root["b"], "b"); }),
            "f.yaml:1:4: b: expected true or false, got 'maybe'");
  EXPECT_EQ(
      error_of("s: ''\n", [](const Reader& r, const YAML::Node& root) { r.text(root["s"], "s"); }),
      "f.yaml:1:4: s: expected a name, got ''");
  EXPECT_EQ(error_of("v: [1, 2]\n",
                     [](const Reader& r, const YAML::Node& root) { r.vector3(root["v"], "v"); }),
            "f.yaml:1:4: v: expected a list of 3 numbers, got 2 entries");
  EXPECT_EQ(error_of("v: [1, x, 2]\n",
                     [](const Reader& r, const YAML::Node& root) { r.vector3(root["v"], "v"); }),
            "f.yaml:1:8: v[1]: expected a number, got 'x'");
  const Document d = parse_document("n: -7\nb: yes\nv: [1, 2, 3]\n", "f.yaml", kRaise);
  EXPECT_EQ(d.reader.integer(d.root["n"], "n"), -7);
  EXPECT_TRUE(d.reader.boolean(d.root["b"], "b"));
  EXPECT_EQ(d.reader.vector3(d.root["v"], "v"), Eigen::Vector3d(1, 2, 3));
}

TEST(YamlReader, ValuesSetInCodeNameTheSourceAndTheKey) {
  const Reader r("options", kRaise);
  try {
    r.check_range(std::nan(""), Range::kNonNegative, "timing.hold_s");
    FAIL() << "accepted NaN";
  } catch (const CallerError& e) {
    EXPECT_STREQ(e.what(), "options: timing.hold_s: must be finite, got nan");
  }
  EXPECT_NO_THROW(r.check_range(0.0, Range::kNonNegative, "timing.hold_s"));
}

TEST(YamlReader, TheRootLabelNamesTheDocument) {
  try {
    const Reader r("d.yaml", kRaise, "deployment");
    r.check_keys(parse("x: 1\n", "d.yaml", kRaise), "", {"name"});
    FAIL() << "accepted an unknown key";
  } catch (const CallerError& e) {
    EXPECT_STREQ(e.what(), "d.yaml:1:1: deployment: unknown key 'x' (expected one of: name)");
  }
}

TEST(YamlReader, AnUnreadableFileIsNamed) {
  try {
    read_file("/nonexistent/f.yaml", kRaise);
    FAIL() << "read a missing file";
  } catch (const CallerError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/f.yaml: cannot read: No such file or directory");
  }
  EXPECT_THROW(read_file("/nonexistent/f.yaml"), Error);
}

}  // namespace
}  // namespace vdr::yaml
