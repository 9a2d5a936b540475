// The paper's section 7.1 force validation, in-process: the bars on the mean
// force error, and checks of the pieces the verdict rests on (the reference
// law, the Jacobian, the trajectory, the experiment's geometry).

#include <vdr/model/hand_description.hpp>
#include <vdr/plot/plot.hpp>
#include <vdr/validation/force_validation.hpp>
#include <vdr/validation/report.hpp>

#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/model/model.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>

namespace vdr::validation {
namespace {

constexpr double kPi = 3.14159265358979323846;

ExperimentConfig paper_config() { return default_config(VDR_MODELS_DIR); }

// ADAMS's own statement of IMPACT, on a marker distance q with free length q1
// and q_dot = dq/dt (negative while approaching).
double adams_impact(double q, double q_dot, double q1, double k, double e, double c_max, double d) {
  if (q >= q1) return 0.0;
  return std::max(0.0, k * std::pow(q1 - q, e) - adams_step(q, q1 - d, c_max, q1, 0.0) * q_dot);
}

TEST(AdamsStep, CubicBetweenTheEnds) {
  EXPECT_EQ(adams_step(-1.0, 0.0, 2.0, 1.0, 5.0), 2.0);
  EXPECT_EQ(adams_step(0.0, 0.0, 2.0, 1.0, 5.0), 2.0);
  EXPECT_EQ(adams_step(1.0, 0.0, 2.0, 1.0, 5.0), 5.0);
  EXPECT_EQ(adams_step(3.0, 0.0, 2.0, 1.0, 5.0), 5.0);
  EXPECT_NEAR(adams_step(0.5, 0.0, 2.0, 1.0, 5.0), 3.5, 1e-15);
  // u = 0.25: u^2 (3 - 2u) = 0.15625.
  EXPECT_NEAR(adams_step(0.25, 0.0, 0.0, 1.0, 1.0), 0.15625, 1e-15);
  // Zero slope at both ends.
  const double h = 1e-6;
  EXPECT_LT(adams_step(h, 0.0, 0.0, 1.0, 1.0) / h, 1e-5);
  EXPECT_LT((1.0 - adams_step(1.0 - h, 0.0, 0.0, 1.0, 1.0)) / h, 1e-5);
  EXPECT_THROW(adams_step(0.5, 1.0, 0.0, 1.0, 1.0), std::invalid_argument);
}

TEST(ImpactLaw, ZeroWithoutPenetration) {
  const ImpactLaw law;
  EXPECT_EQ(impact_force_n(law, 0.0, 0.01), 0.0);
  EXPECT_EQ(impact_force_n(law, -1e-3, 0.01), 0.0);
}

TEST(ImpactLaw, SpringPlusSteppedDamping) {
  const ImpactLaw law;  // k 1e4, c_max 1e3, d_max 1e-5
  // Beyond d_max: k x + c_max x_dot.
  EXPECT_NEAR(impact_force_n(law, 1e-3, 2e-3), 10.0 + 2.0, 1e-12);
  // At d_max / 2 the damping is half of c_max.
  EXPECT_NEAR(impact_force_n(law, 5e-6, 2e-3), 0.05 + 1.0, 1e-12);
  // Withdrawing fast: the force would pull, and is clamped at 0.
  EXPECT_EQ(impact_force_n(law, 1e-4, -5e-3), 0.0);
}

TEST(ImpactLaw, EqualsTheAdamsStatementOnTheDistance) {
  // delta = q1 - q, delta_dot = -q_dot; random values, fixed seed.
  std::mt19937 rng(7101);
  std::uniform_real_distribution<double> depth(-2e-4, 2e-3);
  std::uniform_real_distribution<double> rate(-2e-2, 2e-2);
  ImpactLaw law;
  law.full_damping_depth_m = 1e-4;
  const double q1 = 0.016;
  for (int i = 0; i < 1000; ++i) {
    const double delta = depth(rng);
    const double delta_dot = rate(rng);
    const double expected =
        adams_impact(q1 - delta, -delta_dot, q1, law.stiffness_n_per_m, law.exponent,
                     law.max_damping_n_s_per_m, law.full_damping_depth_m);
    EXPECT_NEAR(impact_force_n(law, delta, delta_dot), expected, 1e-9) << delta << " " << delta_dot;
  }
}

TEST(ReferenceTotalForce, DividesByCosineInsideTheConeAndSaturatesBeyond) {
  EXPECT_NEAR(reference_total_force_n(10.0, 0.0, 0.55), 10.0, 1e-15);
  EXPECT_NEAR(reference_total_force_n(10.0, 0.3, 0.55), 10.0 / std::cos(0.3), 1e-12);
  // tan(0.6) = 0.684 > 0.55: the friction saturates at mu f.
  EXPECT_NEAR(reference_total_force_n(10.0, 0.6, 0.55), 10.0 * std::sqrt(1.0 + 0.55 * 0.55), 1e-12);
}

TEST(OriginJacobian, MatchesCentralDifferencesOfTheKinematics) {
  const model::Model hand = model::Model::from_urdf_file(VDR_MODELS_DIR "/vdr_hand.urdf");
  kinematics::Workspace ws(hand);
  std::mt19937 rng(20240611);
  const Eigen::VectorXd lower = hand.lower_limits();
  const Eigen::VectorXd upper = hand.upper_limits();
  const Eigen::Isometry3d T_world_palm =
      Eigen::Translation3d(0.1, -0.2, 0.3) *
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-7;
  double worst = 0.0;
  Eigen::Matrix3Xd J;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(hand.num_positions());
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = lower[i] + unit(rng) * (upper[i] - lower[i]);
    for (const char* tip : {"thumb_tip", "index_tip", "middle_tip", "ring_tip", "little_tip"}) {
      const int link = hand.link_index(tip);
      kinematics::forward_kinematics(hand, T_world_palm, q, ws);
      origin_jacobian(hand, ws, link, J);
      ASSERT_EQ(J.cols(), hand.num_positions());
      for (Eigen::Index j = 0; j < q.size(); ++j) {
        Eigen::VectorXd qp = q;
        Eigen::VectorXd qm = q;
        qp[j] += h;
        qm[j] -= h;
        kinematics::forward_kinematics(hand, T_world_palm, qp, ws);
        const Eigen::Vector3d pp = ws.T_world_link[static_cast<std::size_t>(link)].translation();
        kinematics::forward_kinematics(hand, T_world_palm, qm, ws);
        const Eigen::Vector3d pm = ws.T_world_link[static_cast<std::size_t>(link)].translation();
        worst = std::max(worst, (J.col(j) - (pp - pm) / (2.0 * h)).norm());
      }
    }
  }
  // Central differences at h = 1e-7 rad: truncation ~1e-15, rounding ~1e-9.
  EXPECT_LT(worst, 1e-8);
  std::cout << "largest |J column - central difference|: " << worst << " m/rad\n";
}

TEST(OriginJacobian, RefusesBadArguments) {
  const model::Model hand = model::Model::from_urdf_file(VDR_MODELS_DIR "/vdr_hand.urdf");
  const model::Model sphere = model::Model::from_urdf_file(VDR_MODELS_DIR "/sphere_r10mm.urdf");
  kinematics::Workspace ws(hand);
  kinematics::Workspace sphere_ws(sphere);
  Eigen::Matrix3Xd J;
  EXPECT_THROW(origin_jacobian(hand, ws, -1, J), std::invalid_argument);
  EXPECT_THROW(origin_jacobian(hand, ws, static_cast<int>(hand.links().size()), J),
               std::invalid_argument);
  EXPECT_THROW(origin_jacobian(hand, sphere_ws, 1, J), std::invalid_argument);
}

TEST(FlexTrajectory, SmoothFlexAndReturn) {
  Eigen::VectorXd rest(2);
  Eigen::VectorXd peak(2);
  rest << 0.1, 1.0;
  peak << 0.3, 0.9;
  const FlexTrajectory dut(rest, peak, 4.0);
  EXPECT_TRUE(dut.position(0.0).isApprox(rest, 1e-15));
  EXPECT_TRUE(dut.position(4.0).isApprox(rest, 1e-12));
  EXPECT_TRUE(dut.position(2.0).isApprox(peak, 1e-15));
  EXPECT_LT(dut.velocity(0.0).norm(), 1e-15);
  EXPECT_LT(dut.velocity(2.0).norm(), 1e-15);
  const double h = 1e-6;
  for (const double t : {0.3, 1.1, 2.7, 3.9}) {
    const Eigen::VectorXd fd = (dut.position(t + h) - dut.position(t - h)) / (2.0 * h);
    EXPECT_LT((dut.velocity(t) - fd).norm(), 1e-9) << t;
  }
  EXPECT_THROW(FlexTrajectory(rest, Eigen::VectorXd::Zero(3), 4.0), ValidationError);
  EXPECT_THROW(FlexTrajectory(rest, peak, 0.0), ValidationError);
  Eigen::VectorXd bad = peak;
  bad[1] = std::nan("");
  EXPECT_THROW(FlexTrajectory(rest, bad, 4.0), ValidationError);
}

std::string error_of(const ExperimentConfig& config) {
  try {
    run_force_validation(config);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(ExperimentConfig, RefusesBadSetupsNamingTheCause) {
  ExperimentConfig c = paper_config();
  c.duration_s = -1.0;
  EXPECT_NE(error_of(c).find("duration_s"), std::string::npos) << error_of(c);
  c = paper_config();
  c.duration_s = 6.005;
  EXPECT_NE(error_of(c).find("whole number of steps"), std::string::npos) << error_of(c);
  c = paper_config();
  c.finger = "sixth";
  EXPECT_NE(error_of(c).find("no fingertip of finger 'sixth' (fingers: 'thumb', 'index', "
                             "'middle', 'ring', 'little')"),
            std::string::npos)
      << error_of(c);
  EXPECT_NE(error_of(c).find("vdr_hand.hand.yaml"), std::string::npos) << error_of(c);
  c = paper_config();
  c.impact.stiffness_n_per_m = 2e4;
  EXPECT_NE(error_of(c).find("impact.stiffness_n_per_m"), std::string::npos) << error_of(c);
  c = paper_config();
  c.force.fingertip_radius_m = 0.008;
  EXPECT_NE(error_of(c).find("R_f"), std::string::npos) << error_of(c);
  c = paper_config();
  c.mcp_peak_rad = 3.0;
  EXPECT_NE(error_of(c).find("joint limits"), std::string::npos) << error_of(c);
  c = paper_config();
  c.mcp_peak_rad = c.mcp_rest_rad;
  c.pip_peak_rad = c.pip_rest_rad;
  EXPECT_NE(error_of(c).find("do not move"), std::string::npos) << error_of(c);
  c = paper_config();
  c.peak_penetration_m = 0.02;
  EXPECT_NE(error_of(c).find("peak_penetration_m"), std::string::npos) << error_of(c);
  c = paper_config();
  c.object_urdf = VDR_MODELS_DIR "/table.urdf";
  EXPECT_NE(error_of(c).find("no collision sphere"), std::string::npos) << error_of(c);
}

// The experiment runs once for the tests below.
class ForceValidation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = std::make_unique<ExperimentResult>(run_force_validation(paper_config()));
  }
  static void TearDownTestSuite() { result_.reset(); }
  static const ExperimentResult& result() { return *result_; }
  static const VariantSummary& summary(force::DeformationMode mode, bool inertial) {
    for (const VariantSummary& s : result_->summaries) {
      if (s.variant.mode == mode && s.variant.inertial == inertial) return s;
    }
    throw std::logic_error("no such variant");
  }

 private:
  static std::unique_ptr<ExperimentResult> result_;
};
std::unique_ptr<ExperimentResult> ForceValidation::result_;

TEST_F(ForceValidation, PeakPenetrationBetweenOneAndTwoMillimetres) {
  EXPECT_GT(result().peak_depth_m, 1e-3);
  EXPECT_LT(result().peak_depth_m, 2e-3);
  // The sphere is placed for 1.5 mm at T / 2, a sample instant.
  EXPECT_NEAR(result().peak_depth_m, result().config.peak_penetration_m, 1e-12);
  EXPECT_NEAR(result().peak_depth_time_s, result().config.duration_s / 2.0, 1e-12);
}

TEST_F(ForceValidation, OneContactIntervalWithManySamples) {
  const auto& samples = result().samples;
  ASSERT_EQ(samples.size(), 601u);
  int transitions = 0;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    transitions += samples[i].contact != samples[i - 1].contact ? 1 : 0;
  }
  EXPECT_EQ(transitions, 2);  // touch, release
  EXPECT_FALSE(samples.front().contact);
  EXPECT_FALSE(samples.back().contact);
  EXPECT_GT(result().contact_samples, 100u);
  // Every variant saw the approach and applied the entry rule.
  EXPECT_EQ(result().non_entry_starts, 0u);
}

