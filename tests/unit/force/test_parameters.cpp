#include <vdr/force/force_model.hpp>
#include <vdr/force/parameters.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace vdr::force {
namespace {

constexpr double kPi = 3.14159265358979323846;

void expect_paper_values(const Parameters& p) {
  EXPECT_DOUBLE_EQ(p.nominal_step_s, 0.01);
  EXPECT_DOUBLE_EQ(p.mass_kg, 0.1);
  EXPECT_DOUBLE_EQ(p.damping_n_s_per_m, 1000.0);
  EXPECT_DOUBLE_EQ(p.stiffness_n_per_m, 10000.0);
  EXPECT_DOUBLE_EQ(p.mu, 0.55);
  EXPECT_DOUBLE_EQ(p.fingertip_radius_m, 0.006);
}

// Parsing `yaml` must fail with a message containing every part.
void expect_refused(const std::string& yaml, const std::vector<std::string>& parts) {
  try {
    parse_parameters(yaml, "test.yaml");
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const ParameterError& error) {
    const std::string message = error.what();
    for (const auto& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos)
          << "message '" << message << "' lacks '" << part << "'";
    }
  }
}

TEST(ForceParameters, DefaultsAreThePapersValues) {
  const Parameters dut;
  expect_paper_values(dut);
  EXPECT_EQ(dut.mode, DeformationMode::kExact);
  EXPECT_NO_THROW(validate_parameters(dut, "defaults"));
}

