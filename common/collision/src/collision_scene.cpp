#include <vdr/collision/collision_scene.hpp>

#include <vdr/collision/geometry.hpp>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/collision_request.h>
#include <fcl/narrowphase/collision_result.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace vdr::collision {

namespace {

using Kind = model::Geometry::Kind;

// An FCL collision object whose world AABB the scene sets itself: FCL's own
// computeAABB() bounds any rotated geometry by the cube around its bounding
// sphere, which for a long cylinder covers the whole hand.
class PlacedObject : public fcl::CollisionObjectd {
 public:
  using fcl::CollisionObjectd::CollisionObjectd;
  void set_aabb(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) {
    aabb.min_ = min_m;
    aabb.max_ = max_m;
  }
};

// Half extents of the world AABB of `shape` rotated by `R`, about its centre:
// exact for the primitives, the rotated local box for a mesh.
Eigen::Vector3d world_half_extents(const CollisionShape& shape, const Eigen::Matrix3d& R,
                                   Eigen::Vector3d& centre_offset) {
  const model::Geometry& g = shape.geometry();
  centre_offset.setZero();
  switch (g.kind) {
    case Kind::kSphere:
      return Eigen::Vector3d::Constant(g.radius_m);
    case Kind::kBox:
      return R.cwiseAbs() * (0.5 * g.box_size_m);
    case Kind::kCylinder: {
      const Eigen::Vector3d axis = R.col(2);
      const Eigen::Vector3d across =
          (Eigen::Vector3d::Ones() - axis.cwiseAbs2()).cwiseMax(0.0).cwiseSqrt();
      return g.radius_m * across + 0.5 * g.length_m * axis.cwiseAbs();
    }
    case Kind::kMesh:
      break;
  }
  const Eigen::AlignedBox3d& local = shape.mesh()->bounds();
  centre_offset = R * local.center();
  return R.cwiseAbs() * (0.5 * local.sizes());
}

constexpr double kAabbMarginM = 1e-12;

// One collision element in the broad phase.
struct Body {
  CollisionShape shape;
  bool on_hand{false};
  int owner{-1};                             // hand link index (on_hand) or object index
  ObjectRole role{ObjectRole::kGraspable};   // objects only
  std::unique_ptr<PlacedObject> fcl_object;  // never null; user data points to this Body
  // Bumped by update() whenever the element's world pose changes (exactly):
  // object-support results of unchanged pairs are reused (PairCache).
  std::uint64_t pose_version{0};
};

// A contact of one pair of elements, before the deepest per (link, object) is kept.
struct Candidate {
  ContactKind kind{ContactKind::kHandObject};
  int link{-1};
  int object{-1};
  double depth_m{0.0};
  Eigen::Vector3d point_world_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d normal_world{Eigen::Vector3d::UnitZ()};
  DepthMethod method{DepthMethod::kAnalytic};
};

// The narrow-phase result of one object-support pair of elements, valid while
// neither element moved: objects resting on a table are not recomputed every
// cycle (100 resting objects would otherwise cost ~70 times one object).
struct CachedPair {
  std::uint64_t link_version{0};
  std::uint64_t object_version{0};
  bool has_contact{false};
  Candidate candidate;
};

bool is_mesh(const Body& body) { return body.shape.kind() == Kind::kMesh; }
bool is_sphere(const Body& body) { return body.shape.kind() == Kind::kSphere; }

}  // namespace