TEST_F(ForceValidation, JacobianRateMatchesFiniteDifferencesOfThePenetration) {
  // Rates are of order 1 mm/s; central differences at 1e-6 s are good to
  // about 1e-10 m/s here.
  EXPECT_GT(result().max_approach_speed_mps, 1e-4);
  EXPECT_LT(result().max_rate_check_error_mps, 1e-8);
  EXPECT_LT(result().max_jacobian_check_error_mps, 1e-8);
  for (const Sample& s : result().samples) {
    ASSERT_NEAR(s.depth_rate_mps, s.depth_rate_fd_mps, 1e-8) << "t = " << s.time_s;
  }
}

// Distance from a point to a solid primitive (0 inside), in the shape frame.
double distance_to_shape(const model::Geometry& g, const Eigen::Vector3d& p) {
  switch (g.kind) {
    case model::Geometry::Kind::kSphere:
      return std::max(0.0, p.norm() - g.radius_m);
    case model::Geometry::Kind::kCylinder: {
      const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - g.radius_m);
      const double axial = std::max(0.0, std::abs(p.z()) - 0.5 * g.length_m);
      return std::hypot(radial, axial);
    }
    case model::Geometry::Kind::kBox:
      return (p.cwiseAbs() - 0.5 * g.box_size_m).cwiseMax(0.0).norm();
    case model::Geometry::Kind::kMesh:
      break;
  }
  throw std::logic_error("distance_to_shape: meshes are not used by the hand model");
}

