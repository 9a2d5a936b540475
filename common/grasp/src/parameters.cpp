#include <vdr/grasp/parameters.hpp>

#include <vdr/core/enum_names.hpp>
#include <vdr/yaml/fields.hpp>

#include <cmath>

namespace vdr::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr auto kGateNames = core::enum_names<BalanceGate>("literal", "capacity");
static_assert(kGateNames.size() == static_cast<std::size_t>(BalanceGate::kCapacity) + 1);

using yaml::Bounds;
using yaml::format_number;
using yaml::Reader;

// Physical ranges: a value beyond them is no grasp anyone means and would be
// acted on (a 1e308 N tolerance makes every grasp balanced).
constexpr Bounds kForce{0.0, 1e4, "N"};
constexpr Bounds kMu{0.0, 10.0, ""};
constexpr Bounds kDistance{0.0, 10.0, "m"};
constexpr Bounds kPositiveDistance{1e-6, 10.0, "m"};
constexpr Bounds kDegrees{0.0, 360.0, "deg"};
constexpr Bounds kEpsilon{0.0, 1.0, ""};
constexpr Bounds kTime{0.0, 3600.0, "s"};
constexpr double kMaxExternalForceN = 1e4;

// An integer that must lie in [low, high]; `why` explains the bounds.
yaml::Field<Parameters> bounded_integer(std::string key, int Parameters::*member, int low, int high,
                                        std::string why) {
  yaml::Field<Parameters> field = yaml::integer_field(key, member);
  field.check = [=](const Reader& r, const Parameters& p) {
    if (p.*member < low || p.*member > high) {
      r.fail(key, "must lie in [" + std::to_string(low) + ", " + std::to_string(high) + "]" + why +
                      ", got " + std::to_string(p.*member));
    }
  };
  return field;
}

