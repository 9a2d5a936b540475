// A cycle of update() + find_contacts() must not touch the heap once the
// output has grown, for scenes whose pairs that pass the broad phase are all
// exact (a sphere against a primitive or a mesh): this binary links a counting
// global operator new (tests/unit/support).

#include <vdr/collision/collision_scene.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>

#include <gtest/gtest.h>

#include "counting_new.hpp"
#include "fixtures.hpp"

#include <string>
#include <vector>

namespace vdr::collision {
namespace {

TEST(CollisionHeap, CounterSeesAnAllocation) { EXPECT_GE(vdr::test::allocations_of_a_vector(), 2); }

TEST(CollisionHeap, NoAllocationPerCycleForExactPairs) {
  const std::string dir = VDR_MODELS_DIR;
  const model::Model hand = model::Model::from_urdf_file(dir + "/vdr_hand.urdf");
  const model::Model sphere = model::Model::from_urdf_file(dir + "/sphere_r10mm.urdf");
  const model::Model mesh_sphere =
      test::object_model("m", "<mesh filename=\"sphere_r10mm_ico3.stl\"/>", test::meshes_dir());
  {
    // The broad phase only: brute force also runs FCL on the phalanx
    // cylinders against the mesh, which do not touch but allocate in FCL.
    CollisionScene dut(hand, {{"sphere", &sphere}, {"mesh_sphere", &mesh_sphere}});
    kinematics::Workspace ws(hand);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.num_positions());
    kinematics::forward_kinematics(hand, Eigen::Isometry3d::Identity(), q, ws);
    // The spheres just ahead of the index and middle tips, along their axes.
    auto ahead = [&](const char* tip, double distance_m) {
      const Eigen::Isometry3d& T = ws.T_world_link[static_cast<std::size_t>(hand.link_index(tip))];
      Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
      out.translation() = T.translation() + distance_m * T.linear().col(2);
      return out;
    };
    std::vector<Eigen::Isometry3d> poses = {ahead("index_tip", 0.015), ahead("middle_tip", 0.0155)};
    ContactSet set;
    set.contacts.reserve(8);
    set.links_in_contact.reserve(8);
    dut.update(ws, poses);
    dut.find_contacts(set);  // warm-up: scratch buffers reach their size
    const long before = vdr::test::allocation_count();
    std::size_t found = 0;
    for (int cycle = 0; cycle < 200; ++cycle) {
      // Push the spheres in and out by up to 1 mm.
      const double s = 0.001 * (cycle % 10) / 10.0;
      poses[0].translation().x() += cycle % 2 == 0 ? s : -s;
      dut.update(ws, poses);
      dut.find_contacts(set);
      found += set.contacts.size();
    }
    EXPECT_EQ(vdr::test::allocation_count() - before, 0);
    EXPECT_GE(found, 200u);  // the work was done
  }
}

}  // namespace
}  // namespace vdr::collision