TEST_F(ForceValidation, OnlyTheFingertipEverTouchesTheSphere) {
  // Every other collision primitive of the hand stays clear of the sphere over
  // the whole motion, so the fingertip contact is the only force, as in the
  // paper's Fig. 5 and 6.
  const ExperimentConfig& c = result().config;
  const model::Model hand = model::Model::from_urdf_file(c.hand_urdf);
  kinematics::Workspace ws(hand);
  const Eigen::Vector3d centre = result().T_world_object.translation();
  const int mcp_q = hand.joint(c.finger + "_mcp").q_index;
  const int pip_q = hand.joint(c.finger + "_pip").q_index;
  const std::string tip = model::find_hand_description(hand).fingertip_of_finger(c.finger)->link;
  double closest_m = std::numeric_limits<double>::infinity();
  std::string closest_link;
  for (const Sample& s : result().samples) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
    q[mcp_q] = s.mcp_rad;
    q[pip_q] = s.pip_rad;
    kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), q, ws);
    for (const model::Link& link : hand.links()) {
      const Eigen::Isometry3d& T_world_link = ws.T_world_link[static_cast<std::size_t>(link.index)];
      for (const model::Shape& shape : link.collisions) {
        const Eigen::Vector3d p_shape = (T_world_link * shape.T_link_shape).inverse() * centre;
        const double gap_m = distance_to_shape(shape.geometry, p_shape) - result().object_radius_m;
        if (link.name == tip) {
          EXPECT_NEAR(-gap_m, s.depth_exact_m, 1e-12) << "t = " << s.time_s;
        } else if (gap_m < closest_m) {
          closest_m = gap_m;
          closest_link = link.name;
        }
      }
    }
  }
  EXPECT_GT(closest_m, 0.0) << closest_link;
  std::cout << "closest other link: " << closest_link << ", " << closest_m * 1e3 << " mm\n";
}

