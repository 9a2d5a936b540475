// The section 7.2 grasp with the VDR four-finger hand
// (deploy/models/vdr_four_finger_description, a ROS-style description package:
// package:// mesh URIs, collision meshes with open edges, palm base_link, 16
// actuated joints) and its scenario deploy/glove/scenario_cylinder_four_finger.yaml,
// checked against the hand model without any service: the hand as published,
// its glove mapping, forward kinematics of every glove sample at 100 Hz, the
// exact overlap of each fingertip sphere with the cylinder, a clearance bound
// for every other collision element (the open meshes' triangles), the stable
// grasping conditions at the grasp pose (deploy/config/grasp.yaml with the
// description's palm, and force.yaml), and an in-process run of the force and grasp libraries over
// the scenario. The pipeline test (grasp_pipeline_test.cpp) runs the same
// scenario through the services. The design: grasp_pose_design --hand four_finger.

#include <vdr/collision/collision_scene.hpp>
#include <vdr/collision/mesh.hpp>
#include <vdr/core/segment.hpp>
#include <vdr/force/force_model.hpp>
#include <vdr/force/parameters.hpp>
#include <vdr/glove/calibration.hpp>
#include <vdr/glove/glove_model.hpp>
#include <vdr/glove/mapping.hpp>
#include <vdr/glove/scenario_source.hpp>
#include <vdr/grasp/conditions.hpp>
#include <vdr/grasp/grasp_controller.hpp>
#include <vdr/grasp/parameters.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/hand_description.hpp>
#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace vdr {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

const std::string kDeploy = std::string(VDR_SOURCE_DIR) + "/deploy";
const std::string kModels = std::string(VDR_MODELS_DIR);
const std::string kPackage = kModels + "/vdr_four_finger_description";
const std::string kUrdf = kPackage + "/urdf/vdr_four_finger.urdf";
const std::string kDescription = kPackage + "/urdf/vdr_four_finger.hand.yaml";
const std::string kScene = kDeploy + "/scenes/cylinder_on_table_four_finger.yaml";
const std::string kScenario = kDeploy + "/glove/scenario_cylinder_four_finger.yaml";

constexpr double kStepS = 0.01;           // the glove's rate in the deployments, 100 Hz
constexpr double kSampleSpacingM = 1e-3;  // surface samples of non-tip collision elements
// Clearance every non-contact pair must keep, m. Measured on surface samples
// 1 mm apart, so the true clearance is at least kClearanceM - kSampleSpacingM.
constexpr double kClearanceM = 2e-3;
const std::set<std::string> kGraspTips{"index_tip_link", "middle_tip_link", "thumb_tip_link"};

// A finite solid cylinder in the world: centre, unit axis, radius, half length.
struct Cylinder {
  Vector3d centre_world{Vector3d::Zero()};
  Vector3d axis_world{Vector3d::UnitZ()};
  double radius_m{0.0};
  double half_length_m{0.0};
};

// Exact signed distance from p to the solid cylinder (negative inside), m, and
// the unit direction in which it grows fastest: for a fingertip sphere centred
// at p, the contact normal from the object into the sphere.
double signed_distance(const Cylinder& c, const Vector3d& p_world, Vector3d* normal_world) {
  const Vector3d d = p_world - c.centre_world;
  const double along = d.dot(c.axis_world);
  const Vector3d radial = d - along * c.axis_world;
  const double rho = radial.norm();
  const double dr = rho - c.radius_m;
  const double dz = std::abs(along) - c.half_length_m;
  const Vector3d radial_dir = rho > 1e-12 ? Vector3d(radial / rho) : Vector3d::Zero();
  const Vector3d axial_dir = (along >= 0 ? 1.0 : -1.0) * c.axis_world;
  double sd;
  Vector3d n;
  if (dr > 0 && dz > 0) {  // beyond the rim: nearest point on the edge circle
    sd = std::hypot(dr, dz);
    n = (dr * radial_dir + dz * axial_dir) / sd;
  } else if (dr >= dz) {
    sd = dr;
    n = radial_dir;
  } else {
    sd = dz;
    n = axial_dir;
  }
  if (normal_world) *normal_world = n;
  return sd;
}

// Points on triangle abc no farther than `spacing_m` apart along the edges
// from a and along bc: every point of the triangle lies within about
// `spacing_m` of one.
void sample_triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c, double spacing_m,
                     std::vector<Vector3d>& out) {
  const int nu = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing_m)));
  const int nv = std::max(1, static_cast<int>(std::ceil((c - a).norm() / spacing_m)));
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      const double u = static_cast<double>(i) / nu, v = static_cast<double>(j) / nv;
      if (u + v <= 1 + 1e-12) out.push_back(a + u * (b - a) + v * (c - a));
    }
  }
  const int nw = std::max(1, static_cast<int>(std::ceil((c - b).norm() / spacing_m)));
  for (int k = 1; k < nw; ++k) out.push_back(b + (c - b) * (static_cast<double>(k) / nw));
}