struct CollisionScene::Impl {
  SceneOptions options;
  std::vector<std::string> hand_link_names;  // every link of the hand, by model index
  std::vector<int> colliding_links;
  std::vector<std::string> load_notes;
  std::vector<std::string> object_names;
  std::vector<ObjectRole> object_roles;
  std::vector<Body> bodies;  // never resized after construction: the FCL objects point here
  // Two broad phases: the hand's elements, and the objects' and supports'.
  // Hand-object pairs come from the one against the other every cycle;
  // object-support pairs from the objects' own, and only in a cycle where an
  // object or a support moved: objects at rest keep their contacts as they are.
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> hand_manager;    // never null
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManagerd> object_manager;  // never null
  // Every admissible pair (link side, object side) for the brute-force mode.
  std::vector<std::pair<int, int>> all_pairs;
  // Poses of the last update(); sized at construction.
  std::vector<Eigen::Isometry3d> T_world_link;
  std::vector<Eigen::Isometry3d> T_world_object;
  bool placed{false};                 // true once update() has run
  std::vector<Candidate> candidates;  // scratch of find_contacts(), capacity kept
  // The object-support contacts of the objects' poses of the last cycle in
  // which one moved, sorted, as find_contacts() emits them.
  std::vector<Contact> support_contacts;
  bool objects_moved{true};  // since support_contacts were made
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;  // scratch, capacity kept
  std::size_t narrow_phase_pairs{0};
  std::size_t cached_pairs{0};
  // Object-support pairs by (link side << 32 | object side); an entry is made
  // the first time a pair is tested, so the steady state allocates nothing.
  std::unordered_map<std::uint64_t, CachedPair> pair_cache;
  // Elements whose pose changed in the last update(): only they are moved in
  // the broad-phase tree (capacity: every element, reserved at construction).
  std::vector<fcl::CollisionObjectd*> moved_hand;
  std::vector<fcl::CollisionObjectd*> moved_objects;

  // Orders a pair as (link side, object side); false for pairs never tested:
  // hand-hand, object-object unless exactly one is a support.
  bool orient(int a, int b, int& link_side, int& object_side) const {
    const Body& ba = bodies[static_cast<std::size_t>(a)];
    const Body& bb = bodies[static_cast<std::size_t>(b)];
    if (ba.on_hand && bb.on_hand) {
      return false;
    }
    if (ba.on_hand || bb.on_hand) {
      link_side = ba.on_hand ? a : b;
      object_side = ba.on_hand ? b : a;
      return true;
    }
    if ((ba.role == ObjectRole::kSupport) == (bb.role == ObjectRole::kSupport)) {
      return false;
    }
    link_side = ba.role == ObjectRole::kSupport ? b : a;
    object_side = ba.role == ObjectRole::kSupport ? a : b;
    return true;
  }

  void narrow_phase(int link_side, int object_side) {
    const Body& l = bodies[static_cast<std::size_t>(link_side)];
    const Body& o = bodies[static_cast<std::size_t>(object_side)];
    if (l.on_hand) {
      compute_pair(link_side, object_side);
      return;
    }
    // An object on a support: the same poses give the same contact.
    const std::uint64_t key =
        (static_cast<std::uint64_t>(link_side) << 32) | static_cast<std::uint32_t>(object_side);
    auto [it, fresh] = pair_cache.try_emplace(key);
    CachedPair& cached = it->second;
    if (!fresh && cached.link_version == l.pose_version &&
        cached.object_version == o.pose_version) {
      ++cached_pairs;
      if (cached.has_contact) candidates.push_back(cached.candidate);
      return;
    }
    const std::size_t before = candidates.size();
    compute_pair(link_side, object_side);
    cached.link_version = l.pose_version;
    cached.object_version = o.pose_version;
    cached.has_contact = candidates.size() > before;
    if (cached.has_contact) cached.candidate = candidates.back();
  }

  void compute_pair(int link_side, int object_side) {
    ++narrow_phase_pairs;
    const Body& l = bodies[static_cast<std::size_t>(link_side)];
    const Body& o = bodies[static_cast<std::size_t>(object_side)];
    Candidate c;
    c.kind = l.on_hand ? ContactKind::kHandObject : ContactKind::kObjectSupport;
    c.link = l.owner;
    c.object = o.owner;
    const Eigen::Isometry3d T_world_l(l.fcl_object->getTransform());
    const Eigen::Isometry3d T_world_o(o.fcl_object->getTransform());
    SphereContact exact;
    if (is_sphere(l)) {
      // Normal from the object into the sphere: already from object to link.
      if (!sphere_contact(o.shape, T_world_o, T_world_l.translation(), l.shape.geometry().radius_m,
                          exact)) {
        return;
      }
      c.normal_world = exact.normal_world;
      c.method = is_mesh(o) ? DepthMethod::kMeshSignedDistance : DepthMethod::kAnalytic;
    } else if (is_sphere(o)) {
      // Normal from the link into the sphere (the object): reverse it.
      if (!sphere_contact(l.shape, T_world_l, T_world_o.translation(), o.shape.geometry().radius_m,
                          exact)) {
        return;
      }
      c.normal_world = -exact.normal_world;
      c.method = is_mesh(l) ? DepthMethod::kMeshSignedDistance : DepthMethod::kAnalytic;
    } else {
      fcl_pair(l, o, c);
      return;
    }
    c.depth_m = exact.depth_m;
    c.point_world_m = exact.point_world_m;
    candidates.push_back(c);
  }