TEST_F(ForceValidation, ReferenceIsZeroOutsideContactAndPushesInside) {
  EXPECT_EQ(result().max_reference_outside_contact_n, 0.0);
  for (const Sample& s : result().samples) {
    if (!s.contact) {
      ASSERT_EQ(s.reference_normal_n, 0.0) << "t = " << s.time_s;
      ASSERT_EQ(s.reference_total_n, 0.0) << "t = " << s.time_s;
      for (const VirtualForce& f : s.virtual_force) ASSERT_EQ(f.normal_force_n, 0.0);
    }
  }
  // k x_max = 15 N plus nothing from damping at the turn.
  EXPECT_NEAR(result().peak_reference_normal_n, 15.0, 0.5);
}

TEST_F(ForceValidation, ApproachStaysInsideTheFrictionCone) {
  // Inside the cone the two definitions of the total force agree, so Fig. 8
  // compares like with like.
  EXPECT_GT(result().max_theta_exact_rad, 0.05);
  EXPECT_LT(std::tan(result().max_theta_exact_rad), result().config.force.mu);
}

TEST_F(ForceValidation, PaperModeMeanErrorBelowThePapersBar) {
  for (const bool inertial : {true, false}) {
    const VariantSummary& s = summary(force::DeformationMode::kPaper, inertial);
    EXPECT_EQ(s.normal.samples, result().contact_samples);
    EXPECT_LT(s.normal.mean_abs_n, kPaperModeMeanBarN) << "inertial " << inertial;
    EXPECT_LT(s.total.mean_abs_n, kPaperModeMeanBarN) << "inertial " << inertial;
  }
}

