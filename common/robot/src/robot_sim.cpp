#include <vdr/robot/robot_sim.hpp>

#include <vdr/collision/mesh.hpp>

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <sstream>
#include <utility>

namespace vdr::robot {

namespace {

// MJCF names: hand links, hand joints, bodies; the prefixes keep a link and
// an object of the same name apart.
std::string link_body(const std::string& link) { return "hand/" + link; }
std::string joint_name(const std::string& joint) { return "joint/" + joint; }
std::string body_name(const std::string& body) { return "body/" + body; }
constexpr const char* kWristTarget = "wrist_target";

std::string number(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string vec(const Eigen::Vector3d& v) {
  return number(v.x()) + " " + number(v.y()) + " " + number(v.z());
}

// pos and quat attributes of a pose.
std::string placement(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return "pos=\"" + vec(T.translation()) + "\" quat=\"" + number(q.w()) + " " + number(q.x()) +
         " " + number(q.y()) + " " + number(q.z()) + "\"";
}

// Collision groups: hand geoms touch bodies, never each other (the kinematic
// model keeps the fingers apart, as in the virtual environment); bodies touch
// the hand and each other.
constexpr const char* kHandGroups = "contype=\"1\" conaffinity=\"2\"";
constexpr const char* kBodyGroups = "contype=\"2\" conaffinity=\"3\"";

class MjcfWriter {
 public:
  // One <geom> per collision element of `link`; its mass shared among them.
  void geoms(const model::Link& link, const std::string& owner, const char* groups, double mass_kg,
             std::ostringstream& out) {
    const double per_geom = link.collisions.empty() ? 0.0 : mass_kg / link.collisions.size();
    int n = 0;
    for (const model::Shape& shape : link.collisions) {
      const model::Geometry& g = shape.geometry;
      out << "<geom name=\"" << owner << "/" << n++ << "\" " << placement(shape.T_link_shape) << " "
          << groups << " mass=\"" << number(per_geom) << "\" ";
      switch (g.kind) {
        case model::Geometry::Kind::kSphere:
          out << "type=\"sphere\" size=\"" << number(g.radius_m) << "\"";
          break;
        case model::Geometry::Kind::kBox:
          out << "type=\"box\" size=\"" << vec(0.5 * g.box_size_m) << "\"";
          break;
        case model::Geometry::Kind::kCylinder:
          out << "type=\"cylinder\" size=\"" << number(g.radius_m) << " "
              << number(0.5 * g.length_m) << "\"";
          break;
        case model::Geometry::Kind::kMesh: {
          // MuJoCo collides a mesh through its convex hull: its vertices are enough.
          const collision::TriangleMesh mesh = collision::read_mesh_file(g.mesh_path, g.mesh_scale);
          const std::string asset = "mesh" + std::to_string(assets_.size());
          std::ostringstream vertices;
          for (const Eigen::Vector3d& v : mesh.vertices_m) vertices << vec(v) << " ";
          assets_.push_back("<mesh name=\"" + asset + "\" vertex=\"" + vertices.str() + "\"/>");
          out << "type=\"mesh\" mesh=\"" << asset << "\"";
          break;
        }
      }
      out << "/>\n";
    }
  }

  const std::vector<std::string>& assets() const { return assets_; }

 private:
  std::vector<std::string> assets_;
};

}  // namespace

struct RobotSim::Impl {
  model::Model hand;
  SimParameters parameters;
  std::string mjcf;
  mjModel* m{nullptr};
  mjData* d{nullptr};
  std::vector<int> link_body_ids;  // per hand link
  std::vector<int> actuated_qpos;  // per q entry: qpos address of its joint
  std::vector<int> actuated_dof;   // per q entry: dof address
  std::vector<int> actuator_ids;   // per q entry
  int wrist_mocap{-1};
  std::map<std::string, int, std::less<>> body_ids;  // SimBody name -> MuJoCo body
  std::vector<int> link_of_body;                     // MuJoCo body -> hand link, -1 for others
  std::vector<std::string> name_of_body;             // MuJoCo body -> SimBody name, "" for others

  explicit Impl(const model::Model& h) : hand(h) {}
  ~Impl() {
    if (d != nullptr) mj_deleteData(d);
    if (m != nullptr) mj_deleteModel(m);
  }

