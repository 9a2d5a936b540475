#include <vdr/grasp/object_frame.hpp>

#include <cmath>
#include <stdexcept>
#include <utility>

namespace vdr::grasp {
namespace {

// Gaps within this of zero count as touching the support, m: round-off of
// poses near 1 m, far below any physical tolerance.
constexpr double kTouchM = 1e-10;

void check_pose(const Eigen::Isometry3d& T, std::string_view name) {
  if (!T.matrix().allFinite()) throw InputError(std::string{name} + ": non-finite entry");
  const Eigen::Matrix3d R = T.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
      R.determinant() < 0.0) {
    throw InputError(std::string{name} + ": rotation is not orthonormal and right-handed");
  }
}

}  // namespace

ObjectFrame::ObjectFrame(ObjectModel model, const Eigen::Isometry3d& T_world_object,
                         double gravity_mps2)
    : model_(std::move(model)),
      gravity_mps2_(gravity_mps2),
      T_parent_object_(T_world_object),
      T_world_object_(T_world_object) {
  validate_object_model(model_);
  check_pose(T_world_object, "T_world_object");
  if (!std::isfinite(gravity_mps2) || !(gravity_mps2 > 0.0)) {
    throw InputError("gravity_mps2: must be a finite number > 0");
  }
}

void ObjectFrame::attach(std::string palm_link, const Eigen::Isometry3d& T_world_palm,
                         double time_s) {
  if (attached_) throw std::logic_error("ObjectFrame::attach: already attached to " + parent_);
  if (palm_link.empty()) throw InputError("palm link: name must not be empty");
  check_pose(T_world_palm, "T_world_palm");
  parent_ = std::move(palm_link);
  T_parent_object_ = T_world_palm.inverse(Eigen::Isometry) * T_world_object_;
  attached_ = true;
  resting_ = false;
  velocity_world_mps_.setZero();
  last_follow_time_s_ = time_s;
}

void ObjectFrame::follow(const Eigen::Isometry3d& T_world_palm, double time_s) {
  if (!attached_) throw std::logic_error("ObjectFrame::follow: not attached");
  check_pose(T_world_palm, "T_world_palm");
  const Eigen::Isometry3d T_world_object = T_world_palm * T_parent_object_;
  const double dt = time_s - last_follow_time_s_;
  if (dt > 0.0) {
    velocity_world_mps_ = (T_world_object.translation() - T_world_object_.translation()) / dt;
    last_follow_time_s_ = time_s;
  }
  T_world_object_ = T_world_object;
}

std::optional<Landing> ObjectFrame::detach(double time_s, const SupportState& support,
                                           bool inherit_velocity) {
  if (!attached_) throw std::logic_error("ObjectFrame::detach: not attached");
  attached_ = false;
  parent_ = std::string{kWorldFrame};
  T_parent_object_ = T_world_object_;
  const Eigen::Vector3d v0 = inherit_velocity ? velocity_world_mps_ : Eigen::Vector3d::Zero();
  const double gap = bottom_gap_m(support);
  if (gap < -kTouchM) {
    rest_lifted(-gap);
    return Landing{time_s, -gap, 0.0};
  }
  if (gap <= kTouchM && v0.z() <= 0.0) {
    rest_lifted(0.0);
    return Landing{time_s, 0.0, 0.0};
  }
  start_fall(time_s, v0);
  return std::nullopt;
}

std::optional<Landing> ObjectFrame::step(double time_s, const SupportState& support) {
  if (attached_) throw std::logic_error("ObjectFrame::step: attached, use follow()");
  if (resting_) {
    const double gap = bottom_gap_m(support);
    if (gap < -kTouchM) {
      rest_lifted(-gap);
      return Landing{time_s, -gap, 0.0};
    }
    if (gap <= kTouchM) return std::nullopt;
    start_fall(time_s, Eigen::Vector3d::Zero());
    return std::nullopt;
  }

  // Falling. Relative to the top the bottom is at
  // gap(tau) = gap0 + v0z tau - g tau^2 / 2, gap0 measured at the fall's start.
  const double tau = std::max(0.0, time_s - fall_start_time_s_);
  const Eigen::Vector3d g_world(0.0, 0.0, -gravity_mps2_);
  const Eigen::Vector3d& p0 = fall_start_position_world_;
  const Eigen::Vector3d& v0 = fall_start_velocity_world_mps_;
  const double depth = lowest_point_depth_m(model_, T_world_object_.linear());
  const double centre_offset_z = (T_world_object_.linear() * model_.centre_object).z();
  const double gap0 = p0.z() + centre_offset_z - depth - support.top_z_m;
  const double gap = gap0 + v0.z() * tau - 0.5 * gravity_mps2_ * tau * tau;
  if (gap > kTouchM) {
    T_world_object_.translation() = p0 + v0 * tau + 0.5 * g_world * tau * tau;
    T_parent_object_ = T_world_object_;
    velocity_world_mps_ = v0 + g_world * tau;
    return std::nullopt;
  }
  // The bottom reached the top within this step. gap is concave in tau and
  // positive at the start (unless the support rose above the starting point,
  // when it lands now), so the crossing is the quadratic's positive root.
  double tau_land = tau;
  if (gap0 > 0.0) {
    const double discriminant = v0.z() * v0.z() + 2.0 * gravity_mps2_ * gap0;
    tau_land = std::min(tau, (v0.z() + std::sqrt(discriminant)) / gravity_mps2_);
  }
  Eigen::Vector3d p = p0 + v0 * tau_land + 0.5 * g_world * tau_land * tau_land;
  // Exactly on the top, not merely to the root's round-off.
  p.z() = support.top_z_m + depth - centre_offset_z;
  T_world_object_.translation() = p;
  T_parent_object_ = T_world_object_;
  resting_ = true;
  velocity_world_mps_.setZero();
  return Landing{fall_start_time_s_ + tau_land, 0.0, std::max(0.0, gap0)};
}