  void fcl_pair(const Body& l, const Body& o, Candidate& c) {
    result.clear();
    fcl::collide(l.fcl_object.get(), o.fcl_object.get(), request, result);
    if (result.numContacts() == 0) {
      return;
    }
    std::size_t deepest = 0;
    for (std::size_t i = 1; i < result.numContacts(); ++i) {
      if (result.getContact(i).penetration_depth > result.getContact(deepest).penetration_depth) {
        deepest = i;
      }
    }
    const fcl::Contactd& contact = result.getContact(deepest);
    // FCL's normal points from its first object (the link) into the second.
    Eigen::Vector3d normal = -contact.normal;
    const double norm = normal.norm();
    if (norm > 0.0 && std::isfinite(norm)) {
      normal /= norm;
    } else {
      // FCL gives no direction (coincident shapes): separate along the line
      // between the frames, or +z.
      normal = l.fcl_object->getTranslation() - o.fcl_object->getTranslation();
      normal =
          normal.norm() > 0.0 ? Eigen::Vector3d(normal.normalized()) : Eigen::Vector3d::UnitZ();
    }
    c.normal_world = normal;
    c.depth_m = std::max(0.0, contact.penetration_depth);
    c.point_world_m = contact.pos;
    c.method = (is_mesh(l) || is_mesh(o)) ? DepthMethod::kFclPerTriangle : DepthMethod::kFcl;
    candidates.push_back(c);
  }

  // Appends the deepest candidate per (kind, link, object) to `out`, in that
  // order: the broad phase's own order is not deterministic across poses,
  // this one is.
  void emit(std::vector<Contact>& out) {
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
      return std::make_tuple(a.kind, a.link, a.object, -a.depth_m) <
             std::make_tuple(b.kind, b.link, b.object, -b.depth_m);
    });
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      const Candidate& c = candidates[i];
      if (i > 0) {
        const Candidate& prev = candidates[i - 1];
        if (prev.kind == c.kind && prev.link == c.link && prev.object == c.object) continue;
      }
      Contact contact;
      contact.kind = c.kind;
      contact.link_index = c.link;
      contact.object_index = c.object;
      const auto object = static_cast<std::size_t>(c.object);
      const auto link = static_cast<std::size_t>(c.link);
      contact.object = object_names[object];
      const Eigen::Isometry3d T_object_world = T_world_object[object].inverse();
      if (c.kind == ContactKind::kHandObject) {
        contact.link = hand_link_names[link];
        contact.T_object_link = T_object_world * T_world_link[link];
      } else {
        contact.link = object_names[link];
        contact.T_object_link = T_object_world * T_world_object[link];
      }
      contact.point_world_m = c.point_world_m;
      contact.normal_world = c.normal_world;
      contact.depth_m = c.depth_m;
      contact.method = c.method;
      out.push_back(contact);
    }
  }

  static bool broad_phase_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
    Impl& self = *static_cast<Impl*>(data);
    const Body* ba = static_cast<const Body*>(a->getUserData());
    const Body* bb = static_cast<const Body*>(b->getUserData());
    int link_side = -1;
    int object_side = -1;
    if (self.orient(static_cast<int>(ba - self.bodies.data()),
                    static_cast<int>(bb - self.bodies.data()), link_side, object_side)) {
      self.narrow_phase(link_side, object_side);
    }
    return false;  // never stop early: every pair is wanted
  }
};

