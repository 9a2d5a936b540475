// The paper's section 7.2 scenarios (deploy/glove/scenario_cylinder*.yaml)
// checked against the hand model without any service: forward kinematics of
// every glove sample at the glove's 100 Hz, the exact overlap of each fingertip
// sphere with the cylinder, a clearance bound for every other collision
// element, the stable grasping conditions of the grasp library at the grasp
// pose, and an in-process run of the force and grasp libraries over the whole
// scenario. This is the design check of the scenarios; the multi-process test
// (grasp_pipeline_test.cpp) runs the same scenarios through the services.

#include <vdr/collision/collision_scene.hpp>
#include <vdr/core/segment.hpp>
#include <vdr/force/force_model.hpp>
#include <vdr/force/parameters.hpp>
#include <vdr/glove/scenario_source.hpp>
#include <vdr/grasp/conditions.hpp>
#include <vdr/grasp/grasp_controller.hpp>
#include <vdr/grasp/parameters.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>
#include <vdr/scene/scene.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../../unit/grasp/output_compare.hpp"

namespace vdr {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

const std::string kDeploy = std::string(VDR_SOURCE_DIR) + "/deploy";
const std::string kModels = std::string(VDR_MODELS_DIR);
const std::string kScenarioMain = kDeploy + "/glove/scenario_cylinder.yaml";
const std::string kScenarioSlip = kDeploy + "/glove/scenario_cylinder_slip.yaml";
const std::string kScenarioDrop = kDeploy + "/glove/scenario_cylinder_drop.yaml";

constexpr double kStepS = 0.01;           // the glove's rate in the deployments, 100 Hz
constexpr double kSampleSpacingM = 1e-3;  // surface samples of non-tip collision elements
// Clearance every non-contact pair must keep, m. Measured on surface samples
// 1 mm apart, so the true clearance is at least kClearanceM - kSampleSpacingM.
constexpr double kClearanceM = 2e-3;
constexpr double kLowMu = 0.05;  // the negative case of the pipeline test
const std::vector<std::string> kGraspTips{"thumb_tip", "index_tip", "middle_tip"};

bool is_tip(const std::string& link) {
  return link.size() > 4 && link.compare(link.size() - 4, 4, "_tip") == 0;
}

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

// Points on the surface of a cylinder (axis z, centred) or box primitive,
// shape frame, no farther than `spacing_m` from every surface point.
using Point = std::array<double, 3>;  // plain numbers for the inner loops (debug builds)

std::vector<Point> surface_samples(const model::Geometry& g, double spacing_m) {
  std::vector<Point> out;
  using Kind = model::Geometry::Kind;
  if (g.kind == Kind::kCylinder) {
    const int nz = static_cast<int>(std::ceil(g.length_m / spacing_m)) + 1;
    const int na = static_cast<int>(std::ceil(2 * M_PI * g.radius_m / spacing_m));
    for (int i = 0; i < nz; ++i) {
      const double z = -0.5 * g.length_m + g.length_m * i / (nz - 1);
      for (int k = 0; k < na; ++k) {
        const double a = 2 * M_PI * k / na;
        out.push_back({g.radius_m * std::cos(a), g.radius_m * std::sin(a), z});
      }
    }
    const int nr = static_cast<int>(std::ceil(g.radius_m / spacing_m));
    for (double z : {-0.5 * g.length_m, 0.5 * g.length_m}) {
      for (int i = 0; i < nr; ++i) {
        const double r = g.radius_m * i / nr;
        const int n = std::max(1, static_cast<int>(std::ceil(2 * M_PI * r / spacing_m)));
        for (int k = 0; k < n; ++k) {
          const double a = 2 * M_PI * k / n;
          out.push_back({r * std::cos(a), r * std::sin(a), z});
        }
      }
    }
  } else if (g.kind == Kind::kBox) {
    const Vector3d h = 0.5 * g.box_size_m;
    Eigen::Vector3i n;
    for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(std::ceil(g.box_size_m[a] / spacing_m));
    for (int i = 0; i <= n.x(); ++i) {
      for (int j = 0; j <= n.y(); ++j) {
        for (int k = 0; k <= n.z(); ++k) {
          if (i != 0 && i != n.x() && j != 0 && j != n.y() && k != 0 && k != n.z()) continue;
          out.push_back({-h.x() + g.box_size_m.x() * i / n.x(),
                         -h.y() + g.box_size_m.y() * j / n.y(),
                         -h.z() + g.box_size_m.z() * k / n.z()});
        }
      }
    }
  }
  return out;
}

// The sample spacings of the clearance of an element, coarse to fine
// (kSampleSpacingM last).
constexpr std::array<double, 3> kSpacingsM{5e-3, 2e-3, kSampleSpacingM};

// The cylinder seen from a shape frame.
struct LocalCylinder {
  Point centre;  // m
  Point axis;    // unit
  double radius_m;
  double half_length_m;
};

LocalCylinder to_local(const Cylinder& c, const Isometry3d& T_world_shape) {
  const Isometry3d T_shape_world = T_world_shape.inverse();
  const Vector3d centre = T_shape_world * c.centre_world;
  const Vector3d axis = T_shape_world.linear() * c.axis_world;
  return {{centre.x(), centre.y(), centre.z()},
          {axis.x(), axis.y(), axis.z()},
          c.radius_m,
          c.half_length_m};
}

// signed_distance() without the normal, in the shape frame.
double signed_distance(const LocalCylinder& c, const Point& p) {
  const double dx = p[0] - c.centre[0], dy = p[1] - c.centre[1], dz = p[2] - c.centre[2];
  const double along = dx * c.axis[0] + dy * c.axis[1] + dz * c.axis[2];
  const double rho = std::sqrt(std::max(0.0, dx * dx + dy * dy + dz * dz - along * along));
  const double dr = rho - c.radius_m;
  const double dh = std::abs(along) - c.half_length_m;
  return dr > 0 && dh > 0 ? std::hypot(dr, dh) : std::max(dr, dh);
}

// One collision element of the hand with its surface samples (shape frame).
struct Element {
  int link_index{-1};
  std::string link;
  Isometry3d T_link_shape{Isometry3d::Identity()};
  model::Geometry geometry;
  bool tip{false};  // a fingertip sphere: contacts are computed exactly
  // Surface samples per kSpacingsM, shape frame; empty for tips.
  std::array<std::vector<Point>, kSpacingsM.size()> samples;
  double bounding_radius_m{0.0};  // every point of the element lies within this of its origin
};

std::vector<Element> hand_elements(const model::Model& hand) {
  std::vector<Element> out;
  for (const auto& link : hand.links()) {
    for (const auto& shape : link.collisions) {
      Element e;
      e.link_index = link.index;
      e.link = link.name;
      e.T_link_shape = shape.T_link_shape;
      e.geometry = shape.geometry;
      const auto& g = shape.geometry;
      using Kind = model::Geometry::Kind;
      if (g.kind == Kind::kSphere) {
        e.tip = is_tip(link.name);
        EXPECT_TRUE(e.tip) << link.name << ": a sphere that is not a fingertip";
        e.bounding_radius_m = g.radius_m;
      } else if (g.kind == Kind::kCylinder || g.kind == Kind::kBox) {
        for (std::size_t i = 0; i < kSpacingsM.size(); ++i) {
          e.samples[i] = surface_samples(g, kSpacingsM[i]);
        }
        e.bounding_radius_m = g.kind == Kind::kCylinder ? std::hypot(g.radius_m, 0.5 * g.length_m)
                                                        : (0.5 * g.box_size_m).norm();
      } else {
        ADD_FAILURE() << link.name << ": mesh collision elements are not handled by this check";
      }
      out.push_back(std::move(e));
    }
  }
  return out;
}

// Clearance of a non-tip element placed at T_world_shape from `c`, m. Where
// it is at least `enough_m` a lower bound is returned as soon as one reaches
// it: the bounding sphere, then the samples 5 mm and 2 mm apart less their
// spacing (the signed distance is 1-Lipschitz and every surface point lies
// within the spacing of a sample). Otherwise the minimum over the samples
// 1 mm apart, which the true clearance undercuts by less than kSampleSpacingM.
double element_clearance_m(const Element& e, const Isometry3d& T_world_shape, const Cylinder& c,
                           double enough_m) {
  const double sphere_bound =
      signed_distance(c, T_world_shape.translation(), nullptr) - e.bounding_radius_m;
  if (sphere_bound >= enough_m) return sphere_bound;
  const LocalCylinder local = to_local(c, T_world_shape);
  double d = sphere_bound;
  for (std::size_t level = 0; level < kSpacingsM.size(); ++level) {
    d = std::numeric_limits<double>::infinity();
    for (const Point& p : e.samples[level]) d = std::min(d, signed_distance(local, p));
    if (level + 1 < kSpacingsM.size() && d - kSpacingsM[level] >= enough_m) {
      return d - kSpacingsM[level];
    }
  }
  return d;
}

// Lowest point of an element in the world, m (exact for the primitives).
double lowest_z_m(const Element& e, const Isometry3d& T_world_shape) {
  const auto& g = e.geometry;
  const Vector3d c = T_world_shape.translation();
  using Kind = model::Geometry::Kind;
  if (g.kind == Kind::kSphere) return c.z() - g.radius_m;
  if (g.kind == Kind::kCylinder) {
    const double az = T_world_shape.linear().col(2).z();
    return c.z() - 0.5 * g.length_m * std::abs(az) -
           g.radius_m * std::sqrt(std::max(0.0, 1 - az * az));
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (int corner = 0; corner < 8; ++corner) {
    const Vector3d p(corner & 1 ? 0.5 : -0.5, corner & 2 ? 0.5 : -0.5, corner & 4 ? 0.5 : -0.5);
    lowest = std::min(lowest, (T_world_shape * Vector3d(p.cwiseProduct(g.box_size_m))).z());
  }
  return lowest;
}

// A fingertip sphere overlapping the cylinder, as the collision stage reports
// it (docs/topics.md) and as the force stage turns it into a force.
struct TipContact {
  std::string link;
  double depth_m{0.0};
  Vector3d point_world{Vector3d::Zero()};   // middle of the overlap
  Vector3d normal_world{Vector3d::Zero()};  // from the object into the tip
  Vector3d centre_world{Vector3d::Zero()};  // of the tip sphere
  Vector3d axis_world{Vector3d::Zero()};    // the tip's +z, along which it pushes
  double theta_rad{0.0};                    // between the axis and the inward normal
  Isometry3d T_object_link{Isometry3d::Identity()};
};

// Everything the checks need: the models, the scene, the parameters.
class Rig {
 public:
  Rig()
      : hand_(model::Model::from_urdf_file(kModels + "/vdr_hand.urdf")),
        scene_(scene::load_scene(kDeploy + "/scenes/cylinder_on_table.yaml", kModels)),
        object_urdf_(model::Model::from_urdf_file(scene_.objects.at(0).model_path)),
        ws_(hand_),
        elements_(hand_elements(hand_)),
        force_(force::load_parameters(kDeploy + "/config/force.yaml")),
        grasp_(grasp::load_parameters(kDeploy + "/config/grasp.yaml")) {
    const scene::Body& body = scene_.objects.at(0);
    T_world_object0_ = body.T_world_body;
    // The grasp service's view of the object (services/grasp/main.cpp): its
    // cylinder collision element.
    const auto& shapes = object_urdf_.root().collisions;
    EXPECT_EQ(shapes.size(), 1u);
    const auto& shape = shapes.at(0);
    EXPECT_EQ(shape.geometry.kind, model::Geometry::Kind::kCylinder);
    object_.name = body.name;
    object_.mass_kg = body.mass_kg > 0 ? body.mass_kg : object_urdf_.total_mass_kg();
    object_.shape = grasp::ObjectShape::kCylinder;
    object_.radius_m = shape.geometry.radius_m;
    object_.half_length_m = 0.5 * shape.geometry.length_m;
    object_.axis_object = shape.T_link_shape.linear() * Vector3d::UnitZ();
    object_.centre_object = shape.T_link_shape.translation();
    for (const auto& e : elements_) {
      if (e.tip) tip_radius_m_ = e.geometry.radius_m;
    }
  }

  const model::Model& hand() const { return hand_; }
  const grasp::ObjectModel& object() const { return object_; }
  const Isometry3d& T_world_object0() const { return T_world_object0_; }
  const force::Parameters& force_parameters() const { return force_; }
  const grasp::Parameters& grasp_parameters() const { return grasp_; }
  const std::vector<Element>& elements() const { return elements_; }
  const kinematics::Workspace& workspace() const { return ws_; }
  double tip_radius_m() const { return tip_radius_m_; }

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
    hand_.clamp(q);
    kinematics::forward_kinematics(hand_, s.T_world_wrist, q, ws_);
    return ws_.T_world_link[static_cast<std::size_t>(hand_.link_index("palm"))];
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
      t.axis_world = T_world_tip.linear().col(2);
      t.theta_rad =
          std::atan2(t.normal_world.cross(t.axis_world).norm(), -t.normal_world.dot(t.axis_world));
      t.T_object_link = T_world_object.inverse() * T_world_tip;
      out.push_back(t);
    }
    return out;
  }