// Edges of a triangle soup that belong to one triangle only, vertices welded
// at equal positions: the open edges of a mesh.
int open_edges(const collision::TriangleMesh& soup) {
  std::map<std::array<double, 3>, int> index;
  auto id = [&](const Vector3d& p) {
    return index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(index.size()))
        .first->second;
  };
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : soup.triangles) {
    const int v[3] = {id(soup.vertices_m[t[0]]), id(soup.vertices_m[t[1]]),
                      id(soup.vertices_m[t[2]])};
    for (int e = 0; e < 3; ++e) {
      ++uses[{std::min(v[e], v[(e + 1) % 3]), std::max(v[e], v[(e + 1) % 3])}];
    }
  }
  return static_cast<int>(
      std::count_if(uses.begin(), uses.end(), [](const auto& u) { return u.second == 1; }));
}

constexpr std::array<double, 3> kSpacingsM{5e-3, 2e-3, kSampleSpacingM};

// One collision element of the hand with its surface samples (shape frame).
struct Element {
  int link_index{-1};
  std::string link;
  Isometry3d T_link_shape{Isometry3d::Identity()};
  model::Geometry geometry;
  bool tip{false};  // a fingertip sphere (hand description): contacts are computed exactly
  Vector3d push_axis_link{Vector3d::Zero()};  // tips only
  std::vector<Vector3d> vertices;             // meshes: the triangles' corners, shape frame
  std::array<std::vector<Vector3d>, kSpacingsM.size()> samples;  // empty for tips
  double bounding_radius_m{0.0};  // every point of the element lies within this of its origin
};

std::vector<Element> hand_elements(const model::Model& hand, const model::HandDescription& d) {
  std::vector<Element> out;
  using Kind = model::Geometry::Kind;
  for (const auto& link : hand.links()) {
    const auto tip = std::find_if(d.fingertips.begin(), d.fingertips.end(),
                                  [&](const model::Fingertip& f) { return f.link == link.name; });
    for (const auto& shape : link.collisions) {
      Element e;
      e.link_index = link.index;
      e.link = link.name;
      e.T_link_shape = shape.T_link_shape;
      e.geometry = shape.geometry;
      const auto& g = shape.geometry;
      if (tip != d.fingertips.end()) {
        EXPECT_EQ(g.kind, Kind::kSphere) << link.name << ": a fingertip that is not a sphere";
        e.tip = true;
        e.push_axis_link = tip->push_axis_link;
        e.bounding_radius_m = g.radius_m;
      } else if (g.kind == Kind::kMesh) {
        const collision::TriangleMesh soup = collision::read_mesh_file(g.mesh_path, g.mesh_scale);
        for (const auto& t : soup.triangles) {
          for (int k = 0; k < 3; ++k) {
            e.vertices.push_back(soup.vertices_m[t[k]]);
            e.bounding_radius_m = std::max(e.bounding_radius_m, soup.vertices_m[t[k]].norm());
          }
          for (std::size_t i = 0; i < kSpacingsM.size(); ++i) {
            sample_triangle(soup.vertices_m[t[0]], soup.vertices_m[t[1]], soup.vertices_m[t[2]],
                            kSpacingsM[i], e.samples[i]);
          }
        }
      } else {
        ADD_FAILURE() << link.name << ": a collision primitive where the hand has meshes";
      }
      out.push_back(std::move(e));
    }
  }
  return out;
}

// Clearance of a non-tip element placed at T_world_shape from `c`, m: a lower
// bound as soon as one reaches `enough_m` (the bounding sphere, then the
// samples 5 mm and 2 mm apart less their spacing), else the minimum over the
// samples 1 mm apart.
double element_clearance_m(const Element& e, const Isometry3d& T_world_shape, const Cylinder& c,
                           double enough_m) {
  const double sphere_bound =
      signed_distance(c, T_world_shape.translation(), nullptr) - e.bounding_radius_m;
  if (sphere_bound >= enough_m) return sphere_bound;
  double d = sphere_bound;
  for (std::size_t level = 0; level < kSpacingsM.size(); ++level) {
    d = std::numeric_limits<double>::infinity();
    for (const Vector3d& p : e.samples[level]) {
      d = std::min(d, signed_distance(c, T_world_shape * p, nullptr));
    }
    if (level + 1 < kSpacingsM.size() && d - kSpacingsM[level] >= enough_m) {
      return d - kSpacingsM[level];
    }
  }
  return d;
}

// A fingertip sphere overlapping the cylinder, as the collision stage reports
// it and as the force stage turns it into a force.
struct TipContact {
  std::string link;
  double depth_m{0.0};
  Vector3d point_world{Vector3d::Zero()};   // middle of the overlap
  Vector3d normal_world{Vector3d::Zero()};  // from the object into the tip
  Vector3d centre_world{Vector3d::Zero()};  // of the tip sphere
  Vector3d push_axis_link{Vector3d::Zero()};
  double theta_rad{0.0};  // between the pushing axis and the inward normal
  Isometry3d T_object_link{Isometry3d::Identity()};
};

// The grasp parameters' base as vdr-grasp makes it: the palm from the hand
// description (the shipped grasp.yaml names none).
grasp::Parameters palm_of(const model::HandDescription& d) {
  grasp::Parameters p;
  p.palm_link = d.palm;
  return p;
}