double ObjectFrame::bottom_gap_m(const SupportState& support) const {
  const Eigen::Vector3d centre = T_world_object_ * model_.centre_object;
  return centre.z() - lowest_point_depth_m(model_, T_world_object_.linear()) - support.top_z_m;
}

ObjectState ObjectFrame::state(const SupportState& support) const {
  ObjectState s;
  s.parent = parent_;
  s.T_parent_object = T_parent_object_;
  s.T_world_object = T_world_object_;
  s.linear_velocity_world_mps = velocity_world_mps_;
  s.attached = attached_;
  s.resting = resting_;
  s.bottom_gap_m = bottom_gap_m(support);
  return s;
}

ObjectFrame::Snapshot ObjectFrame::snapshot() const {
  Snapshot s;
  s.parent = parent_;
  s.T_parent_object = T_parent_object_;
  s.T_world_object = T_world_object_;
  s.velocity_world_mps = velocity_world_mps_;
  s.attached = attached_;
  s.resting = resting_;
  s.last_follow_time_s = last_follow_time_s_;
  s.fall_start_time_s = fall_start_time_s_;
  s.fall_start_position_world = fall_start_position_world_;
  s.fall_start_velocity_world_mps = fall_start_velocity_world_mps_;
  return s;
}

void ObjectFrame::restore(const Snapshot& s) {
  check_pose(s.T_parent_object, "T_parent_object");
  check_pose(s.T_world_object, "T_world_object");
  const auto finite = [](const Eigen::Vector3d& v, std::string_view name) {
    if (!v.allFinite()) throw InputError(std::string{name} + ": non-finite entry");
  };
  finite(s.velocity_world_mps, "velocity_world_mps");
  finite(s.fall_start_position_world, "fall_start_position_world");
  finite(s.fall_start_velocity_world_mps, "fall_start_velocity_world_mps");
  if (!std::isfinite(s.last_follow_time_s) || !std::isfinite(s.fall_start_time_s)) {
    throw InputError("last_follow_time_s, fall_start_time_s: must be finite");
  }
  if (s.attached) {
    if (s.parent.empty() || s.parent == kWorldFrame) {
      throw InputError("parent: attached to '" + s.parent + "', which is not a palm link");
    }
    if (s.resting) throw InputError("resting: an attached object cannot be resting");
  } else if (s.parent != kWorldFrame) {
    throw InputError("parent: '" + s.parent + "' while not attached (must be world)");
  }
  // The world pose is derived from the relative one while attached; they
  // must agree wherever it is not (under the world both are the same pose).
  if (!s.attached && !s.T_parent_object.isApprox(s.T_world_object, 1e-12)) {
    throw InputError("T_parent_object: differs from T_world_object under the world");
  }
  parent_ = s.parent;
  T_parent_object_ = s.T_parent_object;
  T_world_object_ = s.T_world_object;
  velocity_world_mps_ = s.velocity_world_mps;
  attached_ = s.attached;
  resting_ = s.resting;
  last_follow_time_s_ = s.last_follow_time_s;
  fall_start_time_s_ = s.fall_start_time_s;
  fall_start_position_world_ = s.fall_start_position_world;
  fall_start_velocity_world_mps_ = s.fall_start_velocity_world_mps;
}

void ObjectFrame::rest_lifted(double lift_m) {
  T_world_object_.translation().z() += lift_m;
  T_parent_object_ = T_world_object_;
  resting_ = true;
  velocity_world_mps_.setZero();
}

void ObjectFrame::start_fall(double time_s, const Eigen::Vector3d& velocity_world_mps) {
  resting_ = false;
  fall_start_time_s_ = time_s;
  fall_start_position_world_ = T_world_object_.translation();
  fall_start_velocity_world_mps_ = velocity_world_mps;
  velocity_world_mps_ = velocity_world_mps;
}

}  // namespace vdr::grasp