CollisionScene::CollisionScene(const model::Model& hand, const std::vector<ObjectSpec>& objects,
                               SceneOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options;
  if (!(options.gjk_tolerance_m > 0.0) || options.max_fcl_contacts_per_pair == 0) {
    throw std::invalid_argument(
        "CollisionScene: gjk_tolerance_m must be > 0 and max_fcl_contacts_per_pair >= 1");
  }
  s.request.num_max_contacts = options.max_fcl_contacts_per_pair;
  s.request.enable_contact = true;
  s.request.gjk_solver_type = fcl::GST_LIBCCD;
  s.request.gjk_tolerance = options.gjk_tolerance_m;

  // Count first so that bodies_ never reallocates once FCL objects point into it.
  std::size_t count = 0;
  for (const model::Link& link : hand.links()) {
    count += link.collisions.size();
  }
  std::unordered_set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& spec = objects[i];
    const std::string which = "object " + std::to_string(i) + " '" + spec.name + "'";
    if (spec.name.empty()) {
      throw CollisionError("object " + std::to_string(i) + ": empty name");
    }
    if (!names.insert(spec.name).second) {
      throw CollisionError(which + ": the name is used by another object");
    }
    if (spec.model == nullptr) {
      throw CollisionError(which + ": no model");
    }
    const model::Model& m = *spec.model;
    if (m.links().size() != 1) {
      throw CollisionError(which + " ('" + m.source() + "'): the model has " +
                           std::to_string(m.links().size()) +
                           " links; an object is one rigid link");
    }
    if (m.root().collisions.empty()) {
      throw CollisionError(which + " ('" + m.source() + "'): link '" + m.root().name +
                           "' has no collision geometry");
    }
    count += m.root().collisions.size();
  }
  s.bodies.reserve(count);

  std::set<std::string> contact_links;
  for (const std::string& name : s.options.contact_links) {
    const int index = hand.link_index(name);
    if (index < 0) {
      throw CollisionError("contact link '" + name + "' is not a link of '" + hand.source() + "'");
    }
    if (hand.links()[static_cast<std::size_t>(index)].collisions.empty()) {
      throw CollisionError("contact link '" + name + "' of '" + hand.source() +
                           "' has no collision element");
    }
    contact_links.insert(name);
  }
  // One note per mesh file, naming every element that uses it (a hand's
  // fingers often share one phalanx mesh).
  struct MeshNote {
    std::string path;
    std::string note;
    std::string owners;
  };
  std::vector<MeshNote> mesh_notes;
  const auto note = [&mesh_notes](const CollisionShape& shape, const std::string& owner) {
    if (shape.load_note().empty()) return;
    const std::string& path = shape.geometry().mesh_path;
    const auto it = std::find_if(mesh_notes.begin(), mesh_notes.end(), [&](const MeshNote& n) {
      return n.path == path && n.note == shape.load_note();
    });
    if (it == mesh_notes.end()) {
      mesh_notes.push_back({path, shape.load_note(), owner});
    } else {
      it->owners += ", " + owner;
    }
  };
  for (const model::Link& link : hand.links()) {
    s.hand_link_names.push_back(link.name);
    if (link.collisions.empty() ||
        (!contact_links.empty() && contact_links.count(link.name) == 0)) {
      continue;
    }
    s.colliding_links.push_back(link.index);
    const std::string owner = "link '" + link.name + "' of '" + hand.source() + "'";
    for (const model::Shape& shape : link.collisions) {
      s.bodies.push_back(Body{CollisionShape::from_model_shape(shape, owner), true, link.index,
                              ObjectRole::kGraspable, nullptr});
      note(s.bodies.back().shape, owner);
    }
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const ObjectSpec& spec = objects[i];
    const model::Model& m = *spec.model;
    s.object_names.push_back(spec.name);
    s.object_roles.push_back(spec.role);
    const std::string owner =
        "object '" + spec.name + "' (link '" + m.root().name + "' of '" + m.source() + "')";
    for (const model::Shape& shape : m.root().collisions) {
      s.bodies.push_back(Body{CollisionShape::from_model_shape(shape, owner), false,
                              static_cast<int>(i), spec.role, nullptr});
      note(s.bodies.back().shape, owner);
    }
  }

  for (const MeshNote& n : mesh_notes) {
    s.load_notes.push_back("mesh '" + n.path + "' (" + n.owners + "): " + n.note);
  }

  s.hand_manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  s.object_manager = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  std::vector<fcl::CollisionObjectd*> hand_objects, scene_objects;
  for (Body& body : s.bodies) {
    body.fcl_object = std::make_unique<PlacedObject>(body.shape.fcl_geometry());
    body.fcl_object->setUserData(&body);
    body.fcl_object->computeAABB();
    (body.on_hand ? hand_objects : scene_objects).push_back(body.fcl_object.get());
  }
  s.hand_manager->registerObjects(hand_objects);
  s.hand_manager->setup();
  s.object_manager->registerObjects(scene_objects);
  s.object_manager->setup();
  s.moved_hand.reserve(hand_objects.size());
  s.moved_objects.reserve(scene_objects.size());

  for (std::size_t a = 0; a < s.bodies.size(); ++a) {
    for (std::size_t b = a + 1; b < s.bodies.size(); ++b) {
      int link_side = -1;
      int object_side = -1;
      if (s.orient(static_cast<int>(a), static_cast<int>(b), link_side, object_side)) {
        s.all_pairs.emplace_back(link_side, object_side);
      }
    }
  }
  s.T_world_link.assign(hand.links().size(), Eigen::Isometry3d::Identity());
  s.T_world_object.assign(objects.size(), Eigen::Isometry3d::Identity());
  // Room for a contact per admissible pair would be too much for large
  // scenes; this covers every hand link touching something, twice.
  s.candidates.reserve(2 * s.bodies.size());
}

