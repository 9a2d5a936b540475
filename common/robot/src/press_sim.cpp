#include <vdr/robot/press_sim.hpp>
#include <vdr/robot/robot_sim.hpp>  // RobotError

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <sstream>
#include <vector>

namespace vdr::robot {

namespace {

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string vec(const Eigen::Vector3d& v) {
  return number(v.x()) + " " + number(v.y()) + " " + number(v.z());
}

std::string placement(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return "pos=\"" + vec(T.translation()) + "\" quat=\"" + number(q.w()) + " " + number(q.x()) +
         " " + number(q.y()) + " " + number(q.z()) + "\"";
}

std::string link_body(const std::string& link) { return "hand/" + link; }
std::string joint_name(const std::string& joint) { return "joint/" + joint; }
constexpr const char* kTipGeom = "tip";
constexpr const char* kObjectBody = "object";
constexpr const char* kObjectGeom = "object";

const model::Shape& sphere_of(const model::Model& model, const model::Link& link,
                              const std::string& role) {
  for (const model::Shape& s : link.collisions) {
    if (s.geometry.kind == model::Geometry::Kind::kSphere) return s;
  }
  throw RobotError("press: " + role + " link '" + link.name + "' of " + model.source() +
                   " has no sphere collision element");
}

// The contact rows of the tip-object contact, or -1 when there is none.
int contact_row(const mjData* d, int* contact_index) {
  for (int i = 0; i < d->ncon; ++i) {
    if (d->contact[i].efc_address >= 0) {
      *contact_index = i;
      return d->contact[i].efc_address;
    }
  }
  return -1;
}

}  // namespace

struct PressSim::Impl {
  model::Model hand;
  PressParameters p;
  std::string mjcf;
  mjModel* m{nullptr};
  mjData* d{nullptr};
  int tip_geom{-1};
  std::vector<int> qpos_of_q;  // per q entry
  std::vector<int> eq_of_q;    // per q entry: its joint equality
  std::vector<double> eq_k;    // per q entry: K * I of the equality's reference
  std::vector<double> eq_b;    // per q entry: B
  double impedance{0.0};
  double diag_approx{0.0};

  explicit Impl(const model::Model& h) : hand(h) {}
  ~Impl() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }
};

