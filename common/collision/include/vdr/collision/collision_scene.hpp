#pragma once
// The collision scene of the paper's section 3: the hand (every link with
// collision geometry) and the objects, each object a one-link model placed by
// a world pose every cycle, in one FCL broad-phase manager
// (DynamicAABBTreeCollisionManager). Each cycle reports every contact between
// a hand link and an object, and between a graspable object and a support.
// Fingertip spheres (any sphere) get exact contacts against primitives and
// meshes; other pairs use FCL.

#include <vdr/collision/contact.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>

#include <Eigen/Geometry>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace vdr::collision {

enum class ObjectRole {
  kGraspable,  // tested against the hand and the supports
  kSupport,    // a table: tested against the hand and the graspable objects
};

struct ObjectSpec {
  std::string name;  // unique among the objects, non-empty; used in contacts
  // The object's model: one link carrying its collision elements, the link
  // frame being the object frame. Read during construction only.
  const model::Model* model{nullptr};
  ObjectRole role{ObjectRole::kGraspable};
};

enum class BroadPhase {
  kDynamicAabbTree,  // fcl::DynamicAABBTreeCollisionManager
  kBruteForce,       // the narrow phase on every admissible pair (reference, benchmark)
};

struct SceneOptions {
  BroadPhase broad_phase{BroadPhase::kDynamicAabbTree};
  // GJK/EPA tolerance handed to FCL for the pairs it computes, m. FCL's
  // default, 1e-6, gives depth errors up to ~1e-5 m and normal errors up to
  // ~0.1 rad for a tilted cylinder on a box; 1e-9 gives ~1e-9 m and ~1e-8 rad
  // (docs/collision.md).
  double gjk_tolerance_m{1e-9};
  // Most contacts FCL collects for one pair of elements before the deepest is
  // kept (a mesh yields one per triangle).
  std::size_t max_fcl_contacts_per_pair{4096};
  // Hand links that may touch objects and supports (the hand description's
  // contact_links); empty: every link with collision elements. A name the
  // hand lacks is a CollisionError at construction.
  std::vector<std::string> contact_links;
};

class CollisionScene {
 public:
  // Builds the geometry of every collision element of every hand link and of
  // every object. All or nothing: throws, and builds no scene, when any
  // element fails (CollisionError naming the mesh file and the link or object)
  // or when an object spec is invalid (CollisionError: empty or duplicate name,
  // null model, a model with more than one link or without collision
  // geometry). `hand` is read during construction only.
  CollisionScene(const model::Model& hand, const std::vector<ObjectSpec>& objects,
                 SceneOptions options = {});
  ~CollisionScene();
  CollisionScene(CollisionScene&&) noexcept;
  CollisionScene& operator=(CollisionScene&&) noexcept;
  CollisionScene(const CollisionScene&) = delete;
  CollisionScene& operator=(const CollisionScene&) = delete;

  // Places every element for this cycle. `hand`: forward kinematics of the
  // hand model given at construction. `T_world_object`: one pose per object,
  // in the order of the specs. Throws std::invalid_argument for a workspace of
  // another size, a wrong number of poses, or a non-finite pose (naming the
  // link or the object). No allocation.
  void update(const kinematics::Workspace& hand,
              const std::vector<Eigen::Isometry3d>& T_world_object);

  // Every contact of the poses given to the last update(), replacing the
  // content of `out` (see ContactSet for order and uniqueness). Throws
  // std::logic_error before the first update(). No allocation in steady state
  // for exact pairs once `out` has grown to its size (FCL allocates inside its
  // own narrow phase).
  void find_contacts(ContactSet& out);
  // The same, contacts only.
  void find_contacts(std::vector<Contact>& out);

  const std::vector<std::string>& object_names() const;
  // Hand links with at least one collision element, by model index (only
  // those of SceneOptions::contact_links when it is given).
  const std::vector<int>& colliding_hand_links() const;
  // One line per mesh file that is not a closed surface or needed repair,
  // naming the file and every element using it (CollisionShape::load_note()):
  // what a service logs once at start.
  const std::vector<std::string>& load_notes() const;
  // Collision elements in the broad phase (hand and objects).
  std::size_t num_elements() const;
  // Pairs of elements the narrow phase ran on in the last find_contacts().
  std::size_t last_narrow_phase_pairs() const;
  // Object-support results of the last find_contacts() that were reused, not
  // recomputed: every object-support contact when no object or support moved
  // since the last cycle in which one did, else the pairs of elements neither
  // of which moved. Bit for bit the same poses give the same contact, so
  // nothing is approximated.
  std::size_t last_cached_pairs() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;  // never null, except in a moved-from scene
};

}  // namespace vdr::collision