  int body_id(const std::string& name) const {
    const auto it = body_ids.find(name);
    if (it == body_ids.end()) throw RobotError("no body '" + name + "' in the robot's world");
    return it->second;
  }
};

RobotSim::RobotSim(const model::Model& hand, const Eigen::Isometry3d& T_world_wrist,
                   const std::vector<SimBody>& bodies, const SimParameters& p)
    : impl_(std::make_unique<Impl>(hand)) {
  Impl& s = *impl_;
  s.parameters = p;
  if (!(p.timestep_s > 0.0 && p.timestep_s <= 0.01) || !(p.friction > 0.0) || !(p.joint_kp > 0.0) ||
      !(p.joint_kv >= 0.0) || !(p.default_link_mass_kg > 0.0) ||
      !(p.wrist_time_constant_s >= 2.0 * p.timestep_s) || !std::isfinite(p.gravity_m_s2)) {
    throw RobotError(
        "robot parameters: timestep in (0, 0.01] s, friction, kp and link mass > 0, kv >= 0, "
        "wrist time constant >= 2 time steps");
  }
  if (!T_world_wrist.matrix().allFinite()) throw RobotError("robot: wrist pose is not finite");

  MjcfWriter writer;
  std::ostringstream world;
  world << "<body name=\"" << kWristTarget << "\" mocap=\"true\" " << placement(T_world_wrist)
        << "/>\n";
  // The hand: links as nested bodies, parents before children (Model order).
  const std::function<void(int)> write_link = [&](int index) {
    const model::Link& link = hand.links()[static_cast<std::size_t>(index)];
    const double mass = link.mass_kg > 0.0 ? link.mass_kg : p.default_link_mass_kg;
    if (link.parent_joint < 0) {
      world << "<body name=\"" << link_body(link.name) << "\" " << placement(T_world_wrist)
            << ">\n<freejoint name=\"hand_base\"/>\n";
    } else {
      const model::Joint& joint = hand.joints()[static_cast<std::size_t>(link.parent_joint)];
      world << "<body name=\"" << link_body(link.name) << "\" " << placement(joint.T_parent_joint)
            << ">\n";
      if (joint.type != model::JointType::kFixed) {
        world << "<joint name=\"" << joint_name(joint.name) << "\" type=\""
              << (joint.type == model::JointType::kPrismatic ? "slide" : "hinge") << "\" axis=\""
              << vec(joint.axis) << "\" armature=\"" << number(p.joint_armature) << "\" damping=\""
              << number(joint.mimic ? 0.0 : p.joint_kv) << "\"";
        if (joint.type != model::JointType::kContinuous) {
          world << " limited=\"true\" range=\"" << number(joint.lower) << " " << number(joint.upper)
                << "\"";
        }
        world << "/>\n";
      }
    }
    // A link without collision elements still carries its mass.
    if (link.collisions.empty()) {
      world << "<inertial pos=\"0 0 0\" mass=\"" << number(mass)
            << "\" diaginertia=\"1e-7 1e-7 1e-7\"/>\n";
    }
    writer.geoms(link, link_body(link.name), kHandGroups, mass, world);
    for (int child : link.child_links) write_link(child);
    world << "</body>\n";
  };
  try {
    write_link(0);
    for (const SimBody& b : bodies) {
      if (b.model == nullptr || b.model->links().size() != 1 ||
          b.model->root().collisions.empty()) {
        throw RobotError("robot: body '" + b.name +
                         "' needs a one-link model with collision elements");
      }
      if (!b.T_world_body.matrix().allFinite()) {
        throw RobotError("robot: body '" + b.name + "': pose is not finite");
      }
      world << "<body name=\"" << body_name(b.name) << "\" " << placement(b.T_world_body) << ">\n";
      if (!b.fixed) world << "<freejoint/>\n";
      const double mass = b.model->total_mass_kg() > 0.0 ? b.model->total_mass_kg() : 0.1;
      writer.geoms(b.model->root(), body_name(b.name), kBodyGroups, mass, world);
      world << "</body>\n";
    }
  } catch (const collision::CollisionError& e) {
    throw RobotError(std::string("robot: ") + e.what());
  }

  std::ostringstream doc;
  doc << "<mujoco model=\"vdr_robot\">\n"
      << "<compiler angle=\"radian\" inertiafromgeom=\"true\" boundmass=\"1e-5\" "
         "boundinertia=\"1e-9\"/>\n"
      << "<option timestep=\"" << number(p.timestep_s) << "\" gravity=\"0 0 "
      << number(-p.gravity_m_s2) << "\" cone=\"elliptic\" impratio=\"10\"/>\n"
      << "<default><geom condim=\"4\" friction=\"" << number(p.friction)
      << " 0.005 0.0001\"/></default>\n<asset>\n";
  for (const std::string& a : writer.assets()) doc << a << "\n";
  doc << "</asset>\n<worldbody>\n" << world.str() << "</worldbody>\n<equality>\n";
  doc << "<weld body1=\"" << kWristTarget << "\" body2=\"" << link_body(hand.root().name)
      << "\" solref=\"" << number(p.wrist_time_constant_s) << " 1\"/>\n";
  for (int j : hand.mimic_joints()) {
    const model::Joint& joint = hand.joints()[static_cast<std::size_t>(j)];
    const model::Joint& driver = hand.joints()[static_cast<std::size_t>(joint.mimic->joint)];
    doc << "<joint joint1=\"" << joint_name(joint.name) << "\" joint2=\"" << joint_name(driver.name)
        << "\" polycoef=\"" << number(joint.mimic->offset) << " " << number(joint.mimic->multiplier)
        << " 0 0 0\"/>\n";
  }
  doc << "</equality>\n<actuator>\n";
  for (int j : hand.actuated_joints()) {
    const model::Joint& joint = hand.joints()[static_cast<std::size_t>(j)];
    doc << "<position name=\"" << joint_name(joint.name) << "\" joint=\"" << joint_name(joint.name)
        << "\" kp=\"" << number(p.joint_kp) << "\"/>\n";
  }
  doc << "</actuator>\n</mujoco>\n";
  s.mjcf = doc.str();

  // MuJoCo reads files: hand it the document through its virtual file system.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kFile = "vdr_robot.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kFile, static_cast<int>(s.mjcf.size())) != 0) {
    throw RobotError("robot: MuJoCo's virtual file system is full");
  }
  const int file = mj_findFileVFS(vfs.get(), kFile);
  std::memcpy(vfs->filedata[file], s.mjcf.data(), s.mjcf.size());
  char error[1024] = {0};
  s.m = mj_loadXML(kFile, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (s.m == nullptr) {
    throw RobotError("robot: MuJoCo refused the world built from " + hand.source() + ": " + error);
  }
  s.d = mj_makeData(s.m);

  s.link_of_body.assign(static_cast<std::size_t>(s.m->nbody), -1);
  s.name_of_body.assign(static_cast<std::size_t>(s.m->nbody), "");
  for (const model::Link& link : hand.links()) {
    const int id = mj_name2id(s.m, mjOBJ_BODY, link_body(link.name).c_str());
    s.link_body_ids.push_back(id);
    s.link_of_body[static_cast<std::size_t>(id)] = link.index;
  }
  for (const SimBody& b : bodies) {
    const int id = mj_name2id(s.m, mjOBJ_BODY, body_name(b.name).c_str());
    s.body_ids[b.name] = id;
    s.name_of_body[static_cast<std::size_t>(id)] = b.name;
  }
  for (int j : hand.actuated_joints()) {
    const std::string name = joint_name(hand.joints()[static_cast<std::size_t>(j)].name);
    const int jid = mj_name2id(s.m, mjOBJ_JOINT, name.c_str());
    s.actuated_qpos.push_back(s.m->jnt_qposadr[jid]);
    s.actuated_dof.push_back(s.m->jnt_dofadr[jid]);
    s.actuator_ids.push_back(mj_name2id(s.m, mjOBJ_ACTUATOR, name.c_str()));
  }
  s.wrist_mocap = s.m->body_mocapid[mj_name2id(s.m, mjOBJ_BODY, kWristTarget)];
  mj_forward(s.m, s.d);
}

RobotSim::~RobotSim() = default;
RobotSim::RobotSim(RobotSim&&) noexcept = default;
RobotSim& RobotSim::operator=(RobotSim&&) noexcept = default;

const std::string& RobotSim::mjcf() const { return impl_->mjcf; }
const model::Model& RobotSim::hand() const { return impl_->hand; }
double RobotSim::time_s() const { return impl_->d->time; }

void RobotSim::set_wrist_target(const Eigen::Isometry3d& T) {
  if (!T.matrix().allFinite()) throw RobotError("robot: wrist target is not finite");
  Impl& s = *impl_;
  const Eigen::Quaterniond q(T.linear());
  for (int k = 0; k < 3; ++k) s.d->mocap_pos[3 * s.wrist_mocap + k] = T.translation()[k];
  s.d->mocap_quat[4 * s.wrist_mocap + 0] = q.w();
  s.d->mocap_quat[4 * s.wrist_mocap + 1] = q.x();
  s.d->mocap_quat[4 * s.wrist_mocap + 2] = q.y();
  s.d->mocap_quat[4 * s.wrist_mocap + 3] = q.z();
}

void RobotSim::set_joint_targets(const Eigen::VectorXd& q) {
  Impl& s = *impl_;
  if (q.size() != s.hand.num_positions()) {
    throw RobotError("robot: " + std::to_string(q.size()) + " joint targets for " +
                     std::to_string(s.hand.num_positions()) + " actuated joints");
  }
  if (!q.allFinite()) throw RobotError("robot: a joint target is not finite");
  const Eigen::VectorXd lo = s.hand.lower_limits();
  const Eigen::VectorXd hi = s.hand.upper_limits();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    s.d->ctrl[s.actuator_ids[static_cast<std::size_t>(i)]] = std::clamp(q[i], lo[i], hi[i]);
  }
}

void RobotSim::step(int steps) {
  Impl& s = *impl_;
  for (int i = 0; i < steps; ++i) mj_step(s.m, s.d);
  // Unstable settings end in NaN; MuJoCo resets and warns instead of failing.
  if (s.d->warning[mjWARN_BADQACC].number > 0) {
    throw RobotError("robot: the physics diverged (bad accelerations) at t = " + number(s.d->time) +
                     " s: lower the gains or the time step");
  }
}

Eigen::VectorXd RobotSim::joint_positions() const {
  const Impl& s = *impl_;
  Eigen::VectorXd q(static_cast<Eigen::Index>(s.actuated_qpos.size()));
  for (std::size_t i = 0; i < s.actuated_qpos.size(); ++i) {
    q[static_cast<Eigen::Index>(i)] = s.d->qpos[s.actuated_qpos[i]];
  }
  return q;
}

Eigen::VectorXd RobotSim::joint_velocities() const {
  const Impl& s = *impl_;
  Eigen::VectorXd v(static_cast<Eigen::Index>(s.actuated_dof.size()));
  for (std::size_t i = 0; i < s.actuated_dof.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = s.d->qvel[s.actuated_dof[i]];
  }
  return v;
}

namespace {
Eigen::Isometry3d pose_of(const mjData* d, int body) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    T.translation()[r] = d->xpos[3 * body + r];
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = d->xmat[9 * body + 3 * r + c];
  }
  return T;
}
}  // namespace