PressSim::PressSim(const model::Model& hand, const std::string& tip_link,
                   const model::Model& object, const Eigen::Isometry3d& T_world_object,
                   const Eigen::VectorXd& q_start, const PressParameters& p)
    : impl_(std::make_unique<Impl>(hand)) {
  Impl& s = *impl_;
  s.p = p;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!(positive(p.timestep_s) && p.timestep_s <= 0.01) || !positive(p.stiffness_n_per_m) ||
      !positive(p.damping_n_s_per_m) ||
      !(std::isfinite(p.contact_inertia_kg) && p.contact_inertia_kg >= 0.0) ||
      !positive(p.tracking_frequency_rad_s) ||
      !(p.tracking_impedance > 0.0 && p.tracking_impedance < 1.0) || !positive(p.joint_armature) ||
      !positive(p.default_link_mass_kg) || !positive(p.solver_tolerance)) {
    throw RobotError(
        "press parameters: timestep in (0, 0.01] s; k, b, tracking frequency, armature, link "
        "mass and solver tolerance > 0; contact inertia >= 0; tracking impedance "
        "in (0, 1)");
  }
  if (p.tracking_frequency_rad_s * p.timestep_s > 0.5) {
    throw RobotError("press parameters: tracking frequency " + number(p.tracking_frequency_rad_s) +
                     " rad/s is too high for the " + number(p.timestep_s) +
                     " s step (at most 0.5 / step)");
  }
  const int tip_index = hand.link_index(tip_link);
  if (tip_index < 0) throw RobotError("press: no link '" + tip_link + "' in " + hand.source());
  if (object.links().size() != 1) {
    throw RobotError("press: object " + object.source() + " must be a one-link model");
  }
  if (q_start.size() != hand.num_positions() || !q_start.allFinite()) {
    throw RobotError("press: q_start needs " + std::to_string(hand.num_positions()) +
                     " finite joint positions, got " + std::to_string(q_start.size()));
  }
  if (!T_world_object.matrix().allFinite()) throw RobotError("press: object pose is not finite");
  const model::Shape& tip_sphere =
      sphere_of(hand, hand.links()[static_cast<std::size_t>(tip_index)], "tip");
  const model::Shape& object_sphere = sphere_of(object, object.root(), "object");

  // The hand: bodies and joints as in the URDF, the palm part of the world;
  // only the tip carries a collision geom (nothing else may touch the sphere,
  // which the force validation checks on the whole hand).
  std::ostringstream world;
  const std::function<void(int)> write_link = [&](int index) {
    const model::Link& link = hand.links()[static_cast<std::size_t>(index)];
    const double mass = link.mass_kg > 0.0 ? link.mass_kg : p.default_link_mass_kg;
    const model::Joint* joint = link.parent_joint < 0
                                    ? nullptr
                                    : &hand.joints()[static_cast<std::size_t>(link.parent_joint)];
    world << "<body name=\"" << link_body(link.name) << "\" "
          << placement(joint == nullptr ? Eigen::Isometry3d::Identity() : joint->T_parent_joint)
          << ">\n";
    if (joint != nullptr && joint->type != model::JointType::kFixed) {
      world << "<joint name=\"" << joint_name(joint->name) << "\" type=\""
            << (joint->type == model::JointType::kPrismatic ? "slide" : "hinge") << "\" axis=\""
            << vec(joint->axis) << "\" armature=\"" << number(p.joint_armature) << "\"/>\n";
    }
    // A small solid sphere's inertia: the joints' tracking holds the motion,
    // so the distribution hardly matters; the mass is the URDF's.
    const double inertia = 0.4 * mass * 0.005 * 0.005;
    world << "<inertial pos=\"0 0 0\" mass=\"" << number(mass) << "\" diaginertia=\""
          << number(inertia) << " " << number(inertia) << " " << number(inertia) << "\"/>\n";
    if (index == tip_index) {
      world << "<geom name=\"" << kTipGeom << "\" type=\"sphere\" size=\""
            << number(tip_sphere.geometry.radius_m) << "\" " << placement(tip_sphere.T_link_shape)
            << " contype=\"0\" conaffinity=\"0\"/>\n";
    }
    for (int child : link.child_links) write_link(child);
    world << "</body>\n";
  };
  write_link(0);
  world << "<body name=\"" << kObjectBody << "\" " << placement(T_world_object) << ">\n"
        << "<geom name=\"" << kObjectGeom << "\" type=\"sphere\" size=\""
        << number(object_sphere.geometry.radius_m) << "\" " << placement(object_sphere.T_link_shape)
        << " contype=\"0\" conaffinity=\"0\"/>\n</body>\n";

  // Placeholders: the contact's solref and solimp are set once the model
  // tells what its regulariser starts from (below).
  const std::string solimp_eq =
      number(p.tracking_impedance) + " " + number(p.tracking_impedance) + " 0.001 0.5 2";
  const double w = p.tracking_frequency_rad_s;
  std::ostringstream doc;
  doc << "<mujoco model=\"vdr_press\">\n"
      << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "<option timestep=\"" << number(p.timestep_s)
      << "\" gravity=\"0 0 0\" integrator=\"Euler\" solver=\"Newton\" iterations=\"200\" "
         "tolerance=\""
      << number(p.solver_tolerance) << "\"/>\n"
      << "<worldbody>\n"
      << world.str() << "</worldbody>\n<contact>\n<pair geom1=\"" << kTipGeom << "\" geom2=\""
      << kObjectGeom << "\" condim=\"1\" solref=\"" << number(-p.stiffness_n_per_m) << " "
      << number(-p.damping_n_s_per_m) << "\" solimp=\"0.5 0.5 0.001 0.5 2\"/>\n</contact>\n"
      << "<equality>\n";
  // Every actuated joint follows its reference; <mimic> joints their driver.
  for (int j : hand.actuated_joints()) {
    const model::Joint& joint = hand.joints()[static_cast<std::size_t>(j)];
    doc << "<joint name=\"" << joint_name(joint.name) << "\" joint1=\"" << joint_name(joint.name)
        << "\" polycoef=\"0 0 0 0 0\" solref=\"" << number(-w * w) << " " << number(-2.0 * w)
        << "\" solimp=\"" << solimp_eq << "\"/>\n";
  }
  for (int j : hand.mimic_joints()) {
    const model::Joint& joint = hand.joints()[static_cast<std::size_t>(j)];
    const model::Joint& driver = hand.joints()[static_cast<std::size_t>(joint.mimic->joint)];
    doc << "<joint joint1=\"" << joint_name(joint.name) << "\" joint2=\"" << joint_name(driver.name)
        << "\" polycoef=\"" << number(joint.mimic->offset) << " " << number(joint.mimic->multiplier)
        << " 0 0 0\" solref=\"" << number(-w * w) << " " << number(-2.0 * w) << "\" solimp=\""
        << solimp_eq << "\"/>\n";
  }
  doc << "</equality>\n</mujoco>\n";
  s.mjcf = doc.str();

  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kFile = "vdr_press.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(s.mjcf.size())) != 0) {
    throw RobotError("press: MuJoCo's virtual file system is full");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kFile)], s.mjcf.data(), s.mjcf.size());
  char error[1024] = {0};
  s.m = mj_loadXML(kFile, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (s.m == nullptr) {
    throw RobotError("press: MuJoCo refused the world built from " + hand.source() + ": " + error);
  }
  s.d = mj_makeData(s.m);
  s.tip_geom = mj_name2id(s.m, mjOBJ_GEOM, kTipGeom);
  const int object_body = mj_name2id(s.m, mjOBJ_BODY, kObjectBody);
  for (int j : hand.actuated_joints()) {
    const std::string name = joint_name(hand.joints()[static_cast<std::size_t>(j)].name);
    s.qpos_of_q.push_back(s.m->jnt_qposadr[mj_name2id(s.m, mjOBJ_JOINT, name.c_str())]);
    s.eq_of_q.push_back(mj_name2id(s.m, mjOBJ_EQUALITY, name.c_str()));
  }

  // The start posture, mimic joints included.
  for (int j = 0; j < static_cast<int>(hand.joints().size()); ++j) {
    const model::Joint& joint = hand.joints()[static_cast<std::size_t>(j)];
    if (joint.type == model::JointType::kFixed) continue;
    const int id = mj_name2id(s.m, mjOBJ_JOINT, joint_name(joint.name).c_str());
    double q = 0.0;
    if (joint.q_index >= 0) {
      q = q_start[joint.q_index];
    } else if (joint.mimic) {
      // Drivers come first in mimic_joints(), so a chain resolves in order.
      const model::Joint* k = &joint;
      double scale = 1.0, offset = 0.0;
      while (k->mimic) {
        offset += scale * k->mimic->offset;
        scale *= k->mimic->multiplier;
        k = &hand.joints()[static_cast<std::size_t>(k->mimic->joint)];
      }
      q = offset + scale * (k->q_index >= 0 ? q_start[k->q_index] : 0.0);
    }
    s.d->qpos[s.m->jnt_qposadr[id]] = q;
  }
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q_start.size());
  set_joint_reference(q_start, zero, zero);
  mj_forward(s.m, s.d);

  // The joint equalities' reference, as MuJoCo computes it from solref and
  // solimp: a_ref = -B v - K I r. Read back rather than re-derived, so the
  // feed-forward matches the engine whatever its scaling conventions.
  s.eq_k.assign(s.eq_of_q.size(), 0.0);
  s.eq_b.assign(s.eq_of_q.size(), 0.0);
  for (int i = 0; i < s.d->nefc; ++i) {
    if (s.d->efc_type[i] != mjCNSTR_EQUALITY) continue;
    for (std::size_t q = 0; q < s.eq_of_q.size(); ++q) {
      if (s.d->efc_id[i] != s.eq_of_q[q]) continue;
      s.eq_k[q] = s.d->efc_KBIP[4 * i] * s.d->efc_KBIP[4 * i + 2];
      s.eq_b[q] = s.d->efc_KBIP[4 * i + 1];
    }
  }
  for (std::size_t q = 0; q < s.eq_of_q.size(); ++q) {
    if (!(s.eq_k[q] > 0.0)) throw RobotError("press: MuJoCo made no row for a joint's tracking");
  }
  set_joint_reference(q_start, zero, zero);

  // The contact's regulariser is R = (1 - d) / d * A, with A MuJoCo's
  // approximation of the row's inverse inertia (from the model at qpos0, so a
  // constant of the model). Read A from a contact made on purpose: the object
  // moved onto the tip for one evaluation, then put back.
  mjtNum saved_pos[3];
  for (int k = 0; k < 3; ++k) saved_pos[k] = s.m->body_pos[3 * object_body + k];
  const double reach = tip_sphere.geometry.radius_m + object_sphere.geometry.radius_m;
  const Eigen::Vector3d object_offset =
      T_world_object.linear() * object_sphere.T_link_shape.translation();
  for (int k = 0; k < 3; ++k) {
    s.m->body_pos[3 * object_body + k] =
        s.d->geom_xpos[3 * s.tip_geom + k] + (k == 0 ? 0.5 * reach : 0.0) - object_offset[k];
  }
  const auto probe = [&s]() {
    mj_forward(s.m, s.d);
    int contact = -1;
    const int row = contact_row(s.d, &contact);
    if (row < 0) throw RobotError("press: MuJoCo made no contact between tip and object");
    return row;
  };
  int row = probe();
  s.diag_approx = s.d->efc_diagApprox[row];

  // MuJoCo 2.2 turns solref = (-k', -b') and solimp dmin = dmax = d into
  // a_ref = -B v - K I r with K = k' / d^2, B = b' / d, I = d, and
  // R = (1 - d) / d * A. The force (a_ref - a) / R is then
  //   f = k' / ((1 - d) A) delta + b' / ((1 - d) A) delta_dot + d / ((1 - d) A) delta_ddot.
  double scale = 1.0;
  if (p.contact_inertia_kg > 0.0) {
    // 1 / R = M: d = M A / (1 + M A), and solref scaled by d / M keeps k and b.
    const double ma = p.contact_inertia_kg * s.diag_approx;
    s.impedance = ma / (1.0 + ma);
    scale = s.impedance / p.contact_inertia_kg;
  } else {
    // solref = (-k, -b) as given: (1 - d) A = 1 kg^-1, and 1 / R = d kg.
    s.impedance = 1.0 - 1.0 / s.diag_approx;
  }
  if (!(s.impedance >= mjMINIMP && s.impedance <= mjMAXIMP)) {
    throw RobotError("press: the contact needs impedance " + number(s.impedance) +
                     ", outside MuJoCo's range [" + number(mjMINIMP) + ", " + number(mjMAXIMP) +
                     "], for a row whose inverse inertia is " + number(s.diag_approx) +
                     " 1/kg: choose another contact inertia");
  }
  s.m->pair_solref[0] = -p.stiffness_n_per_m * scale;
  s.m->pair_solref[1] = -p.damping_n_s_per_m * scale;
  s.m->pair_solimp[0] = s.impedance;  // dmin = dmax: constant
  s.m->pair_solimp[1] = s.impedance;
  // The law as MuJoCo now computes it must be the one asked for; a MuJoCo
  // with other conventions stops here rather than validating something else.
  row = probe();
  const double R = s.d->efc_R[row];
  const double law_k = s.d->efc_KBIP[4 * row] * s.d->efc_KBIP[4 * row + 2] / R;
  const double law_b = s.d->efc_KBIP[4 * row + 1] / R;
  const double aref = -s.d->efc_KBIP[4 * row + 1] * s.d->efc_vel[row] -
                      s.d->efc_KBIP[4 * row] * s.d->efc_KBIP[4 * row + 2] * s.d->efc_pos[row];
  if (std::abs(law_k - p.stiffness_n_per_m) > 1e-9 * p.stiffness_n_per_m ||
      std::abs(law_b - p.damping_n_s_per_m) > 1e-9 * p.damping_n_s_per_m ||
      std::abs(aref - s.d->efc_aref[row]) > 1e-9 * (std::abs(aref) + 1.0)) {
    throw RobotError("press: MuJoCo's contact law came out as k = " + number(law_k) +
                     " N/m, b = " + number(law_b) + " N s/m (a_ref " + number(s.d->efc_aref[row]) +
                     " against -B v - K I r = " + number(aref) + ") instead of " +
                     number(p.stiffness_n_per_m) + ", " + number(p.damping_n_s_per_m));
  }
  for (int k = 0; k < 3; ++k) s.m->body_pos[3 * object_body + k] = saved_pos[k];
  mj_forward(s.m, s.d);
}

