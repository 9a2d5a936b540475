// wrench.reuse_hull: the grasp controller reusing the wrench-space hull gives
// the outputs of the controller that builds it every cycle (the path before
// reuse), field by field, over a synthesized 1 kHz sequence of the section 7.2
// side grasp; and WrenchSpace's reuse keeps the verdict of a rebuilt hull on
// random grasps moved by random amounts.

#include <vdr/grasp/grasp_controller.hpp>
#include <vdr/grasp/parameters.hpp>
#include <vdr/grasp/wrench_space.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "output_compare.hpp"
#include "test_support.hpp"

namespace vdr::grasp {
namespace {

using core::Segment;
constexpr double kPi = 3.14159265358979323846;
constexpr double kStepS = 0.001;         // 1 kHz
constexpr double kStiffnessNPerM = 1e4;  // deploy/config/force.yaml
const SupportState kTable{0.0};
const Eigen::Isometry3d kResting = test::translation(0.0, 0.0, test::kHalfLengthM);

// A fingertip pressing normal_force_n into the side (f = k x): the contact
// point is the middle of the overlap, so it moves as the squeeze changes.
ContactInput pressing(const std::string& link, const Eigen::Isometry3d& T_world_object,
                      double azimuth, double axial, double normal_force_n, double mu) {
  ContactInput c =
      test::side_contact(link, T_world_object, azimuth, axial, normal_force_n, 0.1, mu);
  const Eigen::Vector3d inward = -c.normal_world;
  c.point_world += 0.5 * (normal_force_n / kStiffnessNPerM) * inward;
  return c;
}

struct Counts {
  int cycles{0};
  int rebuilt{0};        // with counted contacts, hull built
  int reused_exact{0};   // identical wrenches
  int reused_nearby{0};  // within the tolerance
  int not_closure_reused{0};
  std::vector<Segment> segments;
};

// Runs both controllers over the sequence; the contacts are placed on the
// object where the reference put it the cycle before.
Counts run_sequence(const Parameters& parameters, bool* all_same) {
  Parameters reference_parameters = parameters;
  reference_parameters.reuse_hull = false;
  GraspController reference(reference_parameters, test::cylinder_model(), kResting);
  GraspController dut(parameters, test::cylinder_model(), kResting);
  Counts counts;
  *all_same = true;
  double t = 50.0;
  int cycle = 0;
  const auto step = [&](int n, const auto& make) {
    for (int k = 0; k < n; ++k, ++cycle, t += kStepS) {
      Eigen::Isometry3d T_world_palm = test::translation(-0.06, 0.0, test::kHalfLengthM);
      std::vector<ContactInput> contacts;
      make(k, reference.object_frame().T_world_object(), T_world_palm, contacts);
      const GraspOutput& a = reference.update(t, contacts, T_world_palm, kTable);
      const GraspOutput& b = dut.update(t, contacts, T_world_palm, kTable);
      if (!test::same_output(a, b, parameters.epsilon_tolerance,
                             "cycle " + std::to_string(cycle))) {
        *all_same = false;
      }
      ++counts.cycles;
      if (b.conditions.plane.contact_count > 0) {
        if (!b.conditions.quality.reused) {
          ++counts.rebuilt;
        } else if (b.conditions.quality.wrench_change == 0.0) {
          ++counts.reused_exact;
        } else {
          ++counts.reused_nearby;
        }
        if (b.conditions.quality.reused && !b.force_closure) ++counts.not_closure_reused;
      }
      if (counts.segments.empty() || counts.segments.back() != b.segment) {
        counts.segments.push_back(b.segment);
      }
    }
  };
  double lift_m = 0.0;
  const auto grasp = [&](double force_n, double mu, bool with_middle, const Eigen::Isometry3d& T,
                         std::vector<ContactInput>& out) {
    out.push_back(pressing("thumb_tip", T, 0.0, 0.0, 2.0 * force_n, mu));
    out.push_back(pressing("index_tip", T, kPi, 0.02, force_n, mu));
    if (with_middle) out.push_back(pressing("middle_tip", T, kPi, -0.02, force_n, mu));
  };
  // Moving in: no contact.
  step(30, [&](int, const Eigen::Isometry3d&, Eigen::Isometry3d&, std::vector<ContactInput>&) {});
  // Closing: the squeeze ramps up to 5 N per finger (the points move inwards).
  step(150,
       [&](int k, const Eigen::Isometry3d& T, Eigen::Isometry3d&, std::vector<ContactInput>& out) {
         grasp(0.1 + 4.9 * k / 149.0, 0.55, true, T, out);
       });
  // Holding still: identical inputs.
  step(100, [&](int, const Eigen::Isometry3d& T, Eigen::Isometry3d&,
                std::vector<ContactInput>& out) { grasp(5.0, 0.55, true, T, out); });
  // Lifting at 63 mm/s while the squeeze varies by +-10 %.
  step(400, [&](int k, const Eigen::Isometry3d& T, Eigen::Isometry3d& palm,
                std::vector<ContactInput>& out) {
    lift_m = 6.3e-5 * k;
    palm.translation().z() += lift_m;
    grasp(5.0 * (1.0 + 0.1 * std::sin(2.0 * kPi * k / 250.0)), 0.55, true, T, out);
  });
  // The middle finger leaves for 20 cycles (two contacts: rank 5) and returns.
  step(20, [&](int, const Eigen::Isometry3d& T, Eigen::Isometry3d& palm,
               std::vector<ContactInput>& out) {
    palm.translation().z() += lift_m;
    grasp(5.0, 0.55, false, T, out);
  });
  step(50, [&](int, const Eigen::Isometry3d& T, Eigen::Isometry3d& palm,
               std::vector<ContactInput>& out) {
    palm.translation().z() += lift_m;
    grasp(5.0, 0.55, true, T, out);
  });
  // The object turns slippery (mu 0.05: no force closure, no capacity): the
  // grasp is released after release_s and the object falls.
  step(250, [&](int k, const Eigen::Isometry3d& T, Eigen::Isometry3d& palm,
                std::vector<ContactInput>& out) {
    palm.translation().z() += lift_m;
    if (k < 200) grasp(5.0 * (1.0 + 0.05 * std::sin(2.0 * kPi * k / 100.0)), 0.05, true, T, out);
  });
  return counts;
}

TEST(GraspHullReuse, ControllerOutputsEqualRebuildingTheHullEveryCycle) {
  const Parameters p;  // the deployed defaults: reuse_hull, epsilon_tolerance 1e-3
  ASSERT_TRUE(p.reuse_hull);
  bool all_same = false;
  const Counts c = run_sequence(p, &all_same);
  EXPECT_TRUE(all_same);
  std::cout << c.cycles << " cycles: hull built " << c.rebuilt
            << ", reused with identical wrenches " << c.reused_exact << ", within the tolerance "
            << c.reused_nearby << "\n";
  // The sequence goes through the whole cycle and exercises every path.
  EXPECT_EQ(c.segments,
            (std::vector<Segment>{Segment::kMove, Segment::kApproach, Segment::kGrasp,
                                  Segment::kTranslate, Segment::kRelease, Segment::kMove}));
  EXPECT_GT(c.reused_exact, 50);
  EXPECT_GT(c.reused_nearby, 300);
  EXPECT_GT(c.not_closure_reused, 10);
  EXPECT_GT(c.rebuilt, 5);
  EXPECT_LT(c.rebuilt, 100);
}

TEST(GraspHullReuse, WhenEpsilonGatesOnlyIdenticalWrenchesReuseTheHull) {
  Parameters p;
  p.gate_force_closure = true;
  p.min_epsilon = 0.02;
  bool all_same = false;
  const Counts c = run_sequence(p, &all_same);
  EXPECT_TRUE(all_same);
  EXPECT_EQ(c.reused_nearby, 0);
  EXPECT_GT(c.reused_exact, 50);
  EXPECT_EQ(std::count(c.segments.begin(), c.segments.end(), Segment::kTranslate), 1);
}

TEST(GraspHullReuse, ZeroToleranceReusesIdenticalWrenchesOnly) {
  Parameters p;
  p.epsilon_tolerance = 0.0;
  bool all_same = false;
  const Counts c = run_sequence(p, &all_same);
  EXPECT_TRUE(all_same);
  EXPECT_EQ(c.reused_nearby, 0);
  EXPECT_GT(c.reused_exact, 50);
}

// Random grasps of 3 or 4 contacts on the cylinder, moved by random amounts:
// whenever the hull is reused, the verdict, rank and note are those of a
// rebuilt hull and the epsilon lies within wrench_change of its epsilon.
TEST(GraspHullReuse, ReusedHullKeepsTheVerdictOfARebuiltOne) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d centre = kResting.translation();
  const double L = std::hypot(test::kRadiusM, test::kHalfLengthM);
  int reused = 0;
  int reused_not_closure = 0;
  int rebuilt_after_move = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 2;
    std::vector<double> azimuth(n), axial(n);
    const double mu = 0.1 + 0.6 * unit(rng);
    for (int j = 0; j < n; ++j) {
      azimuth[j] = 2.0 * kPi * unit(rng);
      axial[j] = (unit(rng) - 0.5) * 0.1;
    }
    WrenchSpace dut(8, HullReuse{true, 0.01});
    for (int step = 0; step < 12; ++step) {
      const double move = step == 0 ? 0.0 : 2e-4 * std::pow(3.0, step % 6);  // rad; m / 20
      std::vector<FrictionContact> contacts;
      for (int j = 0; j < n; ++j) {
        const double a = azimuth[j] + move * (unit(rng) - 0.5);
        const double z = axial[j] + 0.05 * move * (unit(rng) - 0.5);
        const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
        contacts.push_back(
            {centre + test::kRadiusM * radial + Eigen::Vector3d(0, 0, z), radial, mu});
      }
      const GraspQuality q = dut.evaluate(contacts, centre, Eigen::Vector3d::UnitZ(), L);
      const GraspQuality ref = hull_quality(dut.wrenches());
      ASSERT_EQ(q.force_closure, ref.force_closure) << "trial " << trial << " step " << step;
      EXPECT_EQ(q.wrench_rank, ref.wrench_rank);
      EXPECT_EQ(q.note, ref.note);
      if (q.reused) {
        ++reused;
        if (!q.force_closure) ++reused_not_closure;
        EXPECT_LE(q.wrench_change, 0.01);
        EXPECT_LE(std::abs(q.epsilon - ref.epsilon), q.wrench_change + test::kQhullRoundOff);
      } else {
        if (step > 0) ++rebuilt_after_move;
        EXPECT_EQ(q.epsilon, ref.epsilon);
        EXPECT_EQ(q.facet_count, ref.facet_count);
      }
    }
  }
  EXPECT_GT(reused, 100);
  EXPECT_GT(reused_not_closure, 10);
  EXPECT_GT(rebuilt_after_move, 100);
}

