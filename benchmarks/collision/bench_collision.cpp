// Time per collision cycle, CollisionScene::update() + find_contacts(), for the
// whole VDR hand grasping the section 7.2 cylinder:
//   Cylinder  - against the cylinder primitive;
//   Mesh      - against a tessellated cylinder of 10 496 triangles (written to a
//               temporary STL at start-up, loaded like any model mesh);
//   Scene100  - among 100 objects (spheres, boxes, cylinders, 320-triangle mesh
//               spheres) on a table, the grasped cylinder one of them;
// each with the broad phase (fcl::DynamicAABBTreeCollisionManager) and by brute
// force over all pairs (/brute:0 and /brute:1), side by side in one run. The
// fingers move: every cycle takes the next of 64 configurations about the grasp.
// Forward kinematics is done beforehand and not timed.

#include <vdr/collision/collision_scene.hpp>
#include <vdr/collision/mesh_io.hpp>
#include <vdr/collision/tessellation.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>

#include "collision/conversions.hpp"
#include "fixtures.hpp"
#include "kinematics/conversions.hpp"

#include <vdr/dds/dds.hpp>
#include <vdr/topics/topics.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace vdr;

constexpr double kPi = 3.14159265358979323846;
constexpr int kConfigurations = 64;

using collision::test::object_model;
using collision::test::section_7_2_cylinder_pose;

// Closes one finger along q = s * direction (its joints only) until its tip
// sphere (6 mm) overlaps the cylinder's barrel (25 mm) by 1 mm; returns s.
double close_finger(const model::Model& hand,
                    const std::vector<std::pair<std::string, double>>& direction,
                    const std::string& tip, Eigen::VectorXd& q) {
  kinematics::Workspace ws(hand);
  const Eigen::Isometry3d T_cylinder_world = section_7_2_cylinder_pose().inverse();
  auto overlap = [&](double s) {
    for (const auto& [joint, value] : direction) {
      q[hand.joint(joint).q_index] = s * value;
    }
    kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), q, ws);
    const Eigen::Vector3d c =
        T_cylinder_world *
        ws.T_world_link[static_cast<std::size_t>(hand.link_index(tip))].translation();
    return 0.031 - std::hypot(c.x(), c.y());
  };
  double lo = 0.0;
  double hi = 0.0;
  while (overlap(hi) < 0.001) {
    lo = hi;
    hi += 0.01;
    if (hi > 1.5) {
      throw std::runtime_error("bench_collision: " + tip + " never reaches the cylinder");
    }
  }
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (overlap(mid) < 0.001 ? lo : hi) = mid;
  }
  return hi;
}

// The grasp of tests/unit/collision (CollisionHand.HandClosingOnTheCylinder...): thumb in
// opposition, then thumb IP, index and middle (mcp, pip) closed until each tip
// overlaps the cylinder by 1 mm. The benchmark's cycles move the three fingers
// by +-2 % about that grasp, so the tips press in and partly leave.
std::vector<kinematics::Workspace> closing_hand(const model::Model& hand) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
  q[hand.joint("thumb_cmc_abduction").q_index] = 1.23;
  q[hand.joint("thumb_cmc_flexion").q_index] = -0.285;
  q[hand.joint("thumb_mcp").q_index] = 0.003;
  close_finger(hand, {{"index_mcp", 0.2}, {"index_pip", 1.5}}, "index_tip", q);
  close_finger(hand, {{"middle_mcp", 0.2}, {"middle_pip", 1.5}}, "middle_tip", q);
  close_finger(hand, {{"thumb_ip", 0.87}}, "thumb_tip", q);
  const Eigen::VectorXd grasp = q;
  std::vector<kinematics::Workspace> out;
  for (int i = 0; i < kConfigurations; ++i) {
    const double s = 1.0 + 0.02 * std::sin(2.0 * kPi * i / kConfigurations);
    for (const char* joint : {"thumb_ip", "index_mcp", "index_pip", "middle_mcp", "middle_pip"}) {
      const int k = hand.joint(joint).q_index;
      q[k] = s * grasp[k];
    }
    kinematics::Workspace ws(hand);
    kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), q, ws);
    out.push_back(std::move(ws));
  }
  return out;
}