PressSim::~PressSim() = default;
PressSim::PressSim(PressSim&&) noexcept = default;
PressSim& PressSim::operator=(PressSim&&) noexcept = default;

const std::string& PressSim::mjcf() const { return impl_->mjcf; }
double PressSim::time_s() const { return impl_->d->time; }
double PressSim::contact_impedance() const { return impl_->impedance; }
double PressSim::contact_diag_approx() const { return impl_->diag_approx; }
double PressSim::contact_solref_stiffness() const { return -impl_->m->pair_solref[0]; }
double PressSim::contact_solref_damping() const { return -impl_->m->pair_solref[1]; }

void PressSim::set_joint_reference(const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
                                   const Eigen::VectorXd& q_ddot) {
  Impl& s = *impl_;
  const Eigen::Index n = static_cast<Eigen::Index>(s.qpos_of_q.size());
  if (q.size() != n || q_dot.size() != n || q_ddot.size() != n) {
    throw RobotError("press: joint reference needs " + std::to_string(n) + " entries");
  }
  if (!q.allFinite() || !q_dot.allFinite() || !q_ddot.allFinite()) {
    throw RobotError("press: joint reference is not finite");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    // On the trajectory (r = q - c = 0 at the reference's own velocity), the
    // target c shifted by (q_ddot + B q_dot) / (K I) makes a_ref equal the
    // trajectory's acceleration: the reference drives the joint along it
    // instead of lagging (the row's velocity is q_dot, not q_dot - c_dot).
    const double shift =
        s.eq_k.empty() || s.eq_k[k] == 0.0 ? 0.0 : (q_ddot[i] + s.eq_b[k] * q_dot[i]) / s.eq_k[k];
    s.m->eq_data[mjNEQDATA * s.eq_of_q[k]] = q[i] + shift;
  }
}

