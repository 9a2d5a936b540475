// forward_kinematics must not touch the heap: this binary links a counting
// global operator new (tests/unit/support) and runs the whole hand.

#include <vdr/kinematics/forward_kinematics.hpp>

#include <gtest/gtest.h>

#include "counting_new.hpp"

#include <string>
#include <vector>

namespace vdr::kinematics {
namespace {

TEST(ForwardKinematicsHeap, CounterSeesAnAllocation) {
  EXPECT_GE(test::allocations_of_a_vector(), 2);
}

TEST(ForwardKinematicsHeap, NoAllocationPerCall) {
  const model::Model model =
      model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/vdr_hand.urdf");
  Workspace ws(model);
  Eigen::VectorXd q = 0.5 * (model.lower_limits() + model.upper_limits());
  Eigen::Isometry3d T_world_palm = Eigen::Isometry3d::Identity();
  T_world_palm.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);

  const long before = test::allocation_count();
  for (int n = 0; n < 100; ++n) {
    q[0] = 0.001 * n;
    forward_kinematics(model, T_world_palm, q, ws);
  }
  const long allocations = test::allocation_count() - before;
  EXPECT_EQ(allocations, 0);
  // The work was done: the last call moved the index finger.
  EXPECT_GT(
      ws.T_world_link[static_cast<std::size_t>(model.link_index("index_tip"))].translation().x(),
      0.1);
}

}  // namespace
}  // namespace vdr::kinematics
