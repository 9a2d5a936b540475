// grasp_pose_design: how the grasp poses of deploy/glove/scenario_cylinder.yaml
// (the VDR hand) and deploy/glove/scenario_cylinder_four_finger.yaml (the
// four-finger hand) were found. Not a test (scenario_geometry_test and
// scenario_geometry_four_finger_test check the results); run it by hand:
//   build/<dir>/bin/grasp_pose_design [--hand vdr_hand|four_finger] [seed]
// (about a minute for the VDR hand, a few for the four-finger hand).
//
// Unknowns: the joints of thumb, index and middle finger that the hand's
// spec lists (the VDR hand: ten, its DIPs follow the PIPs; the four-finger
// hand: twelve, its DIPs are actuated) and the cylinder's pose in the palm
// frame (its axis near the palm's +y, tilted about the palm's x and z, its
// centre in the palm's xz plane). Cost, minimised by Nelder-Mead from random
// starts (fixed seed):
// - each tip sphere overlaps the cylinder's side by its target (thumb 1.2 mm,
//   index and middle 0.8 mm) and pushes (its pushing axis, from the hand's
//   spec) along the inward normal (theta);
// - the thumb opposite index and middle about the axis, at a height between
//   them along it; every tip at least 15 mm from the end faces;
// - every other collision element (surface samples 4 mm apart: primitives,
//   the other tips' spheres, and mesh triangles, open or not) at least 6 mm from the cylinder, and
//   above the table (8 mm above the cylinder's bottom);
// - the joints at least 0.03 rad inside their limits.
// Then the hand is turned about the (vertical) axis so that the contacts'
// plane is the world's x = 0, and the wrist pose is printed with the joints.

#include <vdr/collision/mesh.hpp>
#include <vdr/kinematics/forward_kinematics.hpp>
#include <vdr/model/model.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// The cylinder of deploy/models/cylinder.urdf, m.
constexpr double kRadiusM = 0.025;
constexpr double kHalfLengthM = 0.06;
constexpr int kTips = 3;  // thumb, index, middle
constexpr double kTargetDepthM[kTips] = {0.0012, 0.0008, 0.0008};

// What the design needs of a hand.
struct JointStart {
  const char* name;
  double lo, span;  // random starts uniform in [lo, lo + span], rad
};
struct HandSpec {
  const char* urdf;                                  // under deploy/models
  std::vector<JointStart> joints;                    // the unknowns
  std::vector<std::pair<const char*, double>> held;  // other joints, held at these, rad
  const char* tips[kTips];                           // thumb, index, middle
  Vector3d push_axis_link[kTips];                    // the tips' pushing axes (hand description)
  // Whether the spheres of the other tips (not thumb, index, middle) count as
  // other elements. The VDR hand's scenario was designed without them (its
  // ring and little tips stay 20 mm away): false keeps its output what
  // scenario_cylinder.yaml holds.
  bool other_tips{true};
};

// deploy/models/vdr_hand.urdf: tips push along their +z.
HandSpec vdr_hand_spec() {
  return {"vdr_hand.urdf",
          {{"thumb_cmc_abduction", 0.6, 0.8},
           {"thumb_cmc_flexion", -0.3, 1.2},
           {"thumb_mcp", 0.0, 1.0},
           {"thumb_ip", 0.0, 1.4},
           {"index_abduction", 0.0, 0.0},
           {"index_mcp", 0.2, 1.2},
           {"index_pip", 0.2, 1.4},
           {"middle_abduction", 0.0, 0.0},
           {"middle_mcp", 0.2, 1.2},
           {"middle_pip", 0.2, 1.4}},
          {{"ring_mcp", 0.05}, {"little_mcp", 0.05}},
          {"thumb_tip", "index_tip", "middle_tip"},
          {Vector3d::UnitZ(), Vector3d::UnitZ(), Vector3d::UnitZ()},
          false};
}