void PressSim::step(int steps) {
  Impl& s = *impl_;
  for (int i = 0; i < steps; ++i) mj_step(s.m, s.d);
  if (s.d->warning[mjWARN_BADQACC].number > 0) {
    throw RobotError("press: the physics diverged at t = " + number(s.d->time) +
                     " s: lower the tracking frequency or the time step");
  }
}

PressContact PressSim::contact() {
  Impl& s = *impl_;
  mj_forward(s.m, s.d);
  PressContact c;
  int index = -1;
  const int row = contact_row(s.d, &index);
  if (row < 0) return c;
  const mjContact& con = s.d->contact[index];
  mjtNum f[6];
  mj_contactForce(s.m, s.d, index, f);
  c.active = true;
  c.depth_m = -con.dist;
  c.depth_rate_mps = -s.d->efc_vel[row];
  c.normal_force_n = f[0];
  // MuJoCo's normal points from geom1 (the tip) to geom2 (the object).
  c.normal_world = -Eigen::Vector3d(con.frame[0], con.frame[1], con.frame[2]);
  const double K = s.d->efc_KBIP[4 * row];
  const double B = s.d->efc_KBIP[4 * row + 1];
  const double I = s.d->efc_KBIP[4 * row + 2];
  const double R = s.d->efc_R[row];
  c.impedance = I;
  c.law_stiffness_n_per_m = K * I / R;
  c.law_damping_n_s_per_m = B / R;
  c.law_inertia_kg = 1.0 / R;
  // Only while the row pushes: clamped at 0, the force is not (a_ref - a) / R.
  if (s.d->efc_force[row] > 0.0) c.inertial_force_n = s.d->efc_aref[row] / R - s.d->efc_force[row];
  return c;
}

Eigen::VectorXd PressSim::joint_positions() const {
  const Impl& s = *impl_;
  Eigen::VectorXd q(static_cast<Eigen::Index>(s.qpos_of_q.size()));
  for (std::size_t i = 0; i < s.qpos_of_q.size(); ++i) {
    q[static_cast<Eigen::Index>(i)] = s.d->qpos[s.qpos_of_q[i]];
  }
  return q;
}

Eigen::Vector3d PressSim::tip_centre_world() const {
  const Impl& s = *impl_;
  return Eigen::Vector3d(s.d->geom_xpos[3 * s.tip_geom], s.d->geom_xpos[3 * s.tip_geom + 1],
                         s.d->geom_xpos[3 * s.tip_geom + 2]);
}

}  // namespace vdr::robot
