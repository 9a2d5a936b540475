#pragma once
// Parameters of the virtual contact force (paper, eq. 1-6) and of the friction
// check (eq. 7-8), with the paper's section 7.1 values as defaults. YAML types
// never appear in this header.

#include <Eigen/Core>

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace vdr::force {

// Raised for a parameter file that cannot be read or parsed, an unknown key,
// a value of the wrong type or out of range. what() names the source (file
// name), the line and column when known, the key path and the problem, e.g.
// "force.yaml:4:20: stiffness_n_per_m: must be > 0, got -5".
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How the deformation x of a contact is obtained (docs/force.md, "Modes").
enum class DeformationMode {
  // Eq. (2) as printed: x = R_f + D_o - T_x, where T_x is the component of
  // the fingertip centre (T_object_link translation) along
  // Parameters::paper_axis_object. Exact only when the fingertip centre lies
  // on that axis (T_y = T_z = 0 for the default +x).
  kPaper,
  // x = R_f + D_o - |T_p|: eq. (2) with the projection replaced by the
  // distance of the fingertip centre from the object origin. Exact for a
  // spherical object centred at its origin with radius D_o (the paper's
  // section 7.1 experiment) in every direction of approach.
  kPaperRadial,
  // x = ContactSample::exact_depth_m, the true overlap along the contact
  // normal supplied by the collision stage.
  kExact,
};

// "paper", "paper_radial", "exact".
std::string_view to_string(DeformationMode mode);
// Inverse of to_string(); nullopt for any other text.
std::optional<DeformationMode> deformation_mode_from_string(std::string_view text);

struct Parameters {
  // t of eq. (5)-(6), s: the nominal sampling step of the contacts. The
  // derivatives use the samples' own timestamps; t is used only where no time
  // difference exists yet (the first sample of a contact that has just begun).
  double nominal_step_s{0.01};
  double mass_kg{0.1};                // m of eq. (1), >= 0
  double damping_n_s_per_m{1000.0};   // b of eq. (1), >= 0
  double stiffness_n_per_m{10000.0};  // k of eq. (1), > 0
  double fingertip_radius_m{0.006};   // R_f of eq. (2), > 0
  // A deformation x deeper than this (m) is not a contact the model can mean
  // (a depth of 1e30 m would become 2.5e35 N): the sample is rejected
  // (DeformationError), not turned into a force.
  double max_deformation_m{0.1};
  DeformationMode mode{DeformationMode::kExact};
  // Unit vector, object frame: the object axis that points towards the
  // fingertip, along which kPaper measures T_x. +x reproduces eq. (2).
  Eigen::Vector3d paper_axis_object{Eigen::Vector3d::UnitX()};
  // A step between two samples of one contact longer than this (s) means the
  // history is stale (lost samples, a stalled source): the contact restarts
  // its history without rate information. Must exceed nominal_step_s.
  double max_step_s{0.05};
  // The friction angle theta is capped here (rad, in (0, pi/2)) so that
  // F = f / cos(theta) stays finite; a capped contact violates the cone.
  // Must exceed atan(mu) of every configured mu.
  double max_friction_angle_rad{85.0 * 3.14159265358979323846 / 180.0};
  // Static friction coefficient mu_j of eq. (7)-(8), >= 0: the default and
  // its overrides (see friction_coefficient() for the precedence).
  double mu{0.55};
  std::map<std::string, double, std::less<>> mu_by_link;
  std::map<std::string, double, std::less<>> mu_by_object;
  std::map<std::pair<std::string, std::string>, double> mu_by_link_object;
};

// mu of the contact between `link` and `object`: the link/object pair entry
// if there is one; else, when both the link and the object have an entry, the
// smaller of the two (friction is a property of the pair of surfaces, and the
// cone check guards grasp stability, so the conservative value wins); else the
// link's or the object's entry; else Parameters::mu.
double friction_coefficient(const Parameters& parameters, std::string_view link,
                            std::string_view object);

// Throws ParameterError, naming `source` and the offending key (as spelt in
// the YAML file), for any value that is not finite, out of range, or
// inconsistent with another (max_step_s <= nominal_step_s, a mu whose cone is
// wider than max_friction_angle).
void validate_parameters(const Parameters& parameters, std::string_view source);

// Parses YAML text (format in deploy/config/force.yaml and docs/force.md).
// Keys that are absent keep their defaults; unknown keys, duplicate keys and
// invalid values are refused. `source_name` is used in error messages.
Parameters parse_parameters(std::string_view yaml_text, std::string_view source_name);

// Reads and parses a YAML file; errors name `path`.
Parameters load_parameters(const std::string& path);

}  // namespace vdr::force