CollisionScene::~CollisionScene() = default;
CollisionScene::CollisionScene(CollisionScene&&) noexcept = default;
CollisionScene& CollisionScene::operator=(CollisionScene&&) noexcept = default;

void CollisionScene::update(const kinematics::Workspace& hand,
                            const std::vector<Eigen::Isometry3d>& T_world_object) {
  Impl& s = *impl_;
  if (hand.T_world_link.size() != s.hand_link_names.size()) {
    throw std::invalid_argument(
        "CollisionScene::update: the workspace has " + std::to_string(hand.T_world_link.size()) +
        " link poses, the hand has " + std::to_string(s.hand_link_names.size()) + " links");
  }
  if (T_world_object.size() != s.object_names.size()) {
    throw std::invalid_argument("CollisionScene::update: " + std::to_string(T_world_object.size()) +
                                " object poses for " + std::to_string(s.object_names.size()) +
                                " objects");
  }
  for (const int link : s.colliding_links) {
    if (!hand.T_world_link[static_cast<std::size_t>(link)].matrix().allFinite()) {
      throw std::invalid_argument("CollisionScene::update: pose of hand link '" +
                                  s.hand_link_names[static_cast<std::size_t>(link)] +
                                  "' is not finite");
    }
  }
  for (std::size_t i = 0; i < T_world_object.size(); ++i) {
    if (!T_world_object[i].matrix().allFinite()) {
      throw std::invalid_argument("CollisionScene::update: pose of object '" + s.object_names[i] +
                                  "' is not finite");
    }
  }
  std::copy(hand.T_world_link.begin(), hand.T_world_link.end(), s.T_world_link.begin());
  std::copy(T_world_object.begin(), T_world_object.end(), s.T_world_object.begin());
  s.moved_hand.clear();
  s.moved_objects.clear();
  for (Body& body : s.bodies) {
    const Eigen::Isometry3d& T_world_owner =
        body.on_hand ? s.T_world_link[static_cast<std::size_t>(body.owner)]
                     : s.T_world_object[static_cast<std::size_t>(body.owner)];
    const Eigen::Isometry3d T_world_shape = T_world_owner * body.shape.T_link_shape();
    const fcl::Transform3d& before = body.fcl_object->getTransform();
    if (s.placed && before.matrix() == T_world_shape.matrix()) continue;  // AABB unchanged too
    ++body.pose_version;
    (body.on_hand ? s.moved_hand : s.moved_objects).push_back(body.fcl_object.get());
    body.fcl_object->setTransform(T_world_shape.linear(), T_world_shape.translation());
    Eigen::Vector3d offset;
    const Eigen::Vector3d half = world_half_extents(body.shape, T_world_shape.linear(), offset);
    const Eigen::Vector3d centre = T_world_shape.translation() + offset;
    // The margin keeps rounding from culling a pair that touches.
    const Eigen::Vector3d reach = half + Eigen::Vector3d::Constant(kAabbMarginM);
    body.fcl_object->set_aabb(centre - reach, centre + reach);
  }
  if (s.options.broad_phase == BroadPhase::kDynamicAabbTree) {
    // The first placement refits the whole tree; later ones move only the
    // elements that moved (each is re-inserted with its new box).
    if (!s.placed) {
      s.hand_manager->update();
      s.object_manager->update();
    } else {
      if (!s.moved_hand.empty()) s.hand_manager->update(s.moved_hand);
      if (!s.moved_objects.empty()) s.object_manager->update(s.moved_objects);
    }
  }
  if (!s.placed || !s.moved_objects.empty()) s.objects_moved = true;
  s.placed = true;
}

