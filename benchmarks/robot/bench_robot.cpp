// Cost of the robot's physics world (vdr::robot::RobotSim, MuJoCo 2.2) for
// the shipped hand, the section 7.2 cylinder and the table:
//   Construct   - the world built from the models: MJCF written, meshes read,
//                 MuJoCo's compiler, the first forward pass;
//   Step/free   - one 1 ms physics step, nothing in contact (no gravity, the
//                 cylinder 5 cm over the table, the hand 20 cm away);
//   Step/resting- the cylinder standing on the table, the hand away;
//   Step/grasp  - the section 7.2 script (deploy/glove/scenario_cylinder.yaml)
//                 played into the physics until the three tips have lifted
//                 the cylinder 25 mm off the table, then holding it there.
// Counters: hand_contacts, the hand-link contacts at the end of the run, and
// cylinder_z_m, to show the grasp still held.

#include <vdr/glove/scenario_source.hpp>
#include <vdr/model/model.hpp>
#include <vdr/robot/robot_sim.hpp>

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace vdr;

const std::string kModels = VDR_MODELS_DIR;

Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

struct Models {
  model::Model hand = model::Model::from_urdf_file(kModels + "/vdr_hand.urdf");
  model::Model cylinder = model::Model::from_urdf_file(kModels + "/cylinder.urdf");
  model::Model table = model::Model::from_urdf_file(kModels + "/table.urdf");
};

const Models& models() {
  static const Models m;
  return m;
}

std::vector<robot::SimBody> scene(double cylinder_z) {
  return {{"cylinder", &models().cylinder, at(0.0, 0.0, cylinder_z), false},
          {"table", &models().table, at(0.0, 0.0, 0.0), true}};
}

void Construct(benchmark::State& state) {
  for (auto _ : state) {
    robot::RobotSim sim(models().hand, at(-0.2, 0.1, 0.25), scene(0.06));
    benchmark::DoNotOptimize(sim.time_s());
  }
}
BENCHMARK(Construct)->Unit(benchmark::kMillisecond);

void finish(benchmark::State& state, const robot::RobotSim& sim) {
  state.counters["hand_contacts"] = static_cast<double>(sim.link_contacts().size());
  state.counters["cylinder_z_m"] = sim.body_pose("cylinder").translation().z();
}

void StepFree(benchmark::State& state) {
  robot::SimParameters p;
  p.gravity_m_s2 = 0.0;
  robot::RobotSim sim(models().hand, at(-0.2, 0.1, 0.25), scene(0.11), p);
  for (auto _ : state) sim.step();
  finish(state, sim);
}
BENCHMARK(StepFree)->Name("Step/free")->Unit(benchmark::kMicrosecond);

void StepResting(benchmark::State& state) {
  robot::RobotSim sim(models().hand, at(-0.2, 0.1, 0.25), scene(0.06));
  sim.step(500);  // settled on the table
  for (auto _ : state) sim.step();
  finish(state, sim);
}
BENCHMARK(StepResting)->Name("Step/resting")->Unit(benchmark::kMicrosecond);

void StepGrasp(benchmark::State& state) {
  glove::ScenarioSource script = glove::ScenarioSource::from_yaml_file(
      std::string(VDR_SOURCE_DIR) + "/deploy/glove/scenario_cylinder.yaml");
  const auto first = script.sample_at(0.0);
  robot::RobotSim sim(models().hand, first->T_world_wrist, scene(0.06));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(models().hand.num_positions());
  bool lifted = false;
  for (double t = 0.0; t <= script.duration_s() && !lifted; t += 0.01) {
    const auto sample = script.sample_at(t);
    for (const auto& j : sample->joints) q[models().hand.joint(j.joint).q_index] = j.position_rad;
    sim.set_joint_targets(q);
    sim.set_wrist_target(sample->T_world_wrist);
    sim.step(10);
    lifted = sim.body_pose("cylinder").translation().z() > 0.06 + 0.025;
  }
  if (!lifted) {
    state.SkipWithError("the script did not lift the cylinder");
    return;
  }
  for (auto _ : state) sim.step();
  finish(state, sim);
  if (sim.link_contacts().empty()) state.SkipWithError("the cylinder slipped out of the grasp");
}
BENCHMARK(StepGrasp)->Name("Step/grasp")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
