#pragma once
// Parameters of the stable grasping conditions (paper, section 5) and of the
// grasp cycle (section 6). Defaults match deploy/config/grasp.yaml; each one
// is explained in docs/grasp.md. YAML types never appear in this header.

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vdr::grasp {

// Raised for a parameter file that cannot be read or parsed, an unknown or
// duplicate key, a value of the wrong type or out of range. what() names the
// source (file name), the line and column when known, the key path and the
// problem, e.g. "grasp.yaml:12:11: timing.hold_s: must be >= 0, got -1".
class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which form of condition (b) gates the grasp (both are always reported).
enum class BalanceGate {
  // The paper's literal scalar form: | sum_j F_cj - |F_0| | <= tolerance.
  kLiteral,
  // Friction capacity: forces inside the linearised friction cones, with each
  // contact's normal component at most its current f_cj, can hold F_0 (force
  // and torque about the object's centre) with safety_factor to spare.
  kCapacity,
};

// "literal", "capacity".
std::string_view to_string(BalanceGate gate);
// Inverse of to_string(); nullopt for any other text.
std::optional<BalanceGate> balance_gate_from_string(std::string_view text);

struct Parameters {
  // The link the object is attached to. vdr-grasp takes it from the hand
  // description (docs/hand_model.md); a config's palm_link overrides that.
  std::string palm_link{"palm"};
  // A contact counts (for every condition) only with f_cj above this, N, >= 0.
  double min_contact_force_n{0.01};
  // Condition (a) needs at least this many contacts, >= 2.
  int min_contacts{2};
  // mu_j of a contact that does not carry one, >= 0.
  double default_mu{0.55};

  // Condition (a): contacts in a plane containing the central axis.
  double plane_tolerance_m{0.008};  // largest allowed distance from that plane, m, > 0
  // Smallest angular spread of the contacts about the axis, rad (150 deg).
  double min_spread_rad{2.6179938779914944};

  // Condition (b): balance with the external force F_0.
  BalanceGate balance_gate{BalanceGate::kCapacity};
  // F_0, world frame, N, non-zero; nullopt: the object's weight m g (downward).
  std::optional<Eigen::Vector3d> external_force_world_n;
  double literal_tolerance_n{0.5};     // tolerance of the literal form, N, > 0
  double capacity_safety_factor{1.0};  // > 0: capacity must reach this times |F_0|

  // Wrench space (beyond the paper).
  int cone_edges{8};               // edges of each linearised friction cone, >= 3
  double torque_length_m{0.0};     // torque scale, m, >= 0; 0: characteristic_length_m(object)
  bool gate_force_closure{false};  // force closure (and min_epsilon) also gate the grasp
  double min_epsilon{0.0};         // epsilon quality needed when gate_force_closure, >= 0
  // Report the last hull built while the primitive wrenches stay within
  // epsilon_tolerance of its wrenches and provably keep its verdict (see
  // HullReuse, docs/grasp.md "Reusing the hull"); with gate_force_closure only
  // identical wrenches reuse it, whatever epsilon_tolerance says.
  bool reuse_hull{true};
  double epsilon_tolerance{1e-3};  // >= 0, dimensionless (as epsilon); 0: identical only

  // Hysteresis of each gating margin, in that margin's unit, >= 0: the grasp
  // becomes stable when every margin is >= +h and stops being stable as soon
  // as one is < -h.
  double hysteresis_plane_m{0.001};
  double hysteresis_spread_rad{0.08726646259971647};  // 5 deg
  double hysteresis_balance_n{0.05};
  double hysteresis_friction{0.01};  // dimensionless (mu - tan theta)
  double hysteresis_epsilon{0.002};  // dimensionless (epsilon - min_epsilon)

  // Hold times, s, >= 0.
  double hold_s{0.1};           // stable this long in segment grasp -> attach
  double release_s{0.1};        // not stable this long while attached -> detach
  double contact_loss_s{0.05};  // no contact this long -> grasp/release segments end

  // Segment guards, m.
  double approach_distance_m{0.10};     // palm within this of the object -> approach, > 0
  double approach_exit_margin_m{0.02};  // back to move beyond approach_distance + this, >= 0
  double place_distance_m{0.02};        // bottom within this of the support -> place, > 0
  double place_exit_margin_m{0.01};     // lifted clear: beyond place_distance + this, > 0

  // The object when it is not held.
  double gravity_mps2{9.81};  // g, along world -z, > 0
  // At detach the object keeps the velocity it had with the palm (else it
  // falls from rest).
  bool inherit_release_velocity{false};
};

// Throws ParameterError, naming `source` and the offending key (as spelt in
// the YAML file), for any value that is not finite, out of range, or
// inconsistent.
void validate_parameters(const Parameters& parameters, std::string_view source);

// Parses YAML text (format in deploy/config/grasp.yaml and docs/grasp.md).
// Absent keys keep their defaults; unknown keys, duplicate keys and invalid
// values are refused. `source_name` is used in error messages.
Parameters parse_parameters(std::string_view yaml_text, std::string_view source_name);

// Reads and parses a YAML file; errors name `path`. Absent keys keep the
// values of `base` (a service passes the hand description's palm there).
Parameters load_parameters(const std::string& path, const Parameters& base = Parameters{});

}  // namespace vdr::grasp