TEST_F(ForceValidation, ExactModeMeanErrorWithinItsBar) {
  for (const bool inertial : {true, false}) {
    const VariantSummary& s = summary(force::DeformationMode::kExact, inertial);
    EXPECT_EQ(s.normal.samples, result().contact_samples);
    EXPECT_LE(s.normal.mean_abs_n, kExactModeMeanBarN) << "inertial " << inertial;
    EXPECT_LE(s.total.mean_abs_n, kExactModeMeanBarN) << "inertial " << inertial;
    // The exact mode's deformation is the exact geometry itself.
    EXPECT_EQ(s.max_depth_error_m, 0.0);
  }
}

TEST_F(ForceValidation, EveryBarMetAndABarCanFail) {
  for (const Bar& bar : evaluate_bars(result()))
    EXPECT_TRUE(bar.passed) << bar.what << " " << bar.value_n;
  ExperimentResult worse = result();
  worse.summaries[0].normal.mean_abs_n = 0.25;
  worse.summaries[2].total.mean_abs_n = 0.021;
  int failed = 0;
  for (const Bar& bar : evaluate_bars(worse)) failed += bar.passed ? 0 : 1;
  EXPECT_EQ(failed, 2);
}

TEST_F(ForceValidation, PaperModeIsSensitiveToItsAxisTheExactModeIsNot) {
  ExperimentConfig tilted = paper_config();
  tilted.paper_axis_tilt_rad = 10.0 * kPi / 180.0;
  const ExperimentResult dut = run_force_validation(tilted);
  // Eq. (2) measures along the tilted axis: T_x = d cos(10 deg) on the
  // approach, 1 - cos(10 deg) = 1.5 % of 14.5 mm too little distance.
  const VariantSummary& paper = dut.summaries[0];
  const VariantSummary& exact = dut.summaries[2];
  ASSERT_EQ(paper.variant.mode, force::DeformationMode::kPaper);
  ASSERT_EQ(exact.variant.mode, force::DeformationMode::kExact);
  EXPECT_GT(paper.max_depth_error_m, 1e-4);
  EXPECT_GT(paper.normal.mean_abs_n,
            10.0 * summary(force::DeformationMode::kPaper, true).normal.mean_abs_n);
  EXPECT_NEAR(exact.normal.mean_abs_n,
              summary(force::DeformationMode::kExact, true).normal.mean_abs_n, 1e-9);
}

TEST_F(ForceValidation, ErrorIsTheTimeDiscretisationOfEquationFive) {
  // The backward difference lags the exact rate by half a step, b x_ddot t / 2
  // in force, and the entry sample under-reads b x_dot: both scale with t and
  // with the speed of the press, which a geometric error would not.
  const double baseline_n = summary(force::DeformationMode::kExact, true).normal.mean_abs_n;
  ExperimentConfig fine = paper_config();
  fine.step_s = 0.005;
  const double fine_n = run_force_validation(fine).summaries[2].normal.mean_abs_n;
  EXPECT_GT(fine_n, 0.35 * baseline_n);
  EXPECT_LT(fine_n, 0.65 * baseline_n);
  ExperimentConfig fast = paper_config();
  fast.duration_s = 3.0;
  const double fast_n = run_force_validation(fast).summaries[2].normal.mean_abs_n;
  EXPECT_GT(fast_n, 3.0 * baseline_n);
}

TEST_F(ForceValidation, ReportsHoldEverySample) {
  const std::string csv = samples_csv(result());
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("time_s,mcp_rad,pip_rad,dip_rad,contact,x_exact_m", 0), 0u);
  std::size_t rows = 0;
  for (std::string line; std::getline(lines, line);) ++rows;
  EXPECT_EQ(rows, result().samples.size());
  const std::string summary = summary_markdown(result());
  EXPECT_NE(summary.find("| paper | 0.1 |"), std::string::npos);
  EXPECT_NE(summary.find("| exact | 0 |"), std::string::npos);
  EXPECT_EQ(summary.find("FAIL"), std::string::npos);
  for (const plot::Figure& figure :
       {normal_force_figure(result()), total_force_figure(result()), trajectory_figure(result())}) {
    const std::string svg = plot::render_svg(figure);
    EXPECT_EQ(svg.rfind("<svg", 0), 0u);
    EXPECT_NE(svg.find("<polyline"), std::string::npos);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
  }
}

}  // namespace
}  // namespace vdr::validation