std::vector<Eigen::Isometry3d> RobotSim::link_poses() const {
  const Impl& s = *impl_;
  std::vector<Eigen::Isometry3d> out;
  out.reserve(s.link_body_ids.size());
  for (int id : s.link_body_ids) out.push_back(pose_of(s.d, id));
  return out;
}

Eigen::Isometry3d RobotSim::body_pose(const std::string& name) const {
  return pose_of(impl_->d, impl_->body_id(name));
}

Eigen::Matrix<double, 6, 1> RobotSim::body_twist(const std::string& name) const {
  const Impl& s = *impl_;
  mjtNum v[6];
  mj_objectVelocity(s.m, s.d, mjOBJ_BODY, s.body_id(name), v, 0);
  Eigen::Matrix<double, 6, 1> twist;
  twist << v[3], v[4], v[5], v[0], v[1], v[2];  // MuJoCo: angular first
  return twist;
}

std::vector<LinkContact> RobotSim::link_contacts() const {
  const Impl& s = *impl_;
  std::vector<LinkContact> out;
  for (int i = 0; i < s.d->ncon; ++i) {
    const mjContact& c = s.d->contact[i];
    int b1 = s.m->geom_bodyid[c.geom1];
    int b2 = s.m->geom_bodyid[c.geom2];
    if (s.link_of_body[static_cast<std::size_t>(b1)] < 0) std::swap(b1, b2);
    const int link = s.link_of_body[static_cast<std::size_t>(b1)];
    const std::string& other = s.name_of_body[static_cast<std::size_t>(b2)];
    if (link < 0 || other.empty()) continue;
    mjtNum f[6];
    mj_contactForce(s.m, s.d, i, f);
    LinkContact lc;
    lc.link = link;
    lc.body = other;
    lc.normal_force_n = f[0];
    lc.point_world_m = Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
    out.push_back(std::move(lc));
  }
  return out;
}

}  // namespace vdr::robot