// Everything the benchmarks share, built once.
struct Fixture {
  collision::test::TempDir temp_dir;
  model::Model hand;
  model::Model cylinder;
  model::Model mesh_cylinder;
  model::Model table;
  model::Model sphere;
  model::Model box;
  model::Model mesh_sphere;
  std::vector<kinematics::Workspace> workspaces;
  int mesh_triangles{0};

  static model::Model with_mesh(const collision::test::TempDir& dir, const std::string& name,
                                const collision::TriangleMesh& mesh) {
    collision::write_stl_binary(mesh, dir.file(name + ".stl"), name);
    return object_model(name, "<mesh filename=\"" + name + ".stl\"/>", dir.path());
  }

  Fixture()
      : hand(model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf")),
        cylinder(model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/cylinder.urdf")),
        mesh_cylinder(with_mesh(temp_dir, "cylinder_10k",
                                collision::tessellate_cylinder(0.025, 0.12, 128, 40))),
        table(model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/table.urdf")),
        sphere(model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/sphere_r10mm.urdf")),
        box(object_model("box", "<box size=\"0.04 0.03 0.05\"/>")),
        mesh_sphere(with_mesh(temp_dir, "sphere_320", collision::tessellate_sphere(0.012, 2))),
        workspaces(closing_hand(hand)),
        mesh_triangles(2 * 128 * 41) {}
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

collision::SceneOptions options(const benchmark::State& state) {
  collision::SceneOptions o;
  o.broad_phase = state.range(0) == 0 ? collision::BroadPhase::kDynamicAabbTree
                                      : collision::BroadPhase::kBruteForce;
  return o;
}

void run_cycles(benchmark::State& state, collision::CollisionScene& scene,
                const std::vector<Eigen::Isometry3d>& poses) {
  const std::vector<kinematics::Workspace>& workspaces = fixture().workspaces;
  collision::ContactSet set;
  // The counters: means over the 64 configurations, outside the timing, so
  // that both modes report the same contacts whatever their iteration counts.
  double contacts = 0.0;
  double pairs = 0.0;
  double cached = 0.0;
  for (const kinematics::Workspace& ws : workspaces) {
    scene.update(ws, poses);
    scene.find_contacts(set);
    contacts += static_cast<double>(set.contacts.size());
    pairs += static_cast<double>(scene.last_narrow_phase_pairs());
    cached += static_cast<double>(scene.last_cached_pairs());
  }
  std::size_t i = 0;
  for (auto _ : state) {
    scene.update(workspaces[i], poses);
    scene.find_contacts(set);
    benchmark::DoNotOptimize(set.contacts.data());
    i = (i + 1) % workspaces.size();
  }
  const auto n = static_cast<double>(workspaces.size());
  state.counters["contacts"] = contacts / n;
  state.counters["narrow_pairs"] = pairs / n;
  state.counters["cached_pairs"] = cached / n;
  state.counters["elements"] = static_cast<double>(scene.num_elements());
  state.SetLabel(state.range(0) == 0 ? "broad phase" : "brute force");
}

void BM_Cylinder(benchmark::State& state) {
  Fixture& f = fixture();
  collision::CollisionScene scene(f.hand, {{"cylinder", &f.cylinder}}, options(state));
  run_cycles(state, scene, {section_7_2_cylinder_pose()});
}

void BM_Mesh(benchmark::State& state) {
  Fixture& f = fixture();
  collision::CollisionScene scene(f.hand, {{"cylinder", &f.mesh_cylinder}}, options(state));
  state.counters["triangles"] = f.mesh_triangles;
  run_cycles(state, scene, {section_7_2_cylinder_pose()});
}

// 99 objects on a 0.8 x 0.6 m table in a jittered 11 x 9 grid (fixed seed),
// resting on it (0.1 mm into it), and the grasped cylinder, lying on the table
// under the hand. The palm is at the origin; the table top at z = -0.0749.
// With `others` false: the cylinder alone (with or without the table).
struct TableScene {
  std::vector<collision::ObjectSpec> specs;
  std::vector<Eigen::Isometry3d> poses;
};
TableScene table_scene(bool others, bool table) {
  Fixture& f = fixture();
  const double top_z = -0.075 + 0.0001;
  TableScene scene;
  scene.specs = {{"cylinder", &f.cylinder}};
  scene.poses = {section_7_2_cylinder_pose()};
  const model::Model* kinds[] = {&f.sphere, &f.box, &f.cylinder, &f.mesh_sphere};
  const double rest_height[] = {0.010, 0.025, 0.06, 0.012};
  std::mt19937 rng(100);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  std::uniform_real_distribution<double> yaw(0.0, 2.0 * kPi);
  for (int i = 0; others && scene.specs.size() < 100; ++i) {
    const int row = i / 11;
    const int column = i % 11;
    const Eigen::Vector3d at(-0.3 + 0.06 * column + jitter(rng), -0.27 + 0.06 * row + jitter(rng),
                             0.0);
    if (std::abs(at.x() - 0.105) < 0.09 && std::abs(at.y()) < 0.09) {
      continue;  // the grasped cylinder's place
    }
    const int kind = i % 4;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = at + Eigen::Vector3d(0.0, 0.0, top_z + rest_height[kind] - 0.0001);
    scene.specs.push_back({"object_" + std::to_string(i), kinds[kind]});
    scene.poses.push_back(T);
  }
  if (table) {
    scene.specs.push_back({"table", &f.table, collision::ObjectRole::kSupport});
    Eigen::Isometry3d T_table = Eigen::Isometry3d::Identity();
    T_table.translation() = Eigen::Vector3d(0.105, 0.0, top_z);
    scene.poses.push_back(T_table);
  }
  return scene;
}

// /table:0 leaves the table out: the hand against the 100 objects only, no
// support contacts. Object-support pairs whose elements did not move reuse
// their last result (cached_pairs).
void BM_Scene100(benchmark::State& state) {
  const TableScene t = table_scene(true, state.range(1) == 1);
  collision::CollisionScene scene(fixture().hand, t.specs, options(state));
  run_cycles(state, scene, t.poses);
}

// The collision service's whole cycle, as vdr-collision runs it, from the
// HandState received to the ContactSet written: link poses read from the
// message, update(), find_contacts(), the conversion filled in place, and the
// DDS write (serialization into the writer's history; a stream writer of the
// project's profiles, no reader matched, so no socket time is counted).
// /objects:1 is the section 7.2 scene (the cylinder on the table),
// /objects:100 the same with 99 more objects resting on the table; the ratio
// of the two is the cost of a cluttered table.
void BM_ServiceCycle(benchmark::State& state) {
  Fixture& f = fixture();
  const TableScene t = table_scene(state.range(0) == 100, true);
  collision::CollisionScene scene(f.hand, t.specs);
  collision_service::HandStateReader reader(f.hand);
  const std::vector<bool> clamped(static_cast<std::size_t>(f.hand.num_positions()), false);
  std::vector<msg::HandState> states(f.workspaces.size());
  for (std::size_t i = 0; i < states.size(); ++i) {
    kinematics_service::to_hand_state(f.hand, f.workspaces[i], clamped, states[i]);
  }
  kinematics::Workspace ws(f.hand);
  collision::ContactSet set;
  msg::ContactSet out;
  collision_service::ContactSetFiller filler;
  msg::Header header;
  const std::string source = "collision";
  dds::ParticipantConfig config;
  config.domain_id = 106;  // clear of the tests' domains
  config.name = "bench-collision";
  dds::Participant participant(config);
  dds::Writer<msg::ContactSet> writer(participant, topics::kContactSet, dds::QosClass::kStream);
  double bytes = 0.0, contacts = 0.0;
  std::size_t i = 0, cycles = 0;
  for (auto _ : state) {
    if (auto error = reader.read(states[i], ws)) {
      state.SkipWithError(error->c_str());
      break;
    }
    scene.update(ws, t.poses);
    scene.find_contacts(set);
    filler.fill(set, t.poses, source, header, out);
    writer.write(out);
    ++cycles;
    i = (i + 1) % states.size();
  }
  bytes = static_cast<double>(msg::ContactSet::getCdrSerializedSize(out));
  contacts = static_cast<double>(out.contacts().size()) * static_cast<double>(cycles);
  state.counters["contacts"] = cycles ? contacts / static_cast<double>(cycles) : 0.0;
  state.counters["bytes"] = bytes;  // of the last message
}

BENCHMARK(BM_Cylinder)->ArgName("brute")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Mesh)->ArgName("brute")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Scene100)
    ->ArgNames({"brute", "table"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK(BM_ServiceCycle)->ArgName("objects")->Arg(1)->Arg(100)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
