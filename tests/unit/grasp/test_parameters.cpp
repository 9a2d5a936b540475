#include <vdr/grasp/parameters.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace vdr::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string error_of(const std::string& yaml) {
  try {
    parse_parameters(yaml, "grasp.yaml");
  } catch (const ParameterError& error) {
    return error.what();
  }
  return "(accepted)";
}

void expect_same(const Parameters& a, const Parameters& b) {
  EXPECT_EQ(a.palm_link, b.palm_link);
  EXPECT_DOUBLE_EQ(a.min_contact_force_n, b.min_contact_force_n);
  EXPECT_EQ(a.min_contacts, b.min_contacts);
  EXPECT_DOUBLE_EQ(a.default_mu, b.default_mu);
  EXPECT_DOUBLE_EQ(a.plane_tolerance_m, b.plane_tolerance_m);
  EXPECT_NEAR(a.min_spread_rad, b.min_spread_rad, 1e-15);
  EXPECT_EQ(a.balance_gate, b.balance_gate);
  EXPECT_EQ(a.external_force_world_n.has_value(), b.external_force_world_n.has_value());
  EXPECT_DOUBLE_EQ(a.literal_tolerance_n, b.literal_tolerance_n);
  EXPECT_DOUBLE_EQ(a.capacity_safety_factor, b.capacity_safety_factor);
  EXPECT_EQ(a.cone_edges, b.cone_edges);
  EXPECT_DOUBLE_EQ(a.torque_length_m, b.torque_length_m);
  EXPECT_EQ(a.gate_force_closure, b.gate_force_closure);
  EXPECT_DOUBLE_EQ(a.min_epsilon, b.min_epsilon);
  EXPECT_DOUBLE_EQ(a.hysteresis_plane_m, b.hysteresis_plane_m);
  EXPECT_NEAR(a.hysteresis_spread_rad, b.hysteresis_spread_rad, 1e-15);
  EXPECT_DOUBLE_EQ(a.hysteresis_balance_n, b.hysteresis_balance_n);
  EXPECT_DOUBLE_EQ(a.hysteresis_friction, b.hysteresis_friction);
  EXPECT_DOUBLE_EQ(a.hysteresis_epsilon, b.hysteresis_epsilon);
  EXPECT_DOUBLE_EQ(a.hold_s, b.hold_s);
  EXPECT_DOUBLE_EQ(a.release_s, b.release_s);
  EXPECT_DOUBLE_EQ(a.contact_loss_s, b.contact_loss_s);
  EXPECT_DOUBLE_EQ(a.approach_distance_m, b.approach_distance_m);
  EXPECT_DOUBLE_EQ(a.approach_exit_margin_m, b.approach_exit_margin_m);
  EXPECT_DOUBLE_EQ(a.place_distance_m, b.place_distance_m);
  EXPECT_DOUBLE_EQ(a.place_exit_margin_m, b.place_exit_margin_m);
  EXPECT_DOUBLE_EQ(a.gravity_mps2, b.gravity_mps2);
  EXPECT_EQ(a.inherit_release_velocity, b.inherit_release_velocity);
}

TEST(GraspParameters, DeployedFileHoldsTheDefaults) {
  const Parameters dut = load_parameters(VDR_SOURCE_DIR "/deploy/config/grasp.yaml");
  expect_same(dut, Parameters{});
  EXPECT_NO_THROW(validate_parameters(Parameters{}, "defaults"));
}

TEST(GraspParameters, EmptyTextKeepsDefaults) {
  expect_same(parse_parameters("", "grasp.yaml"), Parameters{});
  expect_same(parse_parameters("plane:\nhysteresis: {}\n", "grasp.yaml"), Parameters{});
}