// Random grasps whose friction falls step by step from 0.6 to 0 (each step
// moves the wrenches by about 0.0025, a quarter of the tolerance used): three
// of these ten (fixed seed) lose force closure on the way, and the step that
// crosses the boundary must not carry the old verdict. (Reusing the hull
// whenever the change is within the tolerance, without the proof, fails here.)
TEST(GraspHullReuse, ReusedHullNeverCarriesAVerdictAcrossTheBoundary) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d centre = kResting.translation();
  const double L = std::hypot(test::kRadiusM, test::kHalfLengthM);
  int flips = 0;
  int reused = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 3 + trial % 2;
    std::vector<FrictionContact> contacts;
    for (int j = 0; j < n; ++j) {
      const double a = 2.0 * kPi * unit(rng);
      const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
      contacts.push_back(
          {centre + test::kRadiusM * radial + Eigen::Vector3d(0.0, 0.0, (unit(rng) - 0.5) * 0.1),
           radial, 0.0});
    }
    WrenchSpace dut(8, HullReuse{true, 0.01});
    bool previous = false;
    int steps_without_closure = 0;
    for (int step = 0; step <= 300; ++step) {
      for (FrictionContact& c : contacts) c.mu = 0.6 * (1.0 - step / 300.0);
      const GraspQuality q = dut.evaluate(contacts, centre, Eigen::Vector3d::UnitZ(), L);
      const GraspQuality ref = hull_quality(dut.wrenches());
      ASSERT_EQ(q.force_closure, ref.force_closure) << "trial " << trial << " step " << step;
      EXPECT_EQ(q.wrench_rank, ref.wrench_rank) << "trial " << trial << " step " << step;
      EXPECT_EQ(q.note, ref.note) << "trial " << trial << " step " << step;
      if (q.reused) {
        ++reused;
        EXPECT_LE(std::abs(q.epsilon - ref.epsilon), q.wrench_change + test::kQhullRoundOff);
      }
      if (step > 0 && ref.force_closure != previous) ++flips;
      previous = ref.force_closure;
      // Below the boundary the hulls only get flatter (and slower to build).
      if (step > 0 && !ref.force_closure && ++steps_without_closure > 10) break;
    }
  }
  EXPECT_GE(flips, 3);
  EXPECT_GT(reused, 300);
}

