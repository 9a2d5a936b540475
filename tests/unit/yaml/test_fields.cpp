#include <vdr/yaml/fields.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace vdr::yaml {
namespace {

class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Settings {
  double rate_hz{10.0};
  double angle_rad{0.5};
  int count{3};
  bool enabled{false};
};

const ParameterFile<Settings, SettingsError>& file() {
  static const std::vector<Field<Settings>> kFields{
      number_field("rate_hz", &Settings::rate_hz, Range::kPositive),
      number_field("limits.angle_deg", &Settings::angle_rad, Range::kNonNegative,
                   3.14159265358979323846 / 180.0),
      integer_field("limits.count", &Settings::count),
      boolean_field("enabled", &Settings::enabled),
  };
  static const ParameterFile<Settings, SettingsError> kFile{kFields};
  return kFile;
}

std::string error_of(const std::string& text) {
  try {
    file().parse(text, "s.yaml");
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(YamlFields, AbsentKeysAndEmptySectionsKeepTheDefaults) {
  const Settings dut = file().parse("limits:\n", "s.yaml");
  EXPECT_EQ(dut.rate_hz, 10.0);
  EXPECT_EQ(dut.count, 3);
  const Settings empty = file().parse("", "s.yaml");
  EXPECT_EQ(empty.angle_rad, 0.5);
}

TEST(YamlFields, ReadsTopLevelKeysAndSectionsWithTheirUnits) {
  const Settings dut =
      file().parse("rate_hz: 50\nenabled: true\nlimits: {angle_deg: 90, count: 7}\n", "s.yaml");
  EXPECT_EQ(dut.rate_hz, 50.0);
  EXPECT_TRUE(dut.enabled);
  EXPECT_NEAR(dut.angle_rad, 3.14159265358979323846 / 2.0, 1e-15);
  EXPECT_EQ(dut.count, 7);
}

TEST(YamlFields, UnknownKeysListTheKnownOnesOfTheirLevel) {
  EXPECT_EQ(error_of("rate: 1\n"),
            "s.yaml:1:1: document: unknown key 'rate' (expected one of: rate_hz, limits, enabled)");
  EXPECT_EQ(error_of("limits: {angle: 1}\n"),
            "s.yaml:1:10: limits: unknown key 'angle' (expected one of: angle_deg, count)");
  EXPECT_EQ(error_of("limits: 4\n"), "s.yaml:1:9: limits: expected a map, got '4'");
  EXPECT_EQ(error_of("limits: {count: 1}\nlimits: {count: 2}\n"),
            "s.yaml:2:1: document: duplicate key 'limits'");
}

TEST(YamlFields, ValuesAreCheckedInTheFileAndInCode) {
  EXPECT_EQ(error_of("rate_hz: -1\n"), "s.yaml:1:10: rate_hz: must be > 0, got -1");
  Settings s;
  s.angle_rad = -0.1;
  try {
    file().validate(s, "code");
    FAIL() << "accepted a negative angle";
  } catch (const SettingsError& e) {
    // Reported in the file's unit, under the file's key.
    EXPECT_NE(std::string(e.what()).find("code: limits.angle_deg: must be >= 0, got -5.7"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vdr::yaml