// deploy/models/vdr_four_finger_description (urdf/vdr_four_finger.hand.yaml):
// the thumb's tip pushes along its +z, the fingers' along their +x.
HandSpec four_finger_spec() {
  return {"vdr_four_finger_description/urdf/vdr_four_finger.urdf",
          {{"thumb_rotation_joint", 0.6, 0.9},
           {"thumb_cmc_joint", -0.3, 1.2},
           {"thumb_mcp_joint", 0.0, 1.0},
           {"thumb_ip_joint", 0.0, 1.4},
           {"index_abduction_joint", 0.0, 0.0},
           {"index_mcp_joint", 0.2, 1.2},
           {"index_pip_joint", 0.2, 1.4},
           {"index_dip_joint", 0.2, 1.2},
           {"middle_abduction_joint", 0.0, 0.0},
           {"middle_mcp_joint", 0.2, 1.2},
           {"middle_pip_joint", 0.2, 1.4},
           {"middle_dip_joint", 0.2, 1.2}},
          {{"ring_mcp_joint", 0.05}, {"ring_pip_joint", 0.05}, {"ring_dip_joint", 0.05}},
          {"thumb_tip_link", "index_tip_link", "middle_tip_link"},
          {Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitX()}};
}

// Signed distance from p (object frame: axis z, centred) to the solid cylinder, m.
double cylinder_signed_distance(const Vector3d& p) {
  const double dr = std::hypot(p.x(), p.y()) - kRadiusM;
  const double dz = std::abs(p.z()) - kHalfLengthM;
  return std::min(std::max(dr, dz), 0.0) + std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
}

// Surface samples of every non-tip collision element, link frame.
struct LinkSamples {
  int link{-1};
  std::vector<Vector3d> points;
};

// Points on triangle abc no more than about `spacing_m` apart along its two
// edges from a, and on its third edge.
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

std::vector<LinkSamples> non_tip_samples(const vdr::model::Model& hand,
                                         const std::vector<int>& tips, bool other_tips,
                                         double spacing_m) {
  using Kind = vdr::model::Geometry::Kind;
  std::vector<LinkSamples> out;
  for (const auto& link : hand.links()) {
    if (std::count(tips.begin(), tips.end(), link.index) > 0)
      continue;  // their overlap is the target
    for (const auto& shape : link.collisions) {
      const auto& g = shape.geometry;
      LinkSamples s{link.index, {}};
      if (g.kind == Kind::kCylinder) {
        const int nz = std::max(2, static_cast<int>(g.length_m / spacing_m) + 1);
        const int na = std::max(8, static_cast<int>(2 * M_PI * g.radius_m / spacing_m));
        for (int i = 0; i < nz; ++i) {
          for (int k = 0; k < na; ++k) {
            const double z = -0.5 * g.length_m + g.length_m * i / (nz - 1);
            const double a = 2 * M_PI * k / na;
            s.points.push_back(shape.T_link_shape *
                               Vector3d(g.radius_m * std::cos(a), g.radius_m * std::sin(a), z));
          }
        }
        for (double z : {-0.5 * g.length_m, 0.5 * g.length_m}) {
          s.points.push_back(shape.T_link_shape * Vector3d(0, 0, z));
        }
      } else if (g.kind == Kind::kBox) {
        const Vector3d h = 0.5 * g.box_size_m;
        for (double x = -h.x(); x <= h.x() + 1e-12; x += spacing_m) {
          for (double y = -h.y(); y <= h.y() + 1e-12; y += spacing_m) {
            for (double z = -h.z(); z <= h.z() + 1e-12; z += spacing_m) {
              const bool on_face = std::abs(std::abs(x) - h.x()) <= spacing_m / 2 ||
                                   std::abs(std::abs(y) - h.y()) <= spacing_m / 2 ||
                                   std::abs(std::abs(z) - h.z()) <= spacing_m / 2;
              if (on_face) s.points.push_back(shape.T_link_shape * Vector3d(x, y, z));
            }
          }
        }
      } else if (g.kind == Kind::kMesh) {
        // The triangles as they are: an open mesh has no other surface.
        const auto mesh = vdr::collision::read_mesh_file(g.mesh_path, g.mesh_scale);
        for (const auto& t : mesh.triangles) {
          sample_triangle(shape.T_link_shape * mesh.vertices_m[t[0]],
                          shape.T_link_shape * mesh.vertices_m[t[1]],
                          shape.T_link_shape * mesh.vertices_m[t[2]], spacing_m, s.points);
        }
      } else if (other_tips) {
        // A sphere that is not one of the grasp tips (the ring and little tips).
        const int nz = std::max(3, static_cast<int>(M_PI * g.radius_m / spacing_m) + 1);
        for (int i = 0; i < nz; ++i) {
          const double polar = M_PI * i / (nz - 1);
          const int na =
              std::max(1, static_cast<int>(2 * M_PI * g.radius_m * std::sin(polar) / spacing_m));
          for (int k = 0; k < na; ++k) {
            const double a = 2 * M_PI * k / na;
            s.points.push_back(shape.T_link_shape *
                               Vector3d(g.radius_m * std::sin(polar) * std::cos(a),
                                        g.radius_m * std::sin(polar) * std::sin(a),
                                        g.radius_m * std::cos(polar)));
          }
        }
      }
      out.push_back(std::move(s));
    }
  }
  return out;
}