// The file's keys, in the order they are checked.
const yaml::ParameterFile<Parameters, ParameterError>& file() {
  using P = Parameters;
  using F = yaml::Field<P>;
  const auto number = [](std::string key, double P::*member, Bounds bounds) {
    return yaml::number_field(std::move(key), member, bounds);
  };
  static const std::vector<F> kFields{
      F{"palm_link",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.palm_link = r.scalar(v, path);
          if (p.palm_link.empty()) r.fail(v, path, "must not be empty");
        },
        [](const Reader& r, const P& p) {
          if (p.palm_link.empty()) r.fail("palm_link", "must not be empty");
        }},
      number("min_contact_force_n", &P::min_contact_force_n, kForce),
      bounded_integer("min_contacts", &P::min_contacts, 2, 64,
                      " (a plane through the axis needs two contacts)"),
      number("default_mu", &P::default_mu, kMu),

      number("plane.tolerance_m", &P::plane_tolerance_m, kPositiveDistance),
      F{"plane.min_spread_deg",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.min_spread_rad = r.number(v, path, kDegrees) * kDegToRad;
        },
        [](const Reader& r, const P& p) {
          if (!std::isfinite(p.min_spread_rad) || p.min_spread_rad < 0.0 ||
              !(p.min_spread_rad < 2.0 * kPi)) {
            r.fail("plane.min_spread_deg",
                   "must lie in [0, 360), got " + format_number(p.min_spread_rad / kDegToRad));
          }
        }},

      F{"balance.gate",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          const std::string text = r.scalar(v, path);
          const auto gate = kGateNames.parse(text);
          if (!gate) r.fail(v, path, "must be literal or capacity, got '" + text + "'");
          p.balance_gate = *gate;
        },
        [](const Reader& r, const P& p) {
          if (!kGateNames.parse(kGateNames(p.balance_gate))) {
            r.fail("balance.gate",
                   "unknown gate " + std::to_string(static_cast<int>(p.balance_gate)));
          }
        }},
      F{"balance.external_force_n",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          if (v.IsNull()) {
            p.external_force_world_n.reset();
          } else {
            p.external_force_world_n = r.vector3(v, path);
          }
        },
        [](const Reader& r, const P& p) {
          if (!p.external_force_world_n) return;
          if (!p.external_force_world_n->allFinite()) {
            r.fail("balance.external_force_n", "must be finite");
          }
          if (!(p.external_force_world_n->norm() <= kMaxExternalForceN)) {
            r.fail("balance.external_force_n",
                   "|F| " + format_number(p.external_force_world_n->norm()) + " outside [0, " +
                       format_number(kMaxExternalForceN) + "] N");
          }
          if (!(p.external_force_world_n->norm() > 1e-9)) {
            r.fail("balance.external_force_n",
                   "must be non-zero (null: the object's weight); a load of 0 N gives condition "
                   "(b) nothing to hold");
          }
        }},
      number("balance.literal_tolerance_n", &P::literal_tolerance_n, Bounds{1e-6, 1e4, "N"}),
      number("balance.capacity_safety_factor", &P::capacity_safety_factor, Bounds{1e-3, 1e3, ""}),

      bounded_integer("wrench.cone_edges", &P::cone_edges, 3, 64, ""),
      number("wrench.torque_length_m", &P::torque_length_m, kDistance),
      yaml::boolean_field("wrench.gate_force_closure", &P::gate_force_closure),
      number("wrench.min_epsilon", &P::min_epsilon, kEpsilon),
      yaml::boolean_field("wrench.reuse_hull", &P::reuse_hull),
      number("wrench.epsilon_tolerance", &P::epsilon_tolerance, kEpsilon),

      // A band as wide as the condition's whole range could never be entered.
      F{"hysteresis.plane_m",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.hysteresis_plane_m = r.number(v, path, kDistance);
        },
        [](const Reader& r, const P& p) {
          r.check_range(p.hysteresis_plane_m, kDistance, "hysteresis.plane_m");
          if (!(p.hysteresis_plane_m < p.plane_tolerance_m)) {
            r.fail("hysteresis.plane_m", "must be below plane.tolerance_m (" +
                                             format_number(p.plane_tolerance_m) + " m), got " +
                                             format_number(p.hysteresis_plane_m));
          }
        }},
      F{"hysteresis.spread_deg",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.hysteresis_spread_rad = r.number(v, path, kDegrees) * kDegToRad;
        },
        [](const Reader& r, const P& p) {
          r.check_range(p.hysteresis_spread_rad / kDegToRad, kDegrees, "hysteresis.spread_deg");
          if (!(p.min_spread_rad + p.hysteresis_spread_rad < 2.0 * kPi)) {
            r.fail("hysteresis.spread_deg",
                   "plane.min_spread_deg + hysteresis.spread_deg must be below 360");
          }
        }},
      F{"hysteresis.balance_n",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.hysteresis_balance_n = r.number(v, path, kForce);
        },
        [](const Reader& r, const P& p) {
          r.check_range(p.hysteresis_balance_n, kForce, "hysteresis.balance_n");
          if (p.balance_gate == BalanceGate::kLiteral &&
              !(p.hysteresis_balance_n < p.literal_tolerance_n)) {
            r.fail("hysteresis.balance_n", "must be below balance.literal_tolerance_n (" +
                                               format_number(p.literal_tolerance_n) +
                                               " N) when balance.gate is literal, got " +
                                               format_number(p.hysteresis_balance_n));
          }
        }},
      number("hysteresis.friction", &P::hysteresis_friction, kMu),
      number("hysteresis.epsilon", &P::hysteresis_epsilon, kEpsilon),

      number("timing.hold_s", &P::hold_s, kTime),
      number("timing.release_s", &P::release_s, kTime),
      number("timing.contact_loss_s", &P::contact_loss_s, kTime),

      number("segments.approach_distance_m", &P::approach_distance_m, kPositiveDistance),
      number("segments.approach_exit_margin_m", &P::approach_exit_margin_m, kDistance),
      number("segments.place_distance_m", &P::place_distance_m, kPositiveDistance),
      number("segments.place_exit_margin_m", &P::place_exit_margin_m, kPositiveDistance),

      number("fall.gravity_mps2", &P::gravity_mps2, Bounds{1e-3, 1e3, "m/s^2"}),
      yaml::boolean_field("fall.inherit_release_velocity", &P::inherit_release_velocity),
  };
  static const yaml::ParameterFile<Parameters, ParameterError> kFile{kFields};
  return kFile;
}

}  // namespace

std::string_view to_string(BalanceGate gate) { return kGateNames(gate); }

std::optional<BalanceGate> balance_gate_from_string(std::string_view text) {
  return kGateNames.parse(text);
}

void validate_parameters(const Parameters& p, std::string_view source) {
  file().validate(p, source);
}

Parameters parse_parameters(std::string_view text, std::string_view source) {
  return file().parse(text, source);
}

Parameters load_parameters(const std::string& path, const Parameters& base) {
  return file().load(path, base);
}

}  // namespace vdr::grasp