  // Smallest clearance of the non-tip elements (tips too with `with_tips`)
  // from `c`, m (see element_clearance_m(): exact to kSampleSpacingM below
  // `enough_m`, a lower bound above), and the link that sets it.
  double clearance_m(const Cylinder& c, bool with_tips, std::string* link,
                     double enough_m = 0.01) const {
    double worst = std::numeric_limits<double>::infinity();
    for (const auto& e : elements_) {
      if (e.tip && !with_tips) continue;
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

  // Smallest clearance from `c` of every element (tips included) of the links
  // whose name starts with one of `prefixes`, m (as clearance_m()).
  double clearance_of_m(const Cylinder& c, const std::vector<std::string>& prefixes,
                        double enough_m) const {
    double worst = std::numeric_limits<double>::infinity();
    for (const auto& e : elements_) {
      if (std::none_of(prefixes.begin(), prefixes.end(),
                       [&](const std::string& p) { return e.link.rfind(p, 0) == 0; })) {
        continue;
      }
      const Isometry3d T = T_world_shape(e);
      worst =
          std::min(worst, e.tip ? signed_distance(c, T.translation(), nullptr) - e.geometry.radius_m
                                : element_clearance_m(e, T, c, enough_m));
    }
    return worst;
  }

  // Lowest point of the hand in the world, m.
  double hand_lowest_z_m() const {
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& e : elements_) lowest = std::min(lowest, lowest_z_m(e, T_world_shape(e)));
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
  model::Model hand_;
  scene::Scene scene_;
  model::Model object_urdf_;
  kinematics::Workspace ws_;  // written by pose()
  std::vector<Element> elements_;
  force::Parameters force_;
  grasp::Parameters grasp_;
  grasp::ObjectModel object_;
  Isometry3d T_world_object0_{Isometry3d::Identity()};
  double tip_radius_m_{0.0};
};

// Start of the first segment of kind `s`, s; NaN when there is none.
double first_start_s(const glove::ScenarioSource& source, core::Segment s) {
  for (const auto& seg : source.segments()) {
    if (seg.segment == s) return seg.start_s;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

// End of the last segment of kind `s`, s.
double last_end_s(const glove::ScenarioSource& source, core::Segment s) {
  double end = std::numeric_limits<double>::quiet_NaN();
  for (const auto& seg : source.segments()) {
    if (seg.segment == s) end = seg.start_s + seg.duration_s;
  }
  return end;
}

// The glove's sample times: k / 100 Hz up to the scenario's end.
std::vector<double> sample_times(const glove::ScenarioSource& source) {
  std::vector<double> out;
  for (int k = 0; k * kStepS <= source.duration_s() + 1e-9; ++k) out.push_back(k * kStepS);
  return out;
}

std::map<std::string, const TipContact*> by_link(const std::vector<TipContact>& tips) {
  std::map<std::string, const TipContact*> out;
  for (const auto& t : tips) out[t.link] = &t;
  return out;
}
// The map points into `tips`: not from a temporary.
std::map<std::string, const TipContact*> by_link(std::vector<TipContact>&&) = delete;

// --- The grasp pose -------------------------------------------------------

// The scenario's grasp pose: the glove sample where the first translate
// segment starts (the hand has closed and held still).
struct GraspPose {
  double time_s{0.0};
  Isometry3d T_world_palm{Isometry3d::Identity()};
  std::vector<TipContact> tips;
};

GraspPose grasp_pose(Rig& rig, const std::string& scenario) {
  auto source = glove::ScenarioSource::from_yaml_file(scenario);
  GraspPose out;
  out.time_s = first_start_s(source, core::Segment::kTranslate);
  EXPECT_TRUE(std::isfinite(out.time_s)) << scenario << ": no translate segment";
  out.T_world_palm = rig.pose(*source.sample_at(out.time_s));
  out.tips = rig.tip_contacts(rig.cylinder_at(rig.T_world_object0()), rig.T_world_object0());
  return out;
}

TEST(ScenarioGeometry, GraspPoseTouchesWithExactlyTheThumbIndexAndMiddleTips) {
  Rig rig;
  const GraspPose g = grasp_pose(rig, kScenarioMain);
  const auto tips = by_link(g.tips);
  ASSERT_EQ(tips.size(), 3u) << "exactly three fingertips must touch";
  for (const auto& name : kGraspTips) {
    ASSERT_EQ(tips.count(name), 1u) << name << " does not touch the cylinder";
    const TipContact& t = *tips.at(name);
    EXPECT_GE(t.depth_m, 0.5e-3) << name;
    EXPECT_LE(t.depth_m, 1.5e-3) << name;
    // Well inside the paper's cone tan(theta) <= 0.55.
    EXPECT_LE(std::tan(t.theta_rad), 0.45) << name;
    // On the side of the cylinder, clear of the rims by more than a tip radius.
    const double along = (t.centre_world - rig.T_world_object0() * rig.object().centre_object)
                             .dot(rig.T_world_object0().linear() * rig.object().axis_object);
    EXPECT_LE(std::abs(along), rig.object().half_length_m - 2 * rig.tip_radius_m()) << name;
    std::cout << std::fixed << std::setprecision(4) << name << ": depth " << t.depth_m * 1e3
              << " mm, f = k x " << rig.force_parameters().stiffness_n_per_m * t.depth_m
              << " N, theta " << t.theta_rad * 180 / M_PI << " deg, tan " << std::tan(t.theta_rad)
              << ", height on the axis " << along * 1e3 << " mm, azimuth "
              << std::atan2(t.normal_world.y(), t.normal_world.x()) * 180 / M_PI << " deg\n";
  }
  // Index and middle stacked along the axis, on the same side.
  const double stack_m = (tips.at("index_tip")->centre_world - tips.at("middle_tip")->centre_world)
                             .dot(rig.T_world_object0().linear() * rig.object().axis_object);
  EXPECT_GE(std::abs(stack_m), 0.012);
  std::string closest;
  const double clearance = rig.clearance_m(rig.cylinder_at(rig.T_world_object0()), false, &closest);
  EXPECT_GE(clearance, kClearanceM) << "closest non-tip element: " << closest;
  std::cout << "closest other element: " << closest << ", " << clearance * 1e3 << " mm\n";
  EXPECT_GE(rig.hand_lowest_z_m(), kClearanceM) << "the hand must stay above the table";
}

TEST(ScenarioGeometry, GraspPoseMeetsTheStableGraspConditionsWithMargin) {
  Rig rig;
  const GraspPose g = grasp_pose(rig, kScenarioMain);
  ASSERT_EQ(g.tips.size(), 3u);
  const grasp::Parameters& p = rig.grasp_parameters();
  grasp::ConditionEvaluator dut(p, rig.object());
  const auto inputs = rig.static_inputs(g.tips, rig.force_parameters().mu);
  const grasp::ConditionReport& r = dut.evaluate(inputs, rig.T_world_object0());
  EXPECT_TRUE(r.all_satisfied);
  // Every gating margin clears its hysteresis band (what the stability filter
  // needs to call the grasp stable), and by a design margin on top.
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

  // With mu = 0.05 neither (b) nor (c) can hold: the low-friction case of the
  // pipeline test can never become stable, whatever the small variations of
  // the forces.
  const auto slippery = rig.static_inputs(g.tips, kLowMu);
  const grasp::ConditionReport& low = dut.evaluate(slippery, rig.T_world_object0());
  EXPECT_LT(low.balance.capacity_margin_n, -10 * p.hysteresis_balance_n);
  EXPECT_LT(low.friction.margin, -5 * p.hysteresis_friction);
  std::cout << "mu " << kLowMu << ": capacity " << low.balance.capacity_n << " N, (c) margin "
            << low.friction.margin << "\n";
}

// The motions after the grasp keep the relative pose of tips and cylinder
// insensitive to the collision stage's lag of the object pose: the lift runs
// along the axis, the carry along the contacts' plane normal (tangential to
// every contact).
TEST(ScenarioGeometry, LiftRunsAlongTheAxisAndCarryAlongTheContactPlaneNormal) {
  Rig rig;
  const GraspPose g = grasp_pose(rig, kScenarioMain);
  grasp::ConditionEvaluator evaluator(rig.grasp_parameters(), rig.object());
  const auto& report = evaluator.evaluate(rig.static_inputs(g.tips, rig.force_parameters().mu),
                                          rig.T_world_object0());
  const Vector3d axis = rig.T_world_object0().linear() * rig.object().axis_object;
  auto source = glove::ScenarioSource::from_yaml_file(kScenarioMain);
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
        << "translate segment at " << seg.start_s << " s moves (" << move.transpose()
        << "): " << along_axis << " along the axis, " << along_normal << " along the plane normal";
    if (along_axis > 1 - 1e-9) ++lifts;
    if (along_normal > 0.99) ++carries;
  }
  EXPECT_EQ(lifts, 1);
  EXPECT_EQ(carries, 1);
}

TEST(ScenarioGeometry, EveryScenarioHasTheSameGraspPose) {
  Rig rig;
  const GraspPose main = grasp_pose(rig, kScenarioMain);
  for (const auto& file : {kScenarioSlip, kScenarioDrop}) {
    const GraspPose other = grasp_pose(rig, file);
    EXPECT_TRUE(other.T_world_palm.isApprox(main.T_world_palm, 1e-12)) << file;
    ASSERT_EQ(other.tips.size(), main.tips.size()) << file;
    for (std::size_t i = 0; i < main.tips.size(); ++i) {
      EXPECT_EQ(other.tips[i].link, main.tips[i].link) << file;
      EXPECT_NEAR(other.tips[i].depth_m, main.tips[i].depth_m, 1e-12) << file;
    }
  }
}

// The collision library (what vdr-collision runs) finds the same contacts as
// the analytic sphere-cylinder overlap, and nothing else.
TEST(ScenarioGeometry, CollisionLibraryFindsTheDesignedContacts) {
  Rig rig;
  const GraspPose g = grasp_pose(rig, kScenarioMain);
  const model::Model cylinder = model::Model::from_urdf_file(kModels + "/cylinder.urdf");
  const model::Model table = model::Model::from_urdf_file(kModels + "/table.urdf");
  collision::CollisionScene dut(rig.hand(),
                                {{"cylinder", &cylinder, collision::ObjectRole::kGraspable},
                                 {"table", &table, collision::ObjectRole::kSupport}});
  Isometry3d T_world_table = Isometry3d::Identity();
  dut.update(rig.workspace(), {rig.T_world_object0(), T_world_table});
  collision::ContactSet found;
  dut.find_contacts(found);
  const auto expected = by_link(g.tips);
  int hand_contacts = 0;
  for (const auto& c : found.contacts) {
    if (c.kind == collision::ContactKind::kObjectSupport) {
      EXPECT_EQ(c.link, "cylinder");
      EXPECT_EQ(c.object, "table");
      EXPECT_NEAR(c.depth_m, 0.0, 1e-9) << "the cylinder stands on the table";
      continue;
    }
    ++hand_contacts;
    EXPECT_EQ(c.object, "cylinder") << c.link << " touches " << c.object;
    const auto it = expected.find(std::string(c.link));
    ASSERT_NE(it, expected.end()) << "unexpected contact of " << c.link;
    EXPECT_NEAR(c.depth_m, it->second->depth_m, 1e-9) << c.link;
    EXPECT_LT((c.normal_world - it->second->normal_world).norm(), 1e-9) << c.link;
    EXPECT_LT((c.point_world_m - it->second->point_world).norm(), 1e-9) << c.link;
  }
  EXPECT_EQ(hand_contacts, 3);
}

// --- The whole scenario ---------------------------------------------------

struct Case {
  std::string file;
  // The grasp holds (mu 0.55): the object follows the palm from the first
  // translate segment to the first release segment. Otherwise it never moves.
  bool held{true};
};

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.file << (c.held ? " (held)" : " (never held)");
}

class WholeScenario : public ::testing::TestWithParam<Case> {};

// At every glove sample: nothing but the three grasp tips ever comes within
// 2 mm of the cylinder, and they only during the grasp; the hand stays above
// the table; and while the object is held, its pose relative to the hand does
// not change (joints still), its bottom stays above the table, and the hand
// puts it where the scenario says.
TEST_P(WholeScenario, OnlyTheGraspTipsTouchAndOnlyWhileGrasping) {
  const Case& tc = GetParam();
  Rig rig;
  auto source = glove::ScenarioSource::from_yaml_file(tc.file);
  const double t_grasp = first_start_s(source, core::Segment::kGrasp);
  const double t_attach = first_start_s(source, core::Segment::kTranslate);
  const double t_release = first_start_s(source, core::Segment::kRelease);
  const double t_release_end = last_end_s(source, core::Segment::kRelease);
  ASSERT_TRUE(std::isfinite(t_grasp) && std::isfinite(t_attach) && std::isfinite(t_release));
  ASSERT_LT(t_grasp, t_attach);
  ASSERT_LT(t_attach, t_release);
  const grasp::Parameters& p = rig.grasp_parameters();

  // The grasp pose and the object's pose in the palm from then on.
  const Isometry3d T_world_palm_grasp = rig.pose(*source.sample_at(t_attach));
  const auto grasp_tips =
      rig.tip_contacts(rig.cylinder_at(rig.T_world_object0()), rig.T_world_object0());
  ASSERT_EQ(grasp_tips.size(), 3u);
  const Isometry3d T_palm_object = T_world_palm_grasp.inverse() * rig.T_world_object0();
  Isometry3d T_world_object_release = rig.T_world_object0();
  if (tc.held) {
    T_world_object_release = rig.pose(*source.sample_at(t_release)) * T_palm_object;
  }
  // The column the released object falls through to the table: a cylinder
  // from the table top to its top at release (it stays upright).
  const Cylinder at_release = rig.cylinder_at(T_world_object_release);
  ASSERT_NEAR(std::abs(at_release.axis_world.z()), 1.0, 1e-9);
  const double top_release_z = at_release.centre_world.z() + at_release.half_length_m;
  const Cylinder column{
      Vector3d(at_release.centre_world.x(), at_release.centre_world.y(), 0.5 * top_release_z),
      Vector3d::UnitZ(), at_release.radius_m, 0.5 * top_release_z};

  // Ring and little finger stay well away from the cylinder all along.
  constexpr double kRingLittleClearanceM = 0.01;
  double ring_little_m = std::numeric_limits<double>::infinity();
  double max_gap_m = 0.0, min_palm_distance_m = std::numeric_limits<double>::infinity();
  double palm_distance_end_of_move_m = 0.0;
  const double t_first_approach = first_start_s(source, core::Segment::kApproach);
  bool contact_before_grasp = false;
  for (const double t : sample_times(source)) {
    const auto sample = source.sample_at(t);
    ASSERT_TRUE(sample.has_value());
    const Isometry3d T_world_palm = rig.pose(*sample);
    EXPECT_GE(rig.hand_lowest_z_m(), kClearanceM) << "hand below the table guard at t = " << t;
    const bool held_now = tc.held && t >= t_attach && t < t_release;
    const Isometry3d T_world_object =
        held_now ? Isometry3d(T_world_palm * T_palm_object)
                 : (tc.held && t >= t_release ? T_world_object_release : rig.T_world_object0());
    const Cylinder cyl = rig.cylinder_at(T_world_object);
    std::string link;
    const double ring_little =
        rig.clearance_of_m(cyl, {"ring_", "little_"}, kRingLittleClearanceM + 0.005);
    EXPECT_GE(ring_little, kRingLittleClearanceM) << "ring or little finger at t = " << t;
    ring_little_m = std::min(ring_little_m, ring_little);

    if (t < t_first_approach + 1e-9) {
      palm_distance_end_of_move_m =
          grasp::distance_to_solid_m(rig.object(), T_world_object, T_world_palm.translation());
    }
    if (t < t_grasp) {
      min_palm_distance_m = std::min(
          min_palm_distance_m,
          grasp::distance_to_solid_m(rig.object(), T_world_object, T_world_palm.translation()));
      const double c = rig.clearance_m(cyl, true, &link, kClearanceM);
      if (c < kClearanceM) contact_before_grasp = true;
      EXPECT_GE(c, kClearanceM) << link << " before the grasp, t = " << t;
      continue;
    }
    if (held_now) {
      // Rigidly held: the tips keep their grasp overlap exactly.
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
    if (t < t_attach || !tc.held) {
      // Closing (and, never held, lifting away): tips only, never deeper
      // than 1.5 mm; the rest clear.
      for (const auto& tip : rig.tip_contacts(cyl, T_world_object)) {
        EXPECT_LE(tip.depth_m, 1.5e-3) << tip.link << " t = " << t;
        if (t >= t_attach) {
          EXPECT_TRUE(std::count(kGraspTips.begin(), kGraspTips.end(), tip.link) == 1)
              << tip.link << " t = " << t;
        }
      }
      EXPECT_GE(rig.clearance_m(cyl, false, &link, kClearanceM), kClearanceM)
          << link << " t = " << t;
      if (!tc.held && t >= t_release) {
        EXPECT_GE(rig.clearance_m(cyl, true, &link, kClearanceM), kClearanceM)
            << link << ": the hand must have left the cylinder before it opens, t = " << t;
      }
      continue;
    }
    // Released (held before): while the hand opens, nothing but the tips
    // reaches into the column the object falls through, and the tips no
    // deeper than they held it; once open, nothing at all.
    for (const auto& tip : rig.tip_contacts(column, T_world_object)) {
      EXPECT_LE(tip.depth_m, 1.5e-3) << tip.link << " t = " << t;
    }
    EXPECT_GE(rig.clearance_m(column, false, &link, kClearanceM), kClearanceM)
        << link << " t = " << t;
    if (t >= t_release_end - 1e-9) {
      EXPECT_GE(rig.clearance_m(column, true, &link, kClearanceM), kClearanceM)
          << link << " t = " << t;
    }
  }
  EXPECT_FALSE(contact_before_grasp);
  std::cout << "ring and little finger: more than " << ring_little_m * 1e3
            << " mm from the cylinder\n";
  // Move -> approach is the grasp service's distance guard, not a contact:
  // the move ends farther than approach_distance_m, the approach comes nearer.
  EXPECT_GT(palm_distance_end_of_move_m, p.approach_distance_m);
  EXPECT_LT(min_palm_distance_m, p.approach_distance_m);
  if (tc.held) {
    // Lifted clear of place_distance_m + place_exit_margin_m (the grasp
    // service's "lifted"), with 3 mm to spare.
    EXPECT_GE(max_gap_m, p.place_distance_m + p.place_exit_margin_m + 3e-3);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, WholeScenario,
                         ::testing::Values(Case{kScenarioMain, true}, Case{kScenarioSlip, false},
                                           Case{kScenarioDrop, true}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           const std::string& f = info.param.file;
                           if (f == kScenarioMain) return std::string("Cylinder");
                           return f == kScenarioSlip ? std::string("Slip") : std::string("Drop");
                         });

// The main scenario puts the cylinder down 10 cm along +x from where it stood,
// exactly on the table; the drop scenario opens the hand 5 cm above it.
TEST(ScenarioGeometry, PlacesTheCylinderWhereTheScenarioSays) {
  Rig rig;
  for (const auto& [file, expected_move, expected_height] :
       std::vector<std::tuple<std::string, Vector3d, double>>{
           {kScenarioMain, Vector3d(0.10, 0, 0), 0.0},
           {kScenarioDrop, Vector3d(0.05, 0, 0.05), 0.05}}) {
    auto source = glove::ScenarioSource::from_yaml_file(file);
    const Isometry3d T_world_palm_grasp =
        rig.pose(*source.sample_at(first_start_s(source, core::Segment::kTranslate)));
    const Isometry3d T_world_palm_release =
        rig.pose(*source.sample_at(first_start_s(source, core::Segment::kRelease)));
    const Isometry3d T_world_object =
        T_world_palm_release * T_world_palm_grasp.inverse() * rig.T_world_object0();
    const Vector3d moved = T_world_object.translation() - rig.T_world_object0().translation();
    EXPECT_LT((moved - expected_move).norm(), 1e-9) << file << ": moved " << moved.transpose();
    EXPECT_TRUE(T_world_object.linear().isApprox(rig.T_world_object0().linear(), 1e-9)) << file;
    const double bottom = T_world_object.translation().z() - rig.object().half_length_m;
    EXPECT_NEAR(bottom, expected_height, 1e-9) << file;
  }
}

// --- In-process run of the force and grasp libraries ----------------------

struct SimulatedEvent {
  core::Segment from, to;
  grasp::EventKind kind;
  double time_s;
};

struct SimulationResult {
  std::vector<SimulatedEvent> events;
  bool ever_stable{false};
  std::set<std::string> links_while_attached;
  grasp::ObjectState final_object;
  double max_continuity_jump_m{0.0};  // largest step of the object between two cycles
};

// Runs the grasp and force libraries on the analytic contacts at 100 Hz, the
// object fed back as the pipeline does: the contacts of cycle k are computed
// against the object state the grasp stage output at cycle k - lag, placed
// as vdr-collision places it (attached: the palm of cycle k times the frozen
// T_parent_object; otherwise its world pose).
SimulationResult simulate(Rig& rig, const std::string& file, double mu, int lag_cycles) {
  auto source = glove::ScenarioSource::from_yaml_file(file);
  force::Parameters fp = rig.force_parameters();
  fp.mu = mu;
  force::ForceModel forces(fp);
  grasp::GraspController dut(rig.grasp_parameters(), rig.object(), rig.T_world_object0());
  grasp::ObjectState initial;
  initial.T_world_object = rig.T_world_object0();
  initial.T_parent_object = rig.T_world_object0();
  std::vector<grasp::ObjectState> states(static_cast<std::size_t>(lag_cycles) + 1, initial);
  SimulationResult out;
  std::vector<force::ContactSample> samples;
  std::vector<force::ContactForceResult> results;
  std::vector<grasp::ContactInput> inputs;
  Vector3d previous = rig.T_world_object0().translation();
  const double t0_s = 1000.0;  // source stamps are not zero-based in the pipeline either
  for (const double t : sample_times(source)) {
    const Isometry3d T_world_palm = rig.pose(*source.sample_at(t));
    const grasp::ObjectState& fed_back = states.front();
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
      s.pushing_axis_link = Vector3d::UnitZ();
      s.object_surface_distance_m = rig.object().radius_m;
      samples.push_back(s);
    }
    EXPECT_TRUE(forces.update(t0_s + t, samples, results));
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
    for (const auto& e : o.events) out.events.push_back({e.from, e.to, e.kind, e.time_s - t0_s});
    out.ever_stable = out.ever_stable || o.stable;
    if (o.attached) {
      for (const auto& c : inputs) {
        if (c.normal_force_n > rig.grasp_parameters().min_contact_force_n) {
          out.links_while_attached.insert(c.link);
        }
      }
    }
    out.max_continuity_jump_m = std::max(out.max_continuity_jump_m,
                                         (o.object.T_world_object.translation() - previous).norm());
    previous = o.object.T_world_object.translation();
    out.final_object = o.object;
    states.erase(states.begin());
    states.push_back(o.object);
  }
  return out;
}

// simulate() with two grasp controllers fed the same inputs: one with
// wrench.reuse_hull false (the hull built every cycle with contacts, the path
// before hull reuse) and one with the deployed parameters (the hull reused
// while the wrenches provably keep its verdict). The contacts follow the first.
// Every output field must be equal; the reused epsilon within its
// wrench_change (tests/unit/grasp/output_compare.hpp).
struct ReuseComparison {
  int cycles_with_contacts{0};
  int reused{0};
  bool all_same{true};
  std::vector<core::Segment> segments;
};

ReuseComparison compare_hull_reuse(Rig& rig, const std::string& file, double mu) {
  auto source = glove::ScenarioSource::from_yaml_file(file);
  force::Parameters fp = rig.force_parameters();
  fp.mu = mu;
  force::ForceModel forces(fp);
  grasp::Parameters rebuild_parameters = rig.grasp_parameters();
  EXPECT_TRUE(rebuild_parameters.reuse_hull);
  rebuild_parameters.reuse_hull = false;
  grasp::GraspController rebuild(rebuild_parameters, rig.object(), rig.T_world_object0());
  grasp::GraspController dut(rig.grasp_parameters(), rig.object(), rig.T_world_object0());
  grasp::ObjectState fed_back;
  fed_back.T_world_object = rig.T_world_object0();
  fed_back.T_parent_object = rig.T_world_object0();
  ReuseComparison out;
  std::vector<force::ContactSample> samples;
  std::vector<force::ContactForceResult> results;
  std::vector<grasp::ContactInput> inputs;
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
      s.pushing_axis_link = Vector3d::UnitZ();
      s.object_surface_distance_m = rig.object().radius_m;
      samples.push_back(s);
    }
    EXPECT_TRUE(forces.update(t0_s + t, samples, results));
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
    const grasp::GraspOutput& a = rebuild.update(t0_s + t, inputs, T_world_palm, {0.0});
    const grasp::GraspOutput& b = dut.update(t0_s + t, inputs, T_world_palm, {0.0});
    std::ostringstream where;
    where << file << " t = " << t << " s";
    if (!grasp::test::same_output(a, b, rig.grasp_parameters().epsilon_tolerance, where.str())) {
      out.all_same = false;
    }
    if (b.conditions.plane.contact_count > 0) {
      ++out.cycles_with_contacts;
      if (b.conditions.quality.reused) ++out.reused;
    }
    if (out.segments.empty() || out.segments.back() != b.segment) out.segments.push_back(b.segment);
    fed_back = a.object;
  }
  return out;
}

std::vector<core::Segment> segment_sequence(const SimulationResult& r) {
  std::vector<core::Segment> out;
  for (const auto& e : r.events) {
    if (e.kind != grasp::EventKind::kObjectResting) out.push_back(e.to);
  }
  return out;
}

int count_kind(const SimulationResult& r, grasp::EventKind kind) {
  return static_cast<int>(std::count_if(r.events.begin(), r.events.end(),
                                        [&](const SimulatedEvent& e) { return e.kind == kind; }));
}

using core::Segment;

TEST(ScenarioSimulation, CylinderIsGraspedCarriedAndPutDown) {
  Rig rig;
  // Lag 1 is the pipeline's usual; 0 and 4 show that the result does not
  // depend on it.
  for (int lag : {0, 1, 4}) {
    const SimulationResult r = simulate(rig, kScenarioMain, rig.force_parameters().mu, lag);
    EXPECT_EQ(segment_sequence(r),
              (std::vector<Segment>{Segment::kMove, Segment::kApproach, Segment::kGrasp,
                                    Segment::kTranslate, Segment::kPlace, Segment::kRelease,
                                    Segment::kMove}))
        << "lag " << lag;
    EXPECT_EQ(count_kind(r, grasp::EventKind::kAttached), 1) << "lag " << lag;
    EXPECT_EQ(count_kind(r, grasp::EventKind::kDetached), 1) << "lag " << lag;
    EXPECT_EQ(r.links_while_attached,
              (std::set<std::string>{"index_tip", "middle_tip", "thumb_tip"}));
    const Vector3d moved =
        r.final_object.T_world_object.translation() - rig.T_world_object0().translation();
    EXPECT_LT((moved - Vector3d(0.10, 0, 0)).norm(), 1e-9)
        << "lag " << lag << ": " << moved.transpose();
    EXPECT_TRUE(r.final_object.resting);
    EXPECT_FALSE(r.final_object.attached);
    EXPECT_EQ(r.final_object.parent, "world");
    // The carry's fastest step: 0.63 mm per cycle; nothing jumps.
    EXPECT_LT(r.max_continuity_jump_m, 1e-3) << "lag " << lag;
  }
}

TEST(ScenarioSimulation, LowFrictionNeverHoldsAndTheHandSlipsOff) {
  Rig rig;
  const SimulationResult r = simulate(rig, kScenarioSlip, kLowMu, 1);
  EXPECT_FALSE(r.ever_stable);
  EXPECT_EQ(count_kind(r, grasp::EventKind::kAttached), 0);
  const auto seq = segment_sequence(r);
  ASSERT_GE(seq.size(), 3u);
  EXPECT_EQ(std::vector<Segment>(seq.begin(), seq.begin() + 3),
            (std::vector<Segment>{Segment::kMove, Segment::kApproach, Segment::kGrasp}));
  EXPECT_EQ(std::count(seq.begin(), seq.end(), Segment::kTranslate), 0);
  EXPECT_TRUE(r.final_object.T_world_object.isApprox(rig.T_world_object0(), 1e-12));
  EXPECT_TRUE(r.final_object.resting);
}

TEST(ScenarioSimulation, ReleaseInMidAirDropsTheCylinderOntoTheTable) {
  Rig rig;
  const SimulationResult r = simulate(rig, kScenarioDrop, rig.force_parameters().mu, 1);
  EXPECT_EQ(segment_sequence(r),
            (std::vector<Segment>{Segment::kMove, Segment::kApproach, Segment::kGrasp,
                                  Segment::kTranslate, Segment::kRelease, Segment::kMove}));
  EXPECT_EQ(count_kind(r, grasp::EventKind::kDetached), 1);
  EXPECT_EQ(count_kind(r, grasp::EventKind::kObjectResting), 1);
  const Vector3d final_position = r.final_object.T_world_object.translation();
  EXPECT_NEAR(final_position.z(), rig.T_world_object0().translation().z(), 1e-9);
  EXPECT_LT((final_position - rig.T_world_object0().translation() - Vector3d(0.05, 0, 0)).norm(),
            1e-9);
  EXPECT_TRUE(r.final_object.resting);
}

TEST(ScenarioSimulation, ReusingTheHullKeepsEveryGraspOutput) {
  Rig rig;
  for (const auto& [file, mu] :
       {std::pair{kScenarioMain, rig.force_parameters().mu}, std::pair{kScenarioSlip, kLowMu},
        std::pair{kScenarioDrop, rig.force_parameters().mu}}) {
    const ReuseComparison c = compare_hull_reuse(rig, file, mu);
    EXPECT_TRUE(c.all_same) << file;
    EXPECT_GT(c.cycles_with_contacts, 50) << file;
    std::cout << file << ": " << c.cycles_with_contacts << " cycles with contacts, hull reused in "
              << c.reused << "\n";
    // The hand holds still while closed and carries the cylinder without
    // moving the fingers: most cycles with contacts reuse the hull. In the
    // slip scenario the fingers slide off the cylinder: a third do.
    EXPECT_GT(c.reused,
              file == kScenarioSlip ? c.cycles_with_contacts / 4 : c.cycles_with_contacts / 2)
        << file;
    if (file == kScenarioMain) {
      EXPECT_EQ(std::count(c.segments.begin(), c.segments.end(), Segment::kTranslate), 1);
    }
  }
}

}  // namespace
}  // namespace vdr