class Design {
 public:
  explicit Design(HandSpec spec)
      : spec_(std::move(spec)),
        joints_(static_cast<int>(spec_.joints.size())),
        hand_(vdr::model::Model::from_urdf_file(std::string(VDR_MODELS_DIR) + "/" + spec_.urdf)),
        ws_(hand_),
        lower_(hand_.lower_limits()),
        upper_(hand_.upper_limits()) {
    std::vector<int> tips;
    for (int j = 0; j < kTips; ++j) {
      tips_[j] = hand_.link_index(spec_.tips[j]);
      tips.push_back(tips_[j]);
      tip_radius_m_[j] = hand_.link(spec_.tips[j]).collisions.at(0).geometry.radius_m;
    }
    samples_ = non_tip_samples(hand_, tips, spec_.other_tips, 0.004);
  }

  int joints() const { return joints_; }
  int unknowns() const { return joints_ + 4; }  // joints, centre x and z, tilt about x and z
  const HandSpec& spec() const { return spec_; }

  // Forward kinematics with the palm at the origin; returns T_palm_object.
  Isometry3d place(const std::vector<double>& x) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(hand_.num_positions());
    for (const auto& [name, value] : spec_.held) q[hand_.joint(name).q_index] = value;
    for (int i = 0; i < joints_; ++i) q[hand_.joint(spec_.joints[i].name).q_index] = x[i];
    vdr::kinematics::forward_kinematics(hand_, Isometry3d::Identity(), q, ws_);
    // Object axes: x along the palm's x, y along the palm's -z, z (the
    // cylinder's axis) along the palm's +y; then tilted.
    Eigen::Matrix3d base;
    base << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    Isometry3d T_palm_object = Isometry3d::Identity();
    T_palm_object.linear() = (Eigen::AngleAxisd(x[joints_ + 2], Vector3d::UnitX()) *
                              Eigen::AngleAxisd(x[joints_ + 3], Vector3d::UnitZ()))
                                 .toRotationMatrix() *
                             base;
    T_palm_object.translation() = Vector3d(x[joints_], 0.0, x[joints_ + 1]);
    return T_palm_object;
  }

  double cost(const std::vector<double>& x, bool print = false) {
    double c = 0;
    for (int i = 0; i < joints_; ++i) {
      const int qi = hand_.joint(spec_.joints[i].name).q_index;
      const double lo = lower_[qi] + 0.03, hi = upper_[qi] - 0.03;
      if (x[i] < lo) c += 1e4 * (lo - x[i]) * (lo - x[i]);
      if (x[i] > hi) c += 1e4 * (x[i] - hi) * (x[i] - hi);
    }
    const Isometry3d T_object_palm = place(x).inverse();
    Vector3d radial[kTips], centre[kTips];
    for (int j = 0; j < kTips; ++j) {
      const Isometry3d& T_palm_tip = ws_.T_world_link[static_cast<std::size_t>(tips_[j])];
      centre[j] = T_object_palm * T_palm_tip.translation();
      // The tip's axis in the palm first: for a unit axis that is exactly a
      // column, so that the VDR hand's cost is bit for bit what it was.
      const Vector3d axis_palm = T_palm_tip.linear() * spec_.push_axis_link[j];
      const Vector3d axis = T_object_palm.linear() * axis_palm;
      const Vector3d r(centre[j].x(), centre[j].y(), 0);
      const double depth = kRadiusM + tip_radius_m_[j] - r.norm();
      const Vector3d inward = -r.normalized();
      const double theta = std::atan2(inward.cross(axis).norm(), inward.dot(axis));
      radial[j] = r.normalized();
      c += std::pow((depth - kTargetDepthM[j]) / 1e-4, 2) + std::pow(theta / 0.05, 2);
      const double rim = std::abs(centre[j].z()) - (kHalfLengthM - 0.015);
      if (rim > 0) c += 1e6 * rim * rim;
      if (print) {
        std::printf("%-16s overlap %.3f mm, theta %.2f deg, height %.1f mm, azimuth %.1f deg\n",
                    spec_.tips[j], depth * 1e3, theta * 180 / M_PI, centre[j].z() * 1e3,
                    std::atan2(r.y(), r.x()) * 180 / M_PI);
      }
    }
    c += std::pow((radial[0].dot(radial[1]) + 1) / 0.01, 2) +
         std::pow((radial[0].dot(radial[2]) + 1) / 0.01, 2);
    c += std::pow((centre[0].z() - 0.5 * (centre[1].z() + centre[2].z())) / 0.003, 2);
    double clearance = 1.0;
    for (const auto& s : samples_) {
      const Isometry3d T = T_object_palm * ws_.T_world_link[static_cast<std::size_t>(s.link)];
      for (const auto& p : s.points) {
        const Vector3d q = T * p;
        const double below_table = -kHalfLengthM + 0.008 - q.z();
        if (below_table > 0) c += std::pow(below_table / 0.001, 2);
        clearance = std::min(clearance, cylinder_signed_distance(q));
      }
    }
    if (clearance < 0.006) c += std::pow((0.006 - clearance) / 0.0005, 2);
    if (print) std::printf("other elements: %.2f mm or more from the cylinder\n", clearance * 1e3);
    return c;
  }

  // Nelder-Mead, `iterations` steps from x0.
  std::pair<std::vector<double>, double> minimise(const std::vector<double>& x0, int iterations) {
    const int n = static_cast<int>(x0.size());
    std::vector<std::vector<double>> s(static_cast<std::size_t>(n) + 1, x0);
    std::vector<double> f(static_cast<std::size_t>(n) + 1);
    for (int i = 0; i < n; ++i) s[i + 1][i] += i < joints_ ? 0.1 : (i < joints_ + 2 ? 0.01 : 0.05);
    for (int i = 0; i <= n; ++i) f[i] = cost(s[i]);
    for (int it = 0; it < iterations; ++it) {
      std::vector<int> order(static_cast<std::size_t>(n) + 1);
      for (int i = 0; i <= n; ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](int a, int b) { return f[a] < f[b]; });
      const auto s_old = s;
      const auto f_old = f;
      for (int i = 0; i <= n; ++i) {
        s[i] = s_old[order[i]];
        f[i] = f_old[order[i]];
      }
      std::vector<double> mid(static_cast<std::size_t>(n), 0.0);
      for (int i = 0; i < n; ++i) {
        for (int k = 0; k < n; ++k) mid[k] += s[i][k] / n;
      }
      auto along = [&](double t) {
        std::vector<double> y(static_cast<std::size_t>(n));
        for (int k = 0; k < n; ++k) y[k] = mid[k] + t * (s[n][k] - mid[k]);
        return y;
      };
      const auto reflected = along(-1);
      const double f_reflected = cost(reflected);
      if (f_reflected < f[0]) {
        const auto expanded = along(-2);
        const double f_expanded = cost(expanded);
        s[n] = f_expanded < f_reflected ? expanded : reflected;
        f[n] = std::min(f_expanded, f_reflected);
      } else if (f_reflected < f[n - 1]) {
        s[n] = reflected;
        f[n] = f_reflected;
      } else {
        const auto contracted = along(0.5);
        const double f_contracted = cost(contracted);
        if (f_contracted < f[n]) {
          s[n] = contracted;
          f[n] = f_contracted;
        } else {
          for (int i = 1; i <= n; ++i) {
            for (int k = 0; k < n; ++k) s[i][k] = s[0][k] + 0.5 * (s[i][k] - s[0][k]);
            f[i] = cost(s[i]);
          }
        }
      }
    }
    const auto best = std::min_element(f.begin(), f.end()) - f.begin();
    return {s[best], f[best]};
  }

  const vdr::kinematics::Workspace& workspace() const { return ws_; }
  int tip(int j) const { return tips_[j]; }

 private:
  HandSpec spec_;
  int joints_;
  vdr::model::Model hand_;
  vdr::kinematics::Workspace ws_;  // written by place()
  std::vector<LinkSamples> samples_;
  Eigen::VectorXd lower_, upper_;
  int tips_[kTips]{-1, -1, -1};
  double tip_radius_m_[kTips]{0, 0, 0};
};

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows while it runs
  HandSpec spec = vdr_hand_spec();
  unsigned seed = 1u;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: grasp_pose_design [--hand vdr_hand|four_finger] [seed]\n"
          "Finds the closed joints and the wrist pose of the side grasp of the section 7.2\n"
          "cylinder for a hand and prints them with the design residuals (default: vdr_hand,\n"
          "seed 1).\n");
      return 0;
    }
    if (std::strcmp(argv[i], "--hand") == 0 && i + 1 < argc) {
      const std::string name = argv[++i];
      if (name == "vdr_hand") {
        spec = vdr_hand_spec();
      } else if (name == "four_finger") {
        spec = four_finger_spec();
      } else {
        std::fprintf(stderr, "grasp_pose_design: --hand '%s': not vdr_hand or four_finger\n",
                     name.c_str());
        return 2;
      }
      continue;
    }
    char* end = nullptr;
    const unsigned long value = std::strtoul(argv[i], &end, 10);
    if (end == argv[i] || *end != '\0') {
      std::fprintf(stderr, "grasp_pose_design: '%s' is neither --hand NAME nor a seed (--help)\n",
                   argv[i]);
      return 2;
    }
    seed = static_cast<unsigned>(value);
  }
  Design design(spec);
  const int joints = design.joints();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> best;
  double best_cost = 1e300;
  for (int start = 0; start < 40; ++start) {
    std::vector<double> x0;
    for (const auto& j : spec.joints) {
      x0.push_back(j.span > 0 ? j.lo + j.span * u(rng) : j.lo);
    }
    x0.push_back(0.05 + 0.1 * u(rng));
    x0.push_back(-0.03 - 0.07 * u(rng));
    x0.push_back(0.0);
    x0.push_back(0.0);
    auto r = design.minimise(x0, 3000);
    for (int k = 0; k < 3; ++k) r = design.minimise(r.first, 3000);
    if (r.second < best_cost) {
      best_cost = r.second;
      best = r.first;
      std::printf("start %d: cost %.4f\n", start, best_cost);
    }
  }
  // Rounded as the scenario writes them (joints and tilts to 1e-4 rad, the
  // centre to 1e-5 m); the wrist pose below is computed from these.
  for (int i = 0; i < design.unknowns(); ++i) {
    const double unit = i == joints || i == joints + 1 ? 1e-5 : 1e-4;
    best[i] = std::round(best[i] / unit) * unit;
  }
  std::printf("cost %.4f after rounding\n", design.cost(best, true));

  // Turn the hand about the axis so that the line from the thumb's contact to
  // the fingers' points along world -y: the contacts' plane is then x = 0.
  const Isometry3d T_palm_object = design.place(best);
  const Isometry3d T_object_palm = T_palm_object.inverse();
  Vector3d squeeze = Vector3d::Zero();
  for (int j = 0; j < kTips; ++j) {
    Vector3d p =
        T_object_palm *
        design.workspace().T_world_link[static_cast<std::size_t>(design.tip(j))].translation();
    p.z() = 0;
    squeeze += (j == 0 ? -1.0 : 0.5) * p.normalized();
  }
  const double heading = -M_PI / 2 - std::atan2(squeeze.y(), squeeze.x());
  Isometry3d T_world_object = Isometry3d::Identity();
  T_world_object.translation() = Vector3d(0, 0, kHalfLengthM);
  const Isometry3d T_world_palm =
      T_world_object * Eigen::AngleAxisd(heading, Vector3d::UnitZ()) * T_object_palm;
  const Eigen::Matrix3d& R = T_world_palm.linear();
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  std::printf("wrist: {position_m: [%.6f, %.6f, %.6f], rpy_rad: [%.6f, %.6f, %.6f]}\n",
              T_world_palm.translation().x(), T_world_palm.translation().y(),
              T_world_palm.translation().z(), std::atan2(R(2, 1), R(2, 2)), -std::asin(R(2, 0)),
              std::atan2(R(1, 0), R(0, 0)));
  std::printf("closed:\n");
  for (int i = 0; i < joints; ++i) std::printf("  %s: %.4f\n", spec.joints[i].name, best[i]);
  return 0;
}