class Rig {
 public:
  Rig()
      : scene_(scene::load_scene(kScene, kModels)),
        hand_(model::Model::from_urdf_file(scene_.hand_model_path)),
        description_(model::find_hand_description(hand_)),
        object_urdf_(model::Model::from_urdf_file(scene_.objects.at(0).model_path)),
        ws_(hand_),
        elements_(hand_elements(hand_, description_)),
        force_(force::load_parameters(kDeploy + "/config/force.yaml")),
        grasp_(grasp::load_parameters(kDeploy + "/config/grasp.yaml", palm_of(description_))) {
    const scene::Body& body = scene_.objects.at(0);
    T_world_object0_ = body.T_world_body;
    const auto& shape = object_urdf_.root().collisions.at(0);
    EXPECT_EQ(shape.geometry.kind, model::Geometry::Kind::kCylinder);
    object_.name = body.name;
    object_.mass_kg = body.mass_kg > 0 ? body.mass_kg : object_urdf_.total_mass_kg();
    object_.shape = grasp::ObjectShape::kCylinder;
    object_.radius_m = shape.geometry.radius_m;
    object_.half_length_m = 0.5 * shape.geometry.length_m;
    object_.axis_object = shape.T_link_shape.linear() * Vector3d::UnitZ();
    object_.centre_object = shape.T_link_shape.translation();
    palm_ = hand_.link_index(description_.palm);
  }

  const model::HandDescription& description() const { return description_; }
  const model::Model& hand() const { return hand_; }
  const grasp::ObjectModel& object() const { return object_; }
  const Isometry3d& T_world_object0() const { return T_world_object0_; }
  const force::Parameters& force_parameters() const { return force_; }
  const grasp::Parameters& grasp_parameters() const { return grasp_; }
  const std::vector<Element>& elements() const { return elements_; }
  const kinematics::Workspace& workspace() const { return ws_; }

  Cylinder cylinder_at(const Isometry3d& T_world_object) const {
    return {T_world_object * object_.centre_object, T_world_object.linear() * object_.axis_object,
            object_.radius_m, object_.half_length_m};
  }

  // Forward kinematics of one glove sample, with the kinematics service's
  // clamping into the joint limits. Returns T_world_palm.
  Isometry3d pose(const glove::GloveSample& s) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(hand_.num_positions());
    hand_.clamp(q);
    for (const auto& j : s.joints) {
      const auto& joint = hand_.joint(j.joint);
      EXPECT_GE(joint.q_index, 0) << j.joint << " is not an actuated joint";
      EXPECT_GE(j.position_rad, joint.lower) << j.joint << " below its limit at t = " << s.time_s;
      EXPECT_LE(j.position_rad, joint.upper) << j.joint << " above its limit at t = " << s.time_s;
      q[joint.q_index] = j.position_rad;
    }
    EXPECT_EQ(s.joints.size(), static_cast<std::size_t>(hand_.num_positions()))
        << "the scenario sets every actuated joint";
    kinematics::forward_kinematics(hand_, s.T_world_wrist, q, ws_);
    return ws_.T_world_link[static_cast<std::size_t>(palm_)];
  }

  Isometry3d T_world_shape(const Element& e) const {
    return ws_.T_world_link[static_cast<std::size_t>(e.link_index)] * e.T_link_shape;
  }

  // The overlap of every fingertip sphere with `c` (after pose()).
  std::vector<TipContact> tip_contacts(const Cylinder& c, const Isometry3d& T_world_object) const {
    std::vector<TipContact> out;
    for (const auto& e : elements_) {
      if (!e.tip) continue;
      TipContact t;
      t.link = e.link;
      const Isometry3d T_world_tip = ws_.T_world_link[static_cast<std::size_t>(e.link_index)];
      t.centre_world = T_world_shape(e).translation();
      const double sd = signed_distance(c, t.centre_world, &t.normal_world);
      t.depth_m = e.geometry.radius_m - sd;
      if (t.depth_m < 0) continue;
      t.point_world = t.centre_world - (sd + 0.5 * t.depth_m) * t.normal_world;
      t.push_axis_link = e.push_axis_link;
      const Vector3d axis_world = T_world_tip.linear() * e.push_axis_link;
      t.theta_rad =
          std::atan2(t.normal_world.cross(axis_world).norm(), -t.normal_world.dot(axis_world));
      t.T_object_link = T_world_object.inverse() * T_world_tip;
      out.push_back(t);
    }
    return out;
  }

  // Smallest clearance from `c` of the elements of the links `only` (all
  // links when empty), tips too with `with_tips`; the link that sets it.
  double clearance_m(const Cylinder& c, bool with_tips, std::string* link, double enough_m,
                     const std::set<std::string>& only = {}) const {
    double worst = std::numeric_limits<double>::infinity();
    for (const auto& e : elements_) {
      if (e.tip && !with_tips) continue;
      if (!only.empty() && only.count(e.link) == 0) continue;
      const Isometry3d T = T_world_shape(e);
      const double d = e.tip ? signed_distance(c, T.translation(), nullptr) - e.geometry.radius_m
                             : element_clearance_m(e, T, c, enough_m);
      if (d < worst) {
        worst = d;
        if (link) *link = e.link;
      }
    }
    return worst;
  }

  // Lowest point of the hand in the world, m (exact: a mesh's lowest point is
  // a vertex).
  double hand_lowest_z_m() const {
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& e : elements_) {
      const Isometry3d T = T_world_shape(e);
      if (e.tip) lowest = std::min(lowest, T.translation().z() - e.geometry.radius_m);
      for (const auto& v : e.vertices) lowest = std::min(lowest, (T * v).z());
    }
    return lowest;
  }

  // The contacts as the grasp service receives them from the force stage, for
  // a static grasp (f = k x).
  std::vector<grasp::ContactInput> static_inputs(const std::vector<TipContact>& tips,
                                                 double mu) const {
    std::vector<grasp::ContactInput> out;
    for (const auto& t : tips) {
      grasp::ContactInput c;
      c.link = t.link;
      c.object = object_.name;
      c.point_world = t.point_world;
      c.normal_world = t.normal_world;
      c.normal_force_n = force_.stiffness_n_per_m * t.depth_m;
      c.theta_rad = t.theta_rad;
      c.total_force_n = c.normal_force_n / std::cos(t.theta_rad);
      c.mu = mu;
      c.cone_satisfied = std::tan(t.theta_rad) <= mu;
      out.push_back(c);
    }
    return out;
  }

 private:
  scene::Scene scene_;
  model::Model hand_;
  model::HandDescription description_;  // the file beside the URDF
  model::Model object_urdf_;
  kinematics::Workspace ws_;  // written by pose()
  std::vector<Element> elements_;
  force::Parameters force_;
  grasp::Parameters grasp_;
  grasp::ObjectModel object_;
  Isometry3d T_world_object0_{Isometry3d::Identity()};
  int palm_{-1};
};

