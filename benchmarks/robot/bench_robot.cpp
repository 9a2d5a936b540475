// Cost of the robot's physics world (vdr::robot::RobotSim, MuJoCo 2.2) for
// the shipped hand, the section 7.2 cylinder and the table:
//   Construct   - the world built from the models: MJCF written, meshes read,
//                 MuJoCo's compiler, the first forward pass;
//   Step/free   - one 1 ms physics step, nothing in contact (no gravity, the
//                 cylinder 5 cm over the table, the hand 20 cm away);
//   Step/resting- the cylinder standing on the table, the hand away;
//   Step/grasp  - the section 7.2 script (deploy/glove/scenario_cylinder.yaml)
//                 played into the physics up to the lift, three tips closed
//                 on the cylinder; then each step of the lift and the carry.
// Counters: hand_contacts, the hand-link contacts at the end of the run, and
// the cylinder's centre (cylinder_z_m, cylinder_x_m), to show it was carried.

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

// The lift (1 s) and the carry (3 s) of the script, 4000 steps: the hand's
// targets follow the script at its 100 Hz (every 10th step), as the robot's
// commands would, while three tips carry the cylinder.
constexpr double kLiftStartS = 5.5;  // move 2.0 + approach 1.5 + grasp 1.5 + 0.5
constexpr int kCarrySteps = 4000;

void StepGrasp(benchmark::State& state) {
  glove::ScenarioSource script = glove::ScenarioSource::from_yaml_file(
      std::string(VDR_SOURCE_DIR) + "/deploy/glove/scenario_cylinder.yaml");
  const auto first = script.sample_at(0.0);
  robot::RobotSim sim(models().hand, first->T_world_wrist, scene(0.06));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(models().hand.num_positions());
  const auto command = [&](double t) {
    const auto sample = script.sample_at(t);
    for (const auto& j : sample->joints) q[models().hand.joint(j.joint).q_index] = j.position_rad;
    sim.set_joint_targets(q);
    sim.set_wrist_target(sample->T_world_wrist);
  };
  int step = 0;
  for (; step < static_cast<int>(kLiftStartS * 1000.0 + 0.5); ++step) {
    if (step % 10 == 0) command(step * 0.001);
    sim.step();
  }
  if (sim.link_contacts().size() < 3) {
    state.SkipWithError("the script did not close three tips on the cylinder");
    return;
  }
  for (auto _ : state) {
    if (step % 10 == 0) command(step * 0.001);
    sim.step();
    ++step;
  }
  finish(state, sim);
  state.counters["cylinder_x_m"] = sim.body_pose("cylinder").translation().x();
  if (sim.link_contacts().empty()) state.SkipWithError("the cylinder slipped out of the grasp");
}
BENCHMARK(StepGrasp)->Name("Step/grasp")->Iterations(kCarrySteps)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