TEST(GraspParameters, ReadsEveryKey) {
  const Parameters dut = parse_parameters(R"(
palm_link: hand_base
min_contact_force_n: 0.05
min_contacts: 3
default_mu: 0.4
plane: {tolerance_m: 0.01, min_spread_deg: 120}
balance: {gate: literal, external_force_n: [0, 1.5, -5], literal_tolerance_n: 0.8,
          capacity_safety_factor: 1.5}
wrench: {cone_edges: 6, torque_length_m: 0.05, gate_force_closure: true, min_epsilon: 0.02}
hysteresis: {plane_m: 0.002, spread_deg: 10, balance_n: 0.1, friction: 0.03, epsilon: 0.004}
timing: {hold_s: 0.2, release_s: 0.3, contact_loss_s: 0.1}
segments: {approach_distance_m: 0.2, approach_exit_margin_m: 0.05, place_distance_m: 0.03,
           place_exit_margin_m: 0.02}
fall: {gravity_mps2: 1.62, inherit_release_velocity: true}
)",
                                          "grasp.yaml");
  EXPECT_EQ(dut.palm_link, "hand_base");
  EXPECT_EQ(dut.min_contacts, 3);
  EXPECT_NEAR(dut.min_spread_rad, 120.0 * kPi / 180.0, 1e-15);
  EXPECT_EQ(dut.balance_gate, BalanceGate::kLiteral);
  ASSERT_TRUE(dut.external_force_world_n.has_value());
  EXPECT_EQ(*dut.external_force_world_n, Eigen::Vector3d(0, 1.5, -5));
  EXPECT_EQ(dut.cone_edges, 6);
  EXPECT_TRUE(dut.gate_force_closure);
  EXPECT_NEAR(dut.hysteresis_spread_rad, 10.0 * kPi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(dut.release_s, 0.3);
  EXPECT_DOUBLE_EQ(dut.place_exit_margin_m, 0.02);
  EXPECT_DOUBLE_EQ(dut.gravity_mps2, 1.62);
  EXPECT_TRUE(dut.inherit_release_velocity);
}

TEST(GraspParameters, RefusesUnknownAndDuplicateKeysWithFileLineAndKey) {
  const std::string unknown = error_of("plane:\n  tolerence_m: 0.01\n");
  EXPECT_NE(unknown.find("grasp.yaml:2:3: plane: unknown key 'tolerence_m' (expected one of: "
                         "tolerance_m, min_spread_deg)"),
            std::string::npos)
      << unknown;
  const std::string top = error_of("hold_s: 0.1\n");
  EXPECT_NE(top.find("grasp.yaml:1:1: document: unknown key 'hold_s'"), std::string::npos) << top;
  const std::string duplicate = error_of("timing:\n  hold_s: 0.1\n  hold_s: 0.2\n");
  EXPECT_NE(duplicate.find("grasp.yaml:3:3: timing: duplicate key 'hold_s'"), std::string::npos)
      << duplicate;
}