double first_start_s(const glove::ScenarioSource& source, core::Segment s) {
  for (const auto& seg : source.segments()) {
    if (seg.segment == s) return seg.start_s;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

double last_end_s(const glove::ScenarioSource& source, core::Segment s) {
  double end = std::numeric_limits<double>::quiet_NaN();
  for (const auto& seg : source.segments()) {
    if (seg.segment == s) end = seg.start_s + seg.duration_s;
  }
  return end;
}

std::vector<double> sample_times(const glove::ScenarioSource& source) {
  std::vector<double> out;
  for (int k = 0; k * kStepS <= source.duration_s() + 1e-9; ++k) out.push_back(k * kStepS);
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// --- The hand as published ------------------------------------------------

TEST(FourFingerHand, LoadsAsARosDescriptionPackage) {
  Rig rig;
  const model::Model& hand = rig.hand();
  EXPECT_EQ(hand.root().name, "base_link");
  EXPECT_FALSE(rig.description().derived);
  EXPECT_EQ(rig.description().source, kDescription);
  EXPECT_EQ(rig.description().palm, "base_link");
  EXPECT_EQ(hand.link_index("palm"), -1);
  EXPECT_EQ(hand.num_positions(), 16);
  EXPECT_TRUE(hand.mimic_joints().empty());
  for (const char* finger : {"index", "middle", "ring"}) {
    for (const char* j : {"abduction", "mcp", "pip", "dip"}) {
      const auto& joint = hand.joint(std::string(finger) + "_" + j + "_joint");
      EXPECT_GE(joint.q_index, 0) << joint.name << " is actuated";
    }
  }
  // Fingertips by the description, none by a name rule.
  ASSERT_EQ(rig.description().fingertips.size(), 4u);
  for (const auto& f : rig.description().fingertips) {
    EXPECT_NE(f.link.substr(f.link.size() - 4), "_tip") << f.link;
    EXPECT_NEAR(f.push_axis_link.norm(), 1.0, 1e-12) << f.link;
    const auto& link = hand.link(f.link);
    EXPECT_TRUE(link.child_links.empty()) << f.link;
    ASSERT_EQ(link.collisions.size(), 1u) << f.link;
    EXPECT_EQ(link.collisions[0].geometry.kind, model::Geometry::Kind::kSphere) << f.link;
  }
  // Every mesh by package:// URI, in visuals and collisions alike.
  const std::string urdf = read_text(kUrdf);
  const std::string prefix = "package://vdr_four_finger_description/meshes/";
  std::size_t meshes = 0, package_uris = 0;
  for (std::size_t at = urdf.find("<mesh "); at != std::string::npos;
       at = urdf.find("<mesh ", at + 1)) {
    ++meshes;
    if (urdf.compare(urdf.find("filename=\"", at) + 10, prefix.size(), prefix) == 0) {
      ++package_uris;
    }
  }
  EXPECT_EQ(meshes, 30u);  // 13 collision, 17 visual
  EXPECT_EQ(package_uris, meshes);
  // The collision meshes of palm and phalanges are open, as CAD exports are.
  std::set<std::string> contact_links;
  for (const auto& link : hand.links()) {
    if (!link.collisions.empty()) contact_links.insert(link.name);
    for (const auto& shape : link.collisions) {
      if (shape.geometry.kind != model::Geometry::Kind::kMesh) continue;
      const int open = open_edges(collision::read_mesh_file(shape.geometry.mesh_path));
      EXPECT_GE(open, 24) << link.name << ": " << shape.geometry.mesh_path;
      std::cout << link.name << ": " << std::filesystem::path(shape.geometry.mesh_path).filename()
                << ", " << open << " open edges\n";
    }
  }
  EXPECT_EQ(std::set<std::string>(rig.description().contact_links.begin(),
                                  rig.description().contact_links.end()),
            contact_links);
}

// The example glove drives all 16 joints; each DIP from its finger's PIP channel.
TEST(FourFingerHand, GloveMappingDrivesEveryJoint) {
  Rig rig;
  const glove::Mapping mapping = glove::Mapping::from_yaml_file(rig.description().glove_mapping);
  const glove::GloveModel model(
      glove::Calibration::from_yaml_file(kDeploy + "/glove/calibration.yaml"), mapping);
  std::set<std::string> driven;
  for (const auto& ch : mapping.channels()) {
    for (const auto& t : ch.targets) {
      EXPECT_GE(rig.hand().joint(t.joint).q_index, 0) << t.joint;
      driven.insert(t.joint);
      if (t.joint.find("_dip_joint") != std::string::npos) {
        EXPECT_EQ(ch.channel, t.joint.substr(0, t.joint.find('_')) + "_pip") << t.joint;
        EXPECT_DOUBLE_EQ(t.scale, 0.8) << t.joint;
      }
    }
  }
  EXPECT_EQ(driven.size(), 16u);
}

// --- The grasp pose -------------------------------------------------------

struct GraspPose {
  double time_s{0.0};
  Isometry3d T_world_palm{Isometry3d::Identity()};
  std::vector<TipContact> tips;
};

// The glove sample where the first translate segment starts: the hand has
// closed and held still.
GraspPose grasp_pose(Rig& rig) {
  auto source = glove::ScenarioSource::from_yaml_file(kScenario);
  GraspPose out;
  out.time_s = first_start_s(source, core::Segment::kTranslate);
  EXPECT_TRUE(std::isfinite(out.time_s)) << kScenario << ": no translate segment";
  out.T_world_palm = rig.pose(*source.sample_at(out.time_s));
  out.tips = rig.tip_contacts(rig.cylinder_at(rig.T_world_object0()), rig.T_world_object0());
  return out;
}

std::map<std::string, const TipContact*> by_link(const std::vector<TipContact>& tips) {
  std::map<std::string, const TipContact*> out;
  for (const auto& t : tips) out[t.link] = &t;
  return out;
}
std::map<std::string, const TipContact*> by_link(std::vector<TipContact>&&) = delete;

TEST(FourFingerGeometry, GraspPoseTouchesWithExactlyTheThumbIndexAndMiddleTips) {
  Rig rig;
  const GraspPose g = grasp_pose(rig);
  const auto tips = by_link(g.tips);
  ASSERT_EQ(tips.size(), 3u) << "exactly three fingertips must touch";
  const Vector3d axis = rig.T_world_object0().linear() * rig.object().axis_object;
  for (const auto& name : kGraspTips) {
    ASSERT_EQ(tips.count(name), 1u) << name << " does not touch the cylinder";
    const TipContact& t = *tips.at(name);
    EXPECT_GE(t.depth_m, 0.5e-3) << name;
    EXPECT_LE(t.depth_m, 1.5e-3) << name;
    EXPECT_LE(std::tan(t.theta_rad), 0.45) << name;  // inside the cone tan(theta) <= 0.55
    const double along =
        (t.centre_world - rig.T_world_object0() * rig.object().centre_object).dot(axis);
    EXPECT_LE(std::abs(along), rig.object().half_length_m - 0.012) << name;
    std::cout << std::fixed << std::setprecision(4) << name << ": depth " << t.depth_m * 1e3
              << " mm, f = k x " << rig.force_parameters().stiffness_n_per_m * t.depth_m
              << " N, theta " << t.theta_rad * 180 / M_PI << " deg (push axis "
              << t.push_axis_link.transpose() << "), height on the axis " << along * 1e3
              << " mm, azimuth " << std::atan2(t.normal_world.y(), t.normal_world.x()) * 180 / M_PI
              << " deg\n";
  }
  const double stack_m =
      (tips.at("index_tip_link")->centre_world - tips.at("middle_tip_link")->centre_world)
          .dot(axis);
  EXPECT_GE(std::abs(stack_m), 0.012);
  std::string closest;
  const double clearance =
      rig.clearance_m(rig.cylinder_at(rig.T_world_object0()), false, &closest, 0.01);
  EXPECT_GE(clearance, kClearanceM) << "closest non-tip element: " << closest;
  std::cout << "closest other element: " << closest << ", " << clearance * 1e3 << " mm\n";
  const double ring = rig.clearance_m(
      rig.cylinder_at(rig.T_world_object0()), true, nullptr, 0.02,
      {"ring_proximal_link", "ring_middle_link", "ring_distal_link", "ring_tip_link"});
  std::cout << "ring finger: " << ring * 1e3 << " mm or more from the cylinder\n";
  EXPECT_GE(rig.hand_lowest_z_m(), kClearanceM) << "the hand must stay above the table";
}

TEST(FourFingerGeometry, GraspPoseMeetsTheStableGraspConditionsWithMargin) {
  Rig rig;
  const GraspPose g = grasp_pose(rig);
  ASSERT_EQ(g.tips.size(), 3u);
  const grasp::Parameters& p = rig.grasp_parameters();
  EXPECT_EQ(p.palm_link, rig.description().palm);
  grasp::ConditionEvaluator dut(p, rig.object());
  const auto inputs = rig.static_inputs(g.tips, rig.force_parameters().mu);
  const grasp::ConditionReport& r = dut.evaluate(inputs, rig.T_world_object0());
  EXPECT_TRUE(r.all_satisfied);
  for (std::size_t i = 0; i < r.gate_count; ++i) {
    EXPECT_GE(r.gates[i].margin, r.gates[i].hysteresis) << r.gates[i].name;
  }
  EXPECT_EQ(r.plane.contact_count, 3);
  EXPECT_GE(r.plane.plane_margin_m, 0.5 * p.plane_tolerance_m);
  EXPECT_GE(r.plane.spread_margin_rad, 15.0 * M_PI / 180);
  EXPECT_GE(r.balance.capacity_n, 3.0 * rig.object().mass_kg * p.gravity_mps2);
  EXPECT_GE(r.friction.margin, 0.3);
  EXPECT_TRUE(r.quality.force_closure);
  std::cout << std::setprecision(4) << "(a) plane distance " << r.plane.max_distance_m * 1e3
            << " mm (tolerance " << p.plane_tolerance_m * 1e3 << "), spread "
            << r.plane.spread_rad * 180 / M_PI << " deg (min " << p.min_spread_rad * 180 / M_PI
            << "); (b) capacity " << r.balance.capacity_n << " N for a weight of "
            << rig.object().mass_kg * p.gravity_mps2 << " N, sum F " << r.balance.sum_total_force_n
            << " N; (c) margin " << r.friction.margin << " (" << r.friction.worst_link
            << "); epsilon " << r.quality.epsilon << "\n";
}

// The lift runs along the cylinder's axis, the carry along the normal of the
// contacts' plane: the tips keep their overlap whatever the lag of the object
// pose in the collision stage.
TEST(FourFingerGeometry, LiftRunsAlongTheAxisAndCarryAlongTheContactPlaneNormal) {
  Rig rig;
  const GraspPose g = grasp_pose(rig);
  grasp::ConditionEvaluator evaluator(rig.grasp_parameters(), rig.object());
  const auto& report = evaluator.evaluate(rig.static_inputs(g.tips, rig.force_parameters().mu),
                                          rig.T_world_object0());
  const Vector3d axis = rig.T_world_object0().linear() * rig.object().axis_object;
  auto source = glove::ScenarioSource::from_yaml_file(kScenario);
  Vector3d previous = source.sample_at(g.time_s)->T_world_wrist.translation();
  int lifts = 0, carries = 0;
  for (const auto& seg : source.segments()) {
    if (seg.start_s < g.time_s || seg.segment != core::Segment::kTranslate) continue;
    const Vector3d move = seg.end.position_m - previous;
    previous = seg.end.position_m;
    ASSERT_GT(move.norm(), 0.0);
    const double along_axis = std::abs(move.normalized().dot(axis));
    const double along_normal = std::abs(move.normalized().dot(report.plane.plane_normal_world));
    EXPECT_TRUE(along_axis > 1 - 1e-9 || along_normal > 0.99)
        << "translate segment at " << seg.start_s << " s: " << along_axis << " along the axis, "
        << along_normal << " along the plane normal";
    if (along_axis > 1 - 1e-9) ++lifts;
    if (along_normal > 0.99) ++carries;
  }
  EXPECT_EQ(lifts, 1);
  EXPECT_EQ(carries, 1);
}

// At every glove sample: nothing but the three grasp tips comes within 2 mm
// of the cylinder, and they only while grasping; the hand stays above the
// table; while held, the tips keep their overlap exactly and the rest its
// clearance; once released, nothing reaches into the column the cylinder
// stands in; the palm passes the grasp service's approach and place guards.
TEST(FourFingerGeometry, OnlyTheGraspTipsTouchAndOnlyWhileGrasping) {
  Rig rig;
  auto source = glove::ScenarioSource::from_yaml_file(kScenario);
  const double t_grasp = first_start_s(source, core::Segment::kGrasp);
  const double t_attach = first_start_s(source, core::Segment::kTranslate);
  const double t_release = first_start_s(source, core::Segment::kRelease);
  const double t_release_end = last_end_s(source, core::Segment::kRelease);
  const double t_approach = first_start_s(source, core::Segment::kApproach);
  ASSERT_TRUE(std::isfinite(t_grasp) && std::isfinite(t_attach) && std::isfinite(t_release));
  const grasp::Parameters& p = rig.grasp_parameters();
  const Isometry3d T_world_palm_grasp = rig.pose(*source.sample_at(t_attach));
  const auto grasp_tips =
      rig.tip_contacts(rig.cylinder_at(rig.T_world_object0()), rig.T_world_object0());
  ASSERT_EQ(grasp_tips.size(), 3u);
  const Isometry3d T_palm_object = T_world_palm_grasp.inverse() * rig.T_world_object0();
  const Isometry3d T_world_object_release = rig.pose(*source.sample_at(t_release)) * T_palm_object;
  const Cylinder at_release = rig.cylinder_at(T_world_object_release);
  ASSERT_NEAR(std::abs(at_release.axis_world.z()), 1.0, 1e-9);

  const std::set<std::string> ring{"ring_proximal_link", "ring_middle_link", "ring_distal_link",
                                   "ring_tip_link"};
  constexpr double kRingClearanceM = 0.01;
  double ring_m = std::numeric_limits<double>::infinity();
  double max_gap_m = 0.0, min_palm_distance_m = std::numeric_limits<double>::infinity();
  double palm_distance_end_of_move_m = 0.0;
  for (const double t : sample_times(source)) {
    const auto sample = source.sample_at(t);
    ASSERT_TRUE(sample.has_value());
    const Isometry3d T_world_palm = rig.pose(*sample);
    EXPECT_GE(rig.hand_lowest_z_m(), kClearanceM) << "hand below the table guard at t = " << t;
    const bool held = t >= t_attach && t < t_release;
    const Isometry3d T_world_object =
        held ? Isometry3d(T_world_palm * T_palm_object)
             : (t >= t_release ? T_world_object_release : rig.T_world_object0());
    const Cylinder cyl = rig.cylinder_at(T_world_object);
    std::string link;
    const double r = rig.clearance_m(cyl, true, nullptr, kRingClearanceM + 0.005, ring);
    EXPECT_GE(r, kRingClearanceM) << "ring finger at t = " << t;
    ring_m = std::min(ring_m, r);
    const double palm_distance =
        grasp::distance_to_solid_m(rig.object(), T_world_object, T_world_palm.translation());
    if (t < t_approach + 1e-9) palm_distance_end_of_move_m = palm_distance;
    if (t < t_grasp) {
      min_palm_distance_m = std::min(min_palm_distance_m, palm_distance);
      EXPECT_GE(rig.clearance_m(cyl, true, &link, kClearanceM), kClearanceM)
          << link << " before the grasp, t = " << t;
      continue;
    }
    if (held) {
      const auto tip_list = rig.tip_contacts(cyl, T_world_object);
      const auto tips = by_link(tip_list);
      ASSERT_EQ(tips.size(), 3u) << "t = " << t;
      for (const auto& gt : grasp_tips) {
        ASSERT_EQ(tips.count(gt.link), 1u) << gt.link << " t = " << t;
        EXPECT_NEAR(tips.at(gt.link)->depth_m, gt.depth_m, 1e-9) << gt.link << " t = " << t;
      }
      EXPECT_GE(rig.clearance_m(cyl, false, &link, kClearanceM), kClearanceM)
          << link << " t = " << t;
      const double gap = cyl.centre_world.z() - cyl.half_length_m;
      EXPECT_GE(gap, -1e-9) << "the held cylinder goes into the table at t = " << t;
      max_gap_m = std::max(max_gap_m, gap);
      continue;
    }
    // Closing, then opening after the put-down: tips only, never deeper than
    // 1.5 mm, the rest clear; once open, nothing at all.
    for (const auto& tip : rig.tip_contacts(cyl, T_world_object)) {
      EXPECT_LE(tip.depth_m, 1.5e-3) << tip.link << " t = " << t;
      EXPECT_EQ(kGraspTips.count(tip.link), 1u) << tip.link << " t = " << t;
    }
    EXPECT_GE(rig.clearance_m(cyl, false, &link, kClearanceM), kClearanceM) << link << " t = " << t;
    if (t >= t_release_end - 1e-9) {
      EXPECT_GE(rig.clearance_m(cyl, true, &link, kClearanceM), kClearanceM)
          << link << " after the hand opened, t = " << t;
    }
  }
  std::cout << "ring finger: more than " << ring_m * 1e3 << " mm from the cylinder all along\n";
  EXPECT_GT(palm_distance_end_of_move_m, p.approach_distance_m);
  EXPECT_LT(min_palm_distance_m, p.approach_distance_m);
  EXPECT_GE(max_gap_m, p.place_distance_m + p.place_exit_margin_m + 3e-3);
  // Put down 10 cm along +x, upright, on the table.
  const Vector3d moved = T_world_object_release.translation() - rig.T_world_object0().translation();
  EXPECT_LT((moved - Vector3d(0.10, 0, 0)).norm(), 1e-9) << moved.transpose();
}

// The collision library (what vdr-collision runs) builds the hand with its
// open meshes, says so once per mesh file, and at the grasp pose finds exactly the
// designed tip contacts (sphere against cylinder: exact), and nothing else;
// while the hand closes, no mesh link ever touches the cylinder.
TEST(FourFingerGeometry, CollisionLibraryFindsTheDesignedContacts) {
  Rig rig;
  const model::Model cylinder = model::Model::from_urdf_file(kModels + "/cylinder.urdf");
  const model::Model table = model::Model::from_urdf_file(kModels + "/table.urdf");
  collision::SceneOptions options;
  options.contact_links = rig.description().contact_links;
  collision::CollisionScene dut(rig.hand(),
                                {{"cylinder", &cylinder, collision::ObjectRole::kGraspable},
                                 {"table", &table, collision::ObjectRole::kSupport}},
                                options);
  if (!dut.load_notes().empty())
    std::cout << "first of the load notes: " << dut.load_notes()[0] << "\n";
  // One note per open mesh file (seven), naming every element that uses it.
  EXPECT_EQ(dut.load_notes().size(), 7u);
  const Isometry3d T_world_table = Isometry3d::Identity();
  collision::ContactSet found;
  auto source = glove::ScenarioSource::from_yaml_file(kScenario);
  const double t_attach = first_start_s(source, core::Segment::kTranslate);
  for (const double t : sample_times(source)) {
    if (t > t_attach + 1e-9) break;
    rig.pose(*source.sample_at(t));
    const auto expected_tips =
        rig.tip_contacts(rig.cylinder_at(rig.T_world_object0()), rig.T_world_object0());
    const auto expected = by_link(expected_tips);
    dut.update(rig.workspace(), {rig.T_world_object0(), T_world_table});
    dut.find_contacts(found);
    int hand_contacts = 0;
    for (const auto& c : found.contacts) {
      if (c.kind == collision::ContactKind::kObjectSupport) continue;
      ++hand_contacts;
      EXPECT_EQ(c.object, "cylinder") << c.link << " touches " << c.object << " at t = " << t;
      const auto it = expected.find(std::string(c.link));
      ASSERT_NE(it, expected.end()) << "unexpected contact of " << c.link << " at t = " << t;
      EXPECT_NEAR(c.depth_m, it->second->depth_m, 1e-9) << c.link << " t = " << t;
      EXPECT_LT((c.normal_world - it->second->normal_world).norm(), 1e-9) << c.link;
      EXPECT_LT((c.point_world_m - it->second->point_world).norm(), 1e-9) << c.link;
    }
    EXPECT_EQ(hand_contacts, static_cast<int>(expected.size())) << "t = " << t;
    if (t > t_attach - 1e-9) {
      EXPECT_EQ(hand_contacts, 3);
      for (const auto& c : found.contacts) {
        if (c.kind != collision::ContactKind::kObjectSupport) {
          std::cout << c.link << ": depth " << c.depth_m * 1e3 << " mm (collision library)\n";
        }
      }
    }
  }
}

// --- In-process run of the force and grasp libraries ----------------------

// The analytic contacts at 100 Hz through the force and grasp libraries, the
// object fed back one cycle late as the pipeline does (attached: the palm of
// this cycle times the frozen T_parent_object), each tip pushing along the
// axis the hand description gives it.
TEST(FourFingerSimulation, CylinderIsGraspedCarriedAndPutDown) {
  Rig rig;
  auto source = glove::ScenarioSource::from_yaml_file(kScenario);
  force::ForceModel forces(rig.force_parameters());
  grasp::GraspController dut(rig.grasp_parameters(), rig.object(), rig.T_world_object0());
  grasp::ObjectState fed_back;
  fed_back.T_world_object = rig.T_world_object0();
  fed_back.T_parent_object = rig.T_world_object0();
  std::vector<force::ContactSample> samples;
  std::vector<force::ContactForceResult> results;
  std::vector<grasp::ContactInput> inputs;
  std::vector<core::Segment> segments;
  int attached = 0, detached = 0;
  std::set<std::string> links_while_attached;
  grasp::ObjectState last;
  const double t0_s = 1000.0;
  for (const double t : sample_times(source)) {
    const Isometry3d T_world_palm = rig.pose(*source.sample_at(t));
    const Isometry3d T_world_object = fed_back.attached
                                          ? Isometry3d(T_world_palm * fed_back.T_parent_object)
                                          : fed_back.T_world_object;
    const auto tips = rig.tip_contacts(rig.cylinder_at(T_world_object), T_world_object);
    samples.clear();
    for (const auto& tip : tips) {
      force::ContactSample s;
      s.link = tip.link;
      s.object = rig.object().name;
      s.time_s = t0_s + t;
      s.exact_depth_m = tip.depth_m;
      s.T_object_link = tip.T_object_link;
      s.normal_object = T_world_object.linear().transpose() * tip.normal_world;
      s.pushing_axis_link = tip.push_axis_link;
      s.object_surface_distance_m = rig.object().radius_m;
      samples.push_back(s);
    }
    ASSERT_TRUE(forces.update(t0_s + t, samples, results));
    inputs.clear();
    for (std::size_t i = 0; i < results.size(); ++i) {
      grasp::ContactInput c;
      c.link = tips[i].link;
      c.object = rig.object().name;
      c.point_world = tips[i].point_world;
      c.normal_world = tips[i].normal_world;
      c.normal_force_n = results[i].normal_force_n;
      c.total_force_n = results[i].total_force_n;
      c.theta_rad = results[i].theta_rad;
      c.mu = results[i].mu;
      c.cone_satisfied = results[i].cone_satisfied;
      inputs.push_back(c);
    }
    const grasp::GraspOutput& o = dut.update(t0_s + t, inputs, T_world_palm, {0.0});
    for (const auto& e : o.events) {
      if (e.kind != grasp::EventKind::kObjectResting) segments.push_back(e.to);
      if (e.kind == grasp::EventKind::kAttached) ++attached;
      if (e.kind == grasp::EventKind::kDetached) ++detached;
    }
    if (o.attached) {
      EXPECT_EQ(o.object.parent, "base_link");
      for (const auto& c : inputs) {
        if (c.normal_force_n > rig.grasp_parameters().min_contact_force_n) {
          links_while_attached.insert(c.link);
        }
      }
    }
    fed_back = o.object;
    last = o.object;
  }
  using core::Segment;
  EXPECT_EQ(segments, (std::vector<Segment>{Segment::kMove, Segment::kApproach, Segment::kGrasp,
                                            Segment::kTranslate, Segment::kPlace, Segment::kRelease,
                                            Segment::kMove}));
  EXPECT_EQ(attached, 1);
  EXPECT_EQ(detached, 1);
  EXPECT_EQ(links_while_attached, kGraspTips);
  const Vector3d moved = last.T_world_object.translation() - rig.T_world_object0().translation();
  EXPECT_LT((moved - Vector3d(0.10, 0, 0)).norm(), 1e-9) << moved.transpose();
  EXPECT_TRUE(last.resting);
  EXPECT_FALSE(last.attached);
  EXPECT_EQ(last.parent, "world");
}

}  // namespace
}  // namespace vdr
