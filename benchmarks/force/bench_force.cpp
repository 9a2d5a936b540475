// Time per force cycle: ForceModel::update() with the deployed parameters
// (deploy/config/force.yaml: exact deformation, m = 0.1 kg, b = 1000 N s/m,
// k = 10 000 N/m, mu 0.55) over
//   /contacts:0 - no contact (the hand away from the object);
//   /contacts:3 - the three fingertip contacts of the section 7.2 side grasp
//                 (thumb opposite index and middle on the 25 mm cylinder,
//                 2 cm apart along its axis, each tip pushing 0.1 rad off the
//                 inward normal), their depths 1 mm +-10 % as the fingers
//                 squeeze at 1 kHz, so every contact's history continues.
// The contacts are built beforehand: 250 cycles, one period of the squeeze.

#include <vdr/force/force_model.hpp>
#include <vdr/force/parameters.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using namespace vdr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadiusM = 0.025;     // the cylinder (deploy/models/cylinder.urdf)
constexpr double kTipRadiusM = 0.006;  // fingertip spheres (vdr_hand.urdf)
constexpr double kStepS = 0.001;       // 1 kHz
constexpr int kCycles = 250;

// A fingertip touching the cylinder's side (axis z, object frame) at azimuth
// `azimuth` and height `axial`, `depth` into it, its +z tilted by 0.1 rad
// from the inward normal about the axis.
force::ContactSample tip(const std::string& link, double azimuth, double axial, double depth,
                         double time_s) {
  const Eigen::Vector3d radial(std::cos(azimuth), std::sin(azimuth), 0.0);
  force::ContactSample s;
  s.link = link;
  s.object = "cylinder";
  s.time_s = time_s;
  s.exact_depth_m = depth;
  s.normal_object = radial;
  s.object_surface_distance_m = kRadiusM;
  s.pushing_axis_link = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d inward = -radial;
  const Eigen::Vector3d push =
      Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix() * inward;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), push).toRotationMatrix();
  T.translation() = (kRadiusM + kTipRadiusM - depth) * radial + Eigen::Vector3d(0.0, 0.0, axial);
  s.T_object_link = T;
  return s;
}

std::vector<std::vector<force::ContactSample>> squeeze(int contacts) {
  std::vector<std::vector<force::ContactSample>> out(kCycles);
  for (int i = 0; i < kCycles; ++i) {
    const double t = 100.0 + kStepS * i;
    const double depth = 0.001 * (1.0 + 0.1 * std::sin(2.0 * kPi * i / kCycles));
    if (contacts == 0) continue;
    out[static_cast<std::size_t>(i)] = {tip("thumb_tip", 0.0, 0.0, 1.2 * depth, t),
                                        tip("index_tip", kPi, 0.02, depth, t),
                                        tip("middle_tip", kPi, -0.02, depth, t)};
  }
  return out;
}

void BM_ForceUpdate(benchmark::State& state) {
  const int contacts = static_cast<int>(state.range(0));
  const auto cycles = squeeze(contacts);
  force::ForceModel model{force::Parameters{}};
  std::vector<force::ContactForceResult> results;
  // One period before timing: the histories are established (kContinued).
  for (int k = 0; k < kCycles; ++k) {
    model.update(100.0 + kStepS * k, cycles[static_cast<std::size_t>(k)], results);
  }
  auto cycles_mut = cycles;
  double time_s = 100.0 + kStepS * kCycles;
  std::size_t i = 0;
  for (auto _ : state) {
    // The same squeeze, period after period, on a clock that keeps running
    // (three stores, timed with the update).
    std::vector<force::ContactSample>& samples = cycles_mut[i];
    for (auto& s : samples) s.time_s = time_s;
    model.update(time_s, samples, results);
    benchmark::DoNotOptimize(results.data());
    time_s += kStepS;
    i = (i + 1) % cycles_mut.size();
  }
  state.counters["contacts"] = contacts;
}

BENCHMARK(BM_ForceUpdate)->ArgName("contacts")->Arg(0)->Arg(3)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