TEST(GraspParameters, RefusesBadValuesNamingTheKey) {
  const struct {
    const char* yaml;
    const char* expected;
  } cases[] = {
      {"timing: {hold_s: -1}", "grasp.yaml:1:18: timing.hold_s: -1 outside [0, 3600] s"},
      {"min_contacts: 1", "min_contacts: must lie in [2, 64]"},
      {"min_contacts: 2.5", "grasp.yaml:1:15: min_contacts: expected an integer, got '2.5'"},
      {"default_mu: abc", "grasp.yaml:1:13: default_mu: expected a number, got 'abc'"},
      {"plane: {tolerance_m: 0}", "grasp.yaml:1:22: plane.tolerance_m: 0 outside [1e-06, 10] m"},
      {"plane: {min_spread_deg: 400}", "plane.min_spread_deg: 400 outside [0, 360] deg"},
      {"balance: {gate: vector}", "balance.gate: must be literal or capacity, got 'vector'"},
      {"balance: {external_force_n: [0, 0, 0]}", "balance.external_force_n: must be non-zero"},
      {"balance: {external_force_n: [1, 2]}",
       "balance.external_force_n: expected a list of 3 numbers, got 2 entries"},
      {"balance: {external_force_n: [1, x, 2]}",
       "grasp.yaml:1:33: balance.external_force_n[1]: expected a number, got 'x'"},
      {"wrench: {cone_edges: 2}", "wrench.cone_edges: must lie in [3, 64], got 2"},
      {"wrench: {gate_force_closure: maybe}",
       "wrench.gate_force_closure: expected true or false, got 'maybe'"},
      {"hysteresis: {plane_m: 0.01}", "hysteresis.plane_m: must be below plane.tolerance_m"},
      {"hysteresis: {friction: .nan}",
       "grasp.yaml:1:24: hysteresis.friction: must be finite, got nan"},
      {"balance: {gate: literal, literal_tolerance_n: 0.04}",
       "hysteresis.balance_n: must be below balance.literal_tolerance_n"},
      {"segments: {place_exit_margin_m: 0}",
       "segments.place_exit_margin_m: 0 outside [1e-06, 10] m"},
      {"fall: {gravity_mps2: -9.81}", "fall.gravity_mps2: -9.81 outside [0.001, 1000] m/s^2"},
      {"palm_link: ''", "palm_link: must not be empty"},
      {"plane: {min_spread_deg: 360}", "plane.min_spread_deg: must lie in [0, 360)"},
      // Finite but absurd values used to be acted on.
      {"min_contact_force_n: 1e308",
       "grasp.yaml:1:22: min_contact_force_n: 1e+308 outside [0, 10000] N"},
      {"default_mu: 1e300", "grasp.yaml:1:13: default_mu: 1e+300 outside [0, 10]"},
      {"balance: {literal_tolerance_n: 1e308}",
       "balance.literal_tolerance_n: 1e+308 outside [1e-06, 10000] N"},
      {"balance: {capacity_safety_factor: 1e9}",
       "balance.capacity_safety_factor: 1000000000 outside [0.001, 1000]"},
      {"balance: {external_force_n: [0, 0, -1e30]}",
       "balance.external_force_n: |F| 1e+30 outside [0, 10000] N"},
      {"wrench: {torque_length_m: 1e30}", "wrench.torque_length_m: 1e+30 outside [0, 10] m"},
      {"wrench: {min_epsilon: 5}", "wrench.min_epsilon: 5 outside [0, 1]"},
      {"timing: {release_s: 1e300}", "timing.release_s: 1e+300 outside [0, 3600] s"},
      {"segments: {approach_distance_m: 1e9}",
       "segments.approach_distance_m: 1000000000 outside [1e-06, 10] m"},
      {"fall: {gravity_mps2: 1e308}", "fall.gravity_mps2: 1e+308 outside [0.001, 1000] m/s^2"},
      {"timing: 5", "grasp.yaml:1:9: timing: expected a map, got '5'"},
      {"timing: {hold_s: }", "timing.hold_s: expected a number, got nothing"},
  };
  for (const auto& c : cases) {
    const std::string message = error_of(c.yaml);
    EXPECT_NE(message.find("grasp.yaml"), std::string::npos) << c.yaml << " -> " << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.yaml << " -> " << message;
  }
}

TEST(GraspParameters, RefusesMalformedAndMissingFiles) {
  const std::string malformed = error_of("plane: {tolerance_m: [1,\n");
  EXPECT_NE(malformed.find("grasp.yaml"), std::string::npos) << malformed;
  EXPECT_NE(malformed.find("malformed YAML"), std::string::npos) << malformed;
  try {
    load_parameters("/nonexistent/grasp.yaml");
    FAIL() << "loaded a missing file";
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string{error.what()}.find(
                  "/nonexistent/grasp.yaml: cannot read: No such file or directory"),
              std::string::npos)
        << error.what();
  }
}

TEST(GraspParameters, ValidateNamesTheKeyOfAProgrammaticValue) {
  Parameters p;
  p.release_s = std::nan("");
  try {
    validate_parameters(p, "service options");
    FAIL() << "accepted NaN";
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string{error.what()}.find(
                  "service options: timing.release_s: must be finite, got nan"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace vdr::grasp