TEST(GraspHullReuse, ReadsItsKeys) {
  const Parameters p =
      parse_parameters("wrench: {reuse_hull: false, epsilon_tolerance: 0.002}\n", "grasp.yaml");
  EXPECT_FALSE(p.reuse_hull);
  EXPECT_EQ(p.epsilon_tolerance, 0.002);
  const Parameters deployed = load_parameters(VDR_SOURCE_DIR "/deploy/config/grasp.yaml");
  EXPECT_EQ(deployed.reuse_hull, Parameters{}.reuse_hull);
  EXPECT_EQ(deployed.epsilon_tolerance, Parameters{}.epsilon_tolerance);
  try {
    parse_parameters("wrench: {epsilon_tolerance: -1}\n", "grasp.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(
        std::string{e.what()}.find("grasp.yaml:1:29: wrench.epsilon_tolerance: -1 outside [0, 1]"),
        std::string::npos)
        << e.what();
  }
}

TEST(GraspHullReuse, RefusesANegativeTolerance) {
  EXPECT_THROW(WrenchSpace(8, HullReuse{true, -1e-3}), std::invalid_argument);
  Parameters p;
  p.epsilon_tolerance = -1e-3;
  try {
    ConditionEvaluator dut(p, test::cylinder_model());
    ADD_FAILURE() << "no error";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string{e.what()}.find("wrench.epsilon_tolerance"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vdr::grasp
