// Time per grasp cycle, GraspController::update(), at 1 kHz over a recorded
// sequence of 1000 cycles of the section 7.2 side grasp of the unit tests
// (tests/unit/grasp/test_support.hpp: the 25 mm, 0.2 kg cylinder standing on
// the table, the thumb at mid height opposite index and middle 2 cm above and
// below; with four contacts a ring finger joins, the fingers 3 cm apart):
//   cycles 0-299   the hand still, squeezing: depths (f = k x, k = 10 000 N/m,
//                  thumb 10 N, fingers 5 N) +-10 % with a 250-cycle period, so
//                  the contact points (the middle of each overlap) move;
//                  stable after 0.1 s, the cylinder attached;
//   cycles 300-999 the same squeeze while the palm lifts and carries the
//                  cylinder at 63 mm/s (the scenario's fastest carry).
// The contacts of each cycle are placed on the object where the controller
// put it the cycle before (as the pipeline does); the sequence is recorded
// once and replayed (reset() at its end, one cycle in 1000).
//   /contacts:0 - the palm passing by with no contact (move, approach);
//   /reuse:0    - wrench.reuse_hull false: the hull is built every cycle with
//                 contacts (the path before hull reuse, the same code);
//   /reuse:1    - the deployed parameters (reuse_hull true, epsilon_tolerance
//                 1e-3).
// Counters (one pass outside the timing): hull_builds, the fraction of cycles
// that built a hull; attached, the fraction attached; eps_err_max, the largest
// |epsilon(reuse) - epsilon(rebuilt)| over the pass; eps_bound_max, the
// largest GraspQuality::wrench_change reported (the proven bound of that
// error).
// BM_Hull: hull_quality() alone (rank checks and Qhull) on the grasp's
// primitive wrenches, the fingers still.

#include <vdr/grasp/grasp_controller.hpp>
#include <vdr/grasp/wrench_space.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace vdr;
using namespace vdr::grasp;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiusM = 0.025;
constexpr double kHalfLengthM = 0.06;
constexpr double kStiffness = 10000.0;  // N/m, deploy/config/force.yaml
constexpr double kStepS = 0.001;
constexpr int kCycles = 1000;
constexpr int kStill = 300;

ObjectModel cylinder() {
  ObjectModel m;
  m.name = "cylinder";
  m.mass_kg = 0.2;
  m.shape = ObjectShape::kCylinder;
  m.radius_m = kRadiusM;
  m.half_length_m = kHalfLengthM;
  return m;
}

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// A fingertip pressing `normal_force_n` into the side (f = k x): the contact
// point is the middle of the overlap, x / 2 inside the surface.
ContactInput side_contact(const std::string& link, const Eigen::Isometry3d& T_world_object,
                          double azimuth, double axial, double normal_force_n) {
  constexpr double kTheta = 0.1;
  const Eigen::Vector3d radial(std::cos(azimuth), std::sin(azimuth), 0.0);
  const double depth = normal_force_n / kStiffness;
  ContactInput c;
  c.link = link;
  c.object = "cylinder";
  c.point_world =
      T_world_object * ((kRadiusM - 0.5 * depth) * radial + Eigen::Vector3d(0.0, 0.0, axial));
  c.normal_world = T_world_object.linear() * radial;
  c.normal_force_n = normal_force_n;
  c.theta_rad = kTheta;
  c.total_force_n = normal_force_n / std::cos(kTheta);
  c.mu = 0.55;
  c.cone_satisfied = std::tan(kTheta) <= 0.55;
  return c;
}

struct Cycle {
  double time_s{0.0};
  std::vector<ContactInput> contacts;
  Eigen::Isometry3d T_world_palm{Eigen::Isometry3d::Identity()};
};

const Eigen::Isometry3d kResting = translation(0.0, 0.0, kHalfLengthM);
const SupportState kTable{0.0};

Parameters parameters(bool reuse) {
  Parameters p;
  p.reuse_hull = reuse;
  return p;
}