TEST(ForceParameters, DeployedFileHoldsThePapersValues) {
  const Parameters dut = load_parameters(std::string{VDR_SOURCE_DIR} + "/deploy/config/force.yaml");
  expect_paper_values(dut);
  EXPECT_EQ(dut.mode, DeformationMode::kExact);
  EXPECT_TRUE(dut.paper_axis_object.isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_DOUBLE_EQ(dut.max_step_s, 0.05);
  EXPECT_NEAR(dut.max_friction_angle_rad, 85.0 * kPi / 180.0, 1e-15);
  EXPECT_TRUE(dut.mu_by_link.empty());
  EXPECT_TRUE(dut.mu_by_object.empty());
  EXPECT_TRUE(dut.mu_by_link_object.empty());
}

TEST(ForceParameters, ParsesEveryKey) {
  const Parameters dut = parse_parameters(R"(
nominal_step_s: 0.001
mass_kg: 0.2
damping_n_s_per_m: 500
stiffness_n_per_m: 20000
fingertip_radius_m: 0.008
mode: paper
paper_axis: -z
max_step_s: 0.004
max_friction_angle_deg: 80
friction:
  mu: 0.4
  links: {thumb_tip: 0.7}
  objects: {cylinder: 0.3, sphere: 0.9}
  pairs:
    - {link: thumb_tip, object: sphere, mu: 0.2}
)",
                                          "test.yaml");
  EXPECT_DOUBLE_EQ(dut.nominal_step_s, 0.001);
  EXPECT_DOUBLE_EQ(dut.mass_kg, 0.2);
  EXPECT_DOUBLE_EQ(dut.damping_n_s_per_m, 500.0);
  EXPECT_DOUBLE_EQ(dut.stiffness_n_per_m, 20000.0);
  EXPECT_DOUBLE_EQ(dut.fingertip_radius_m, 0.008);
  EXPECT_EQ(dut.mode, DeformationMode::kPaper);
  EXPECT_TRUE(dut.paper_axis_object.isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_DOUBLE_EQ(dut.max_step_s, 0.004);
  EXPECT_NEAR(dut.max_friction_angle_rad, 80.0 * kPi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(dut.mu, 0.4);
  EXPECT_DOUBLE_EQ(dut.mu_by_link.at("thumb_tip"), 0.7);
  EXPECT_DOUBLE_EQ(dut.mu_by_object.at("cylinder"), 0.3);
  EXPECT_DOUBLE_EQ(dut.mu_by_link_object.at({"thumb_tip", "sphere"}), 0.2);
}

TEST(ForceParameters, AbsentKeysKeepDefaults) {
  const Parameters dut = parse_parameters("mode: paper_radial\n", "test.yaml");
  expect_paper_values(dut);
  EXPECT_EQ(dut.mode, DeformationMode::kPaperRadial);
  const Parameters empty = parse_parameters("# only a comment\n", "test.yaml");
  expect_paper_values(empty);
  const Parameters no_overrides =
      parse_parameters("friction:\n  links:\n  objects: {}\n  pairs: []\n", "test.yaml");
  EXPECT_TRUE(no_overrides.mu_by_link.empty());
  EXPECT_TRUE(no_overrides.mu_by_object.empty());
  EXPECT_TRUE(no_overrides.mu_by_link_object.empty());
  EXPECT_NO_THROW(parse_parameters("friction:\n", "test.yaml"));
}

TEST(ForceParameters, FrictionCoefficientPrecedence) {
  Parameters p;
  p.mu = 0.55;
  p.mu_by_link = {{"thumb_tip", 0.7}, {"index_tip", 0.2}};
  p.mu_by_object = {{"cylinder", 0.3}};
  p.mu_by_link_object = {{{"thumb_tip", "cylinder"}, 0.9}};
  EXPECT_DOUBLE_EQ(friction_coefficient(p, "middle_tip", "sphere"), 0.55);   // default
  EXPECT_DOUBLE_EQ(friction_coefficient(p, "thumb_tip", "sphere"), 0.7);     // link
  EXPECT_DOUBLE_EQ(friction_coefficient(p, "middle_tip", "cylinder"), 0.3);  // object
  EXPECT_DOUBLE_EQ(friction_coefficient(p, "index_tip", "cylinder"), 0.2);   // min(link, object)
  EXPECT_DOUBLE_EQ(friction_coefficient(p, "thumb_tip", "cylinder"), 0.9);   // pair
}

TEST(ForceParameters, ModeNamesRoundTrip) {
  for (const auto mode :
       {DeformationMode::kPaper, DeformationMode::kPaperRadial, DeformationMode::kExact}) {
    EXPECT_EQ(deformation_mode_from_string(to_string(mode)), mode);
  }
  EXPECT_FALSE(deformation_mode_from_string("Paper").has_value());
}

TEST(ForceParameters, RefusesNonsenseWithFileLineAndKey) {
  expect_refused("mass_kg: 0.1\nstiffness_n_per_m: -5\n",
                 {"test.yaml:2:20: stiffness_n_per_m: -5 outside [1, 100000000] N/m"});
  expect_refused("stiffness_n_per_m: 0\n", {"test.yaml:1", "stiffness_n_per_m"});
  expect_refused("nominal_step_s: 0\n", {"test.yaml:1", "nominal_step_s", "outside [1e-05, 10] s"});
  expect_refused("nominal_step_s: -0.01\n", {"test.yaml:1", "nominal_step_s", "-0.01"});
  expect_refused("mass_kg: .nan\n", {"test.yaml:1", "mass_kg", "finite"});
  expect_refused("damping_n_s_per_m: -1\n", {"damping_n_s_per_m: -1 outside [0, 1000000] N s/m"});
  expect_refused("fingertip_radius_m: .inf\n", {"fingertip_radius_m", "finite"});
  expect_refused("mass_kg: heavy\n", {"test.yaml:1", "mass_kg", "number", "heavy"});
  expect_refused("mass_kg:\n", {"test.yaml:1:1: mass_kg: expected a number, got nothing"});
  expect_refused("mass_kg: [1, 2]\n", {"test.yaml:1:10: mass_kg: expected a number, got a list"});
  expect_refused("mode: hertz\n", {"test.yaml:1", "mode", "hertz", "paper_radial"});
  expect_refused("paper_axis: q\n", {"paper_axis", "'q'"});
  expect_refused("stifness_n_per_m: 1\n",
                 {"test.yaml:1", "stifness_n_per_m", "unknown key", "stiffness_n_per_m"});
  expect_refused("mass_kg: 0.1\nmass_kg: 0.2\n", {"test.yaml:2", "mass_kg", "duplicate"});
  expect_refused("max_step_s: 0.005\n", {"test.yaml", "max_step_s", "nominal_step_s", "0.005"});
  expect_refused("max_friction_angle_deg: 90\n", {"test.yaml:1", "max_friction_angle_deg", "< 90"});
  expect_refused("- 1\n- 2\n", {"test.yaml:1:1: document: expected a map, got a list"});
  expect_refused("mass_kg: [1, 2\n", {"test.yaml", "malformed YAML"});
}

TEST(ForceParameters, RefusesBadFriction) {
  expect_refused("friction:\n  mu: -0.1\n", {"test.yaml:2:7: friction.mu: -0.1 outside [0, 10]"});
  expect_refused("friction:\n  mu: .nan\n", {"friction.mu", "finite"});
  expect_refused("friction:\n  links:\n    thumb_tip: -1\n",
                 {"test.yaml:3", "friction.links.thumb_tip", "outside [0, 10]"});
  expect_refused("friction:\n  objects: {cylinder: slippery}\n",
                 {"friction.objects.cylinder", "number"});
  expect_refused(
      "friction:\n  muu: 0.5\n",
      {"test.yaml:2:3: friction: unknown key 'muu' (expected one of: mu, links, objects, pairs)"});
  expect_refused("friction:\n  pairs:\n    - {link: thumb_tip, object: cylinder}\n",
                 {"test.yaml:3", "friction.pairs[0]", "mu"});
  expect_refused("friction:\n  pairs:\n    - {link: a, object: b, mu: 0.1, extra: 1}\n",
                 {"friction.pairs[0]: unknown key 'extra'"});
  expect_refused(
      "friction:\n  pairs:\n    - {link: a, object: b, mu: 0.1}\n    - {link: a, object: b, mu: "
      "0.2}\n",
      {"test.yaml:4", "friction.pairs[1]", "duplicate"});
  expect_refused("friction:\n  pairs: {link: a}\n",
                 {"test.yaml:2:10: friction.pairs: expected a list, got a map"});
  expect_refused("friction: 0.5\n", {"test.yaml:1:11: friction: expected a map, got '0.5'"});
  expect_refused("friction:\n  links: 4\n",
                 {"test.yaml:2:10: friction.links: expected a map, got '4'"});
  // tan(85 deg) = 11.43: a cone this wide would contain capped contacts.
  expect_refused("max_friction_angle_deg: 80\nfriction:\n  mu: 6\n",
                 {"friction.mu", "tan(max_friction_angle_deg)"});
  expect_refused("friction:\n  mu: 20\n", {"test.yaml:2:7: friction.mu: 20 outside [0, 10]"});
  expect_refused("max_friction_angle_deg: 20\n", {"friction.mu", "tan(max_friction_angle_deg)"});
}

// Finite but absurd values were acted on: stiffness 1e308 N/m made 5e306 N.
TEST(ForceParameters, EachParameterHasAPhysicalRange) {
  expect_refused("stiffness_n_per_m: 1e308\n",
                 {"test.yaml:1:20: stiffness_n_per_m: 1e+308 outside [1, 100000000] N/m"});
  expect_refused("mass_kg: 1e308\n", {"test.yaml:1:10: mass_kg: 1e+308 outside [0, 100] kg"});
  expect_refused("damping_n_s_per_m: 1e300\n",
                 {"test.yaml:1:20: damping_n_s_per_m: 1e+300 outside"});
  expect_refused("fingertip_radius_m: 5\n",
                 {"test.yaml:1:21: fingertip_radius_m: 5 outside [0.0001, 0.1] m"});
  expect_refused("max_deformation_m: 1e30\n",
                 {"test.yaml:1:20: max_deformation_m: 1e+30 outside [1e-05, 1] m"});
  expect_refused("max_step_s: 1e9\n",
                 {"test.yaml:1:13: max_step_s: 1000000000 outside [1e-05, 10] s"});
  Parameters p;
  p.stiffness_n_per_m = 1e308;
  EXPECT_THROW(ForceModel{p}, ParameterError);
  EXPECT_NO_THROW(parse_parameters("stiffness_n_per_m: 1e8\nmass_kg: 100\nmax_deformation_m: 1\n",
                                   "test.yaml"));
}

TEST(ForceParameters, MissingFileIsNamed) {
  try {
    load_parameters("/nonexistent/force.yaml");
    ADD_FAILURE() << "loaded a missing file";
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string{error.what()}.find("/nonexistent/force.yaml"), std::string::npos);
  }
}

TEST(ForceParameters, ModelRefusesInvalidParameters) {
  Parameters p;
  p.stiffness_n_per_m = -1.0;
  try {
    ForceModel dut{p};
    ADD_FAILURE() << "constructed with negative stiffness";
  } catch (const ParameterError& error) {
    EXPECT_NE(std::string{error.what()}.find("stiffness_n_per_m"), std::string::npos);
  }
  Parameters q;
  q.mu_by_link["thumb_tip"] = std::nan("");
  EXPECT_THROW(ForceModel{q}, ParameterError);
  Parameters r;
  r.paper_axis_object = Eigen::Vector3d(1.0, 1.0, 0.0);
  EXPECT_THROW(ForceModel{r}, ParameterError);
}

}  // namespace
}  // namespace vdr::force
