// The paper's section 7.1 press simulated in MuJoCo, the contact's stiffness
// and damping set through solref = (-k, -b) (docs/validation.md, "MuJoCo
// reference"): MuJoCo applies the law asked for, its normal force agrees with
// the IMPACT stand-in within the argued bar, the one large difference is the
// IMPACT damping ramp at first touch, and a wrong law is caught.

#include <vdr/model/model.hpp>
#include <vdr/robot/press_sim.hpp>
#include <vdr/robot/robot_sim.hpp>
#include <vdr/validation/mujoco_validation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace vdr::validation {
namespace {

ExperimentConfig paper_config() { return default_config(VDR_MODELS_DIR); }

void print(const char* what, const ErrorStats& e) {
  std::printf("%s: %zu samples, mean %.4f N, RMS %.4f N, largest %.4f N at %.2f s\n", what,
              e.samples, e.mean_abs_n, e.rms_n, e.max_abs_n, e.max_abs_time_s);
}

const MujocoResult& baseline() {
  static const MujocoResult result = run_mujoco_validation(paper_config(), MujocoConfig{});
  return result;
}

// The bar (kMujocoMeanBarN, 0.02 N on the mean) adds up what the two
// references may differ by: the IMPACT ramp at the first contact sample (at
// most b x_dot = 2 N there, over 255 samples: 0.008 N), MuJoCo's (1/R) x_ddot
// (0.83 kg x 2.2e-3 m/s^2 = 0.002 N), and the joints' tracking (0.2 um, 1 um/s:
// 0.003 N). Past the first sample nothing but the last two remains: 0.01 N.
TEST(MujocoValidation, NormalForceAgreesWithTheImpactReference) {
  const MujocoResult& r = baseline();
  print("MuJoCo - IMPACT", r.vs_reference);
  print("MuJoCo - IMPACT after the first contact sample", r.vs_reference_after);
  print("MuJoCo - virtual (paper mode)", r.vs_paper);
  EXPECT_EQ(r.contact_samples, r.force.contact_samples);
  EXPECT_EQ(r.compared_samples, r.force.contact_samples);
  EXPECT_TRUE(mujoco_bar_met(r));
  EXPECT_LE(r.vs_reference.mean_abs_n, kMujocoMeanBarN);
  EXPECT_LE(r.vs_reference_after.max_abs_n, 0.01);
  EXPECT_NEAR(r.peak_normal_force_n, r.force.peak_reference_normal_n, 0.01);
  // The paper's virtual f differs from MuJoCo as it differs from IMPACT
  // (docs/validation.md: the half-step lag of eq. 5 and the entry rule).
  EXPECT_LT(r.vs_paper.mean_abs_n, kPaperModeMeanBarN);
}

TEST(MujocoValidation, MujocoAppliesTheLawSetThroughSolref) {
  const MujocoResult& r = baseline();
  const double k = r.force.config.force.stiffness_n_per_m;
  const double b = r.force.config.force.damping_n_s_per_m;
  EXPECT_EQ(r.solref_stiffness, k);  // solref = (-k, -b), as given
  EXPECT_EQ(r.solref_damping, b);
  EXPECT_NEAR(r.impedance, 1.0 - 1.0 / r.diag_approx, 1e-12);
  EXPECT_NEAR(r.law_stiffness_n_per_m, k, 1e-6 * k);
  EXPECT_NEAR(r.law_damping_n_s_per_m, b, 1e-6 * b);
  EXPECT_NEAR(r.law_inertia_kg, r.impedance, 1e-9);
  // MuJoCo's geometry is the exact one, and the joints follow their angles.
  EXPECT_LT(r.max_tip_error_m, 1e-6);
  EXPECT_LT(r.max_depth_error_m, 1e-6);
  EXPECT_LT(r.max_rate_error_mps, 5e-6);
  // On its own penetration the force is k x + b x_dot but for (1/R) x_ddot.
  print("MuJoCo - its own law", r.vs_own_law);
  EXPECT_LT(r.max_inertial_force_n, r.law_inertia_kg * 3e-3);
  EXPECT_LT(r.vs_own_law.max_abs_n, 0.005);
}

// The largest difference sits at the first contact sample: MuJoCo damps fully
// from the first touch, IMPACT ramps its damping in over d_max. With the ramp
// made negligible the difference there goes, the rest stays.
TEST(MujocoValidation, TheLargestDifferenceIsTheImpactRampAtFirstTouch) {
  const MujocoResult& r = baseline();
  std::size_t first = 0;
  while (!r.force.samples[first].contact) ++first;
  const Sample& s = r.force.samples[first];
  const double b = r.force.config.force.damping_n_s_per_m;
  const double ramp =
      adams_step(s.depth_exact_m, 0.0, 0.0, r.force.config.impact.full_damping_depth_m, 1.0);
  const double predicted = b * s.depth_rate_mps * (1.0 - ramp);
  const double error = r.samples[first].normal_force_n - s.reference_normal_n;
  std::printf("first contact at %.2f s: error %.4f N, b x_dot (1 - STEP) = %.4f N\n", s.time_s,
              error, predicted);
  EXPECT_NEAR(r.vs_reference.max_abs_time_s, s.time_s, 1e-9);
  EXPECT_NEAR(error, predicted, 0.01);

  ExperimentConfig sharp = paper_config();
  sharp.impact.full_damping_depth_m = 1e-8;  // the ramp well inside the first sample's depth
  const MujocoResult no_ramp = run_mujoco_validation(sharp, MujocoConfig{});
  print("MuJoCo - IMPACT with d_max = 1e-5 mm", no_ramp.vs_reference);
  EXPECT_LT(no_ramp.vs_reference.max_abs_n, 0.01);
  EXPECT_LT(no_ramp.vs_reference.mean_abs_n, 0.003);
}

TEST(MujocoValidation, TheTimeStepHardlyMatters) {
  for (double step : {0.0005, 0.002}) {
    MujocoConfig c;
    c.timestep_s = step;
    const MujocoResult r = run_mujoco_validation(paper_config(), c);
    std::printf("step %.4f s: ", step);
    print("MuJoCo - IMPACT after the first sample", r.vs_reference_after);
    EXPECT_TRUE(mujoco_bar_met(r));
    EXPECT_LT(r.vs_reference_after.max_abs_n, 0.01);
  }
}

// The comparison sees a law 10 % off: the bar is not met.
TEST(MujocoValidation, AWrongStiffnessMissesTheBar) {
  MujocoConfig c;
  c.stiffness_n_per_m = 11000.0;
  const MujocoResult r = run_mujoco_validation(paper_config(), c);
  print("MuJoCo (k = 11 000 N/m) - IMPACT", r.vs_reference);
  EXPECT_FALSE(mujoco_bar_met(r));
  EXPECT_GT(r.vs_reference.max_abs_n, 1.0);  // 10 % of k x at 1.5 mm
}

TEST(MujocoValidation, BadInputIsRefusedNamingIt) {
  const ExperimentConfig config = paper_config();
  const auto message = [&](const MujocoConfig& c) {
    try {
      run_mujoco_validation(config, c);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  MujocoConfig odd;
  odd.timestep_s = 0.003;  // does not divide the 0.01 s sampling step
  EXPECT_NE(message(odd).find("whole number of MuJoCo steps"), std::string::npos);
  MujocoConfig negative;
  negative.contact_inertia_kg = -1.0;
  EXPECT_NE(message(negative).find("contact_inertia_kg"), std::string::npos);

  const model::Model hand = model::Model::from_urdf_file(config.hand_urdf);
  const model::Model sphere = model::Model::from_urdf_file(config.object_urdf);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
  const Eigen::Isometry3d far = Eigen::Isometry3d(Eigen::Translation3d(1.0, 0.0, 0.0));
  try {
    robot::PressSim(hand, "no_such_link", sphere, far, q);
    ADD_FAILURE() << "an unknown tip link was accepted";
  } catch (const robot::RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_link"), std::string::npos) << e.what();
  }
  try {
    robot::PressSim(hand, "middle_tip", hand, far, q);
    ADD_FAILURE() << "a many-link object was accepted";
  } catch (const robot::RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("one-link"), std::string::npos) << e.what();
  }
  try {
    robot::PressSim(hand, "middle_tip", sphere, far, Eigen::VectorXd::Zero(2));
    ADD_FAILURE() << "a wrong-size start posture was accepted";
  } catch (const robot::RobotError& e) {
    EXPECT_NE(std::string(e.what()).find("q_start"), std::string::npos) << e.what();
  }
  robot::PressSim sim(hand, "middle_tip", sphere, far, q);
  EXPECT_FALSE(sim.contact().active);
  const Eigen::VectorXd nan = Eigen::VectorXd::Constant(q.size(), std::nan(""));
  EXPECT_THROW(sim.set_joint_reference(nan, q, q), robot::RobotError);
}

}  // namespace
}  // namespace vdr::validation