void CollisionScene::find_contacts(std::vector<Contact>& out) {
  Impl& s = *impl_;
  if (!s.placed) {
    throw std::logic_error("CollisionScene::find_contacts: update() has not been called");
  }
  s.narrow_phase_pairs = 0;
  s.cached_pairs = 0;
  out.clear();
  const bool broad = s.options.broad_phase == BroadPhase::kDynamicAabbTree;
  // Hand-object contacts, every cycle.
  s.candidates.clear();
  if (broad) {
    s.hand_manager->collide(s.object_manager.get(), &s, &Impl::broad_phase_callback);
  } else {
    for (const auto& [link_side, object_side] : s.all_pairs) {
      if (s.bodies[static_cast<std::size_t>(link_side)].on_hand)
        s.narrow_phase(link_side, object_side);
    }
  }
  s.emit(out);
  // Object-support contacts, again only when an object or a support moved.
  if (s.objects_moved) {
    s.candidates.clear();
    if (broad) {
      s.object_manager->collide(&s, &Impl::broad_phase_callback);
    } else {
      for (const auto& [link_side, object_side] : s.all_pairs) {
        if (!s.bodies[static_cast<std::size_t>(link_side)].on_hand) {
          s.narrow_phase(link_side, object_side);
        }
      }
    }
    s.support_contacts.clear();
    s.emit(s.support_contacts);
    s.objects_moved = false;
  } else {
    s.cached_pairs += s.support_contacts.size();
  }
  out.insert(out.end(), s.support_contacts.begin(), s.support_contacts.end());
}

void CollisionScene::find_contacts(ContactSet& out) {
  find_contacts(out.contacts);
  out.links_in_contact.clear();
  int last = -1;
  for (const Contact& c : out.contacts) {
    // Sorted by kind, then link: hand links come first, in model order.
    if (c.kind == ContactKind::kHandObject && c.link_index != last) {
      out.links_in_contact.push_back(c.link);
      last = c.link_index;
    }
  }
}

const std::vector<std::string>& CollisionScene::object_names() const { return impl_->object_names; }
const std::vector<int>& CollisionScene::colliding_hand_links() const {
  return impl_->colliding_links;
}

const std::vector<std::string>& CollisionScene::load_notes() const { return impl_->load_notes; }
std::size_t CollisionScene::num_elements() const { return impl_->bodies.size(); }
std::size_t CollisionScene::last_narrow_phase_pairs() const { return impl_->narrow_phase_pairs; }
std::size_t CollisionScene::last_cached_pairs() const { return impl_->cached_pairs; }

}  // namespace vdr::collision
