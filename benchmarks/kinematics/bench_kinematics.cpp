// Time per kinematics cycle: forward_kinematics() of the shipped hand
// (deploy/models/vdr_hand.urdf), every link's world pose from the wrist pose
// and the actuated joints. Every cycle takes the next of 64 configurations
// drawn inside the joint limits (fixed seed), so the joints move as a glove
// stream makes them. Forward kinematics does not depend on contact: the
// "with contact" configurations (BM_ForwardKinematics/grasp:1) are those of
// the section 7.2 side grasp, +-2 % about it, for comparison.

#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace vdr;

constexpr double kPi = 3.14159265358979323846;
constexpr int kConfigurations = 64;

const model::Model& hand() {
  static const model::Model m =
      model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf");
  return m;
}

std::vector<Eigen::VectorXd> random_configurations(const model::Model& m) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::VectorXd lower = m.lower_limits();
  const Eigen::VectorXd upper = m.upper_limits();
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < kConfigurations; ++i) {
    Eigen::VectorXd q(m.num_positions());
    for (int k = 0; k < q.size(); ++k) q[k] = lower[k] + unit(rng) * (upper[k] - lower[k]);
    out.push_back(q);
  }
  return out;
}

// The thumb in opposition and index, middle closed (the grasp of
// bench_collision), moved by +-2 % about it.
std::vector<Eigen::VectorXd> grasp_configurations(const model::Model& m) {
  Eigen::VectorXd grasp = Eigen::VectorXd::Zero(m.num_positions());
  m.clamp(grasp);
  const std::pair<const char*, double> joints[] = {
      {"thumb_cmc_abduction", 1.23}, {"thumb_cmc_flexion", -0.285},
      {"thumb_mcp", 0.003},          {"thumb_ip", 0.6},
      {"index_mcp", 0.25},           {"index_pip", 1.1},
      {"middle_mcp", 0.25},          {"middle_pip", 1.1}};
  for (const auto& [joint, value] : joints) grasp[m.joint(joint).q_index] = value;
  m.clamp(grasp);
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < kConfigurations; ++i) {
    out.push_back((1.0 + 0.02 * std::sin(2.0 * kPi * i / kConfigurations)) * grasp);
    m.clamp(out.back());
  }
  return out;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const model::Model& m = hand();
  const std::vector<Eigen::VectorXd> configurations =
      state.range(0) == 0 ? random_configurations(m) : grasp_configurations(m);
  kinematics::Workspace ws(m);
  Eigen::Isometry3d T_world_wrist = Eigen::Isometry3d::Identity();
  T_world_wrist.translation() = Eigen::Vector3d(0.0, 0.0, 0.1);
  std::size_t i = 0;
  for (auto _ : state) {
    kinematics::forward_kinematics(m, T_world_wrist, configurations[i], ws);
    benchmark::DoNotOptimize(ws.T_world_link.data());
    benchmark::ClobberMemory();
    i = (i + 1) % configurations.size();
  }
  state.counters["links"] = static_cast<double>(m.links().size());
  state.counters["joints"] = static_cast<double>(m.num_positions());
  state.SetLabel(state.range(0) == 0 ? "random in the limits" : "section 7.2 grasp");
}

BENCHMARK(BM_ForwardKinematics)->ArgName("grasp")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
