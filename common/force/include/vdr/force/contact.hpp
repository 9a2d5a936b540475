#pragma once
// One contact as the force model receives it, and what it computes for it.

#include <Eigen/Geometry>

#include <stdexcept>
#include <string>

namespace vdr::force {

// Raised for a contact sample that cannot be used: a non-finite time or pose,
// a normal or pushing axis that is not a unit vector, a negative depth, an
// empty name, or the same (link, object) twice in one cycle. what() names the
// contact ("index_tip/sphere") and the field.
class SampleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A sample whose deformation exceeds Parameters::max_deformation_m: a depth
// no contact between the bodies involved can have, so no force is made of it.
class DeformationError : public SampleError {
 public:
  using SampleError::SampleError;
};

struct ContactSample {
  std::string link;    // hand link touching; the fingertip frame for the paper modes
  std::string object;  // object (or support) touched
  // Source timestamp of the data this contact derives from (the glove sample),
  // s. The derivatives of eq. (5)-(6) use differences of these.
  double time_s{0.0};
  // True overlap along the normal, m, >= 0 (used by DeformationMode::kExact).
  double exact_depth_m{0.0};
  // Eq. (4): T = T_RO^-1 T_RF, the link frame in the object frame. For the
  // paper modes its origin is the centre of the fingertip sphere.
  Eigen::Isometry3d T_object_link{Eigen::Isometry3d::Identity()};
  // Unit contact normal, object frame, pointing from the object into the link.
  Eigen::Vector3d normal_object{Eigen::Vector3d::Zero()};
  // Unit axis, link frame, along which the fingertip pushes (out of the tip,
  // into the object): the direction of the total force F of Fig. 4.
  Eigen::Vector3d pushing_axis_link{Eigen::Vector3d::UnitZ()};
  // D_o of eq. (2), m, >= 0: distance from the object origin to the contact
  // surface (used by the paper modes).
  double object_surface_distance_m{0.0};
};

// How the sample of this cycle entered the contact's history.
enum class SampleStatus {
  // First sample of a contact that was absent from the previous, recent cycle:
  // the surface was reached within the last nominal step (x_0 = 0).
  kEntry,
  // First sample of a history without rate information: the very first cycle,
  // a cycle long after the previous one, or a step longer than max_step_s
  // within a contact. xdot = xddot = 0.
  kColdStart,
  // Sample 2 onwards of a history.
  kContinued,
  // Timestamp not after the contact's previous sample: the sample was
  // discarded and the result is the previous one, unchanged.
  kRejected,
};

struct ContactForceResult {
  std::string link;
  std::string object;
  double x_m{0.0};             // deformation, >= 0 (eq. 2 or exact overlap)
  double xdot_mps{0.0};        // eq. (5) on the source timestamps
  double xddot_mps2{0.0};      // true (non-uniform) second difference, see eq. (6)
  double normal_force_n{0.0};  // f = max(0, m xddot + b xdot + k x), eq. (1)
  double theta_rad{0.0};       // friction angle of Fig. 4, capped at max_friction_angle
  double total_force_n{0.0};   // F = f / cos(theta)
  double mu{0.0};              // static friction coefficient of this contact
  bool cone_satisfied{false};  // tan(theta) <= mu, eq. (8), and theta not capped
  int samples{0};              // samples in the current history of this contact
  SampleStatus status{SampleStatus::kColdStart};
  // Unit pushing axis in the object frame: T_object_link rotation applied to
  // pushing_axis_link.
  Eigen::Vector3d pushing_axis_object{Eigen::Vector3d::Zero()};
  // F as a vector, object frame, N: total_force_n along pushing_axis_object
  // (the force the link exerts on the object).
  Eigen::Vector3d force_object_n{Eigen::Vector3d::Zero()};
};

}  // namespace vdr::force