// Records the sequence with the contacts placed on the object where the
// reference controller (hull rebuilt every cycle) put it.
std::vector<Cycle> record(int contacts) {
  GraspController reference(parameters(false), cylinder(), kResting);
  std::vector<Cycle> out;
  for (int i = 0; i < kCycles; ++i) {
    Cycle c;
    c.time_s = 100.0 + kStepS * i;
    const double carried_m = i < kStill ? 0.0 : 6.3e-5 * (i - kStill);
    // The palm beside the cylinder; passing by at 3 cm when there is no contact.
    const double side_m = contacts == 0 ? 0.03 : 0.0;
    c.T_world_palm = translation(-0.06 + carried_m, side_m, kHalfLengthM + 0.5 * carried_m);
    const Eigen::Isometry3d& T = reference.object_frame().T_world_object();
    const double s = 1.0 + 0.1 * std::sin(2.0 * kPi * i / 250.0);
    if (contacts == 3) {
      c.contacts = {side_contact("thumb_tip", T, 0.0, 0.0, 10.0 * s),
                    side_contact("index_tip", T, kPi, 0.02, 5.0 * s),
                    side_contact("middle_tip", T, kPi, -0.02, 5.0 * s)};
    } else if (contacts == 4) {
      c.contacts = {side_contact("thumb_tip", T, 0.0, 0.0, 10.0 * s),
                    side_contact("index_tip", T, kPi, 0.03, 4.0 * s),
                    side_contact("middle_tip", T, kPi, 0.0, 4.0 * s),
                    side_contact("ring_tip", T, kPi, -0.03, 4.0 * s)};
    }
    reference.update(c.time_s, c.contacts, c.T_world_palm, kTable);
    out.push_back(std::move(c));
  }
  return out;
}

void BM_GraspCycle(benchmark::State& state) {
  const int contacts = static_cast<int>(state.range(0));
  const bool reuse = state.range(1) == 1;
  const std::vector<Cycle> cycles = record(contacts);

  // The counters, from one pass of each path outside the timing.
  {
    GraspController rebuilt(parameters(false), cylinder(), kResting);
    GraspController dut(parameters(reuse), cylinder(), kResting);
    int builds = 0;
    int attached = 0;
    double err = 0.0;
    double bound = 0.0;
    for (const Cycle& c : cycles) {
      const GraspOutput& a = rebuilt.update(c.time_s, c.contacts, c.T_world_palm, kTable);
      const GraspOutput& b = dut.update(c.time_s, c.contacts, c.T_world_palm, kTable);
      if (!c.contacts.empty() && !b.conditions.quality.reused) ++builds;
      if (b.attached) ++attached;
      err = std::max(err, std::abs(a.epsilon - b.epsilon));
      bound = std::max(bound, b.conditions.quality.wrench_change);
    }
    state.counters["hull_builds"] = static_cast<double>(builds) / kCycles;
    state.counters["attached"] = static_cast<double>(attached) / kCycles;
    state.counters["eps_err_max"] = err;
    state.counters["eps_bound_max"] = bound;
  }

  GraspController dut(parameters(reuse), cylinder(), kResting);
  std::size_t i = 0;
  for (auto _ : state) {
    const Cycle& c = cycles[i];
    const GraspOutput& out = dut.update(c.time_s, c.contacts, c.T_world_palm, kTable);
    benchmark::DoNotOptimize(&out);
    if (++i == cycles.size()) {
      i = 0;
      dut.reset(kResting);
    }
  }
  state.SetLabel(contacts == 0 ? "no contact" : reuse ? "hull reused" : "hull every cycle");
}

void BM_Hull(benchmark::State& state) {
  const int contacts = static_cast<int>(state.range(0));
  const std::vector<Cycle> cycles = record(contacts);
  std::vector<FrictionContact> friction;
  for (const ContactInput& c : cycles[0].contacts) {
    friction.push_back({c.point_world, c.normal_world, *c.mu});
  }
  std::vector<Wrench> wrenches;
  const Eigen::Vector3d centre = kResting.translation();
  primitive_wrenches(friction, centre, Eigen::Vector3d::UnitZ(), std::hypot(kRadiusM, kHalfLengthM),
                     8, wrenches);
  GraspQuality q;
  for (auto _ : state) {
    q = hull_quality(wrenches);
    benchmark::DoNotOptimize(&q);
    benchmark::ClobberMemory();
  }
  state.counters["wrenches"] = static_cast<double>(wrenches.size());
  state.counters["facets"] = q.facet_count;
  state.counters["epsilon"] = q.epsilon;
}

BENCHMARK(BM_GraspCycle)
    ->ArgNames({"contacts", "reuse"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({3, 0})
    ->Args({3, 1})
    ->Args({4, 0})
    ->Args({4, 1})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Hull)->ArgName("contacts")->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
