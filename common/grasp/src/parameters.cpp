#include <vdr/grasp/parameters.hpp>

#include <vdr/config/keys.hpp>

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>

namespace vdr::grasp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr std::array<std::string_view, 2> kGateNames{"literal", "capacity"};

using config::check_range;
using config::fail;
using config::for_each_entry;
using config::format_number;
using config::KeySet;
using config::Range;
using config::read_bool;
using config::read_integer;
using config::read_number;
using config::read_optional_vector;
using config::read_section;
using config::scalar_text;

Parameters parse_node(const YAML::Node& root, std::string_view source) {
  Parameters p;
  if (root.IsNull()) {
    validate_parameters(p, source);
    return p;
  }
  const auto number = [&](Range range) {
    return
        [range, source](const YAML::Node& value, const YAML::Mark& mark, const std::string& key) {
          return read_number(value, mark, range, source, key);
        };
  };
  const auto positive = number(Range::kPositive);
  const auto non_negative = number(Range::kNonNegative);

  static const KeySet kTop{
      "palm_link", "min_contact_force_n", "min_contacts", "default_mu", "plane", "balance",
      "wrench",    "hysteresis",          "timing",       "segments",   "fall"};
  for_each_entry(
      root, root.Mark(), source, "", &kTop,
      [&](const std::string& key, const YAML::Node& value, const YAML::Mark& mark) {
        if (key == "palm_link") {
          p.palm_link = scalar_text(value, mark, source, key);
          if (p.palm_link.empty()) fail(source, mark, key, "must not be empty");
        } else if (key == "min_contact_force_n") {
          p.min_contact_force_n = non_negative(value, mark, key);
        } else if (key == "min_contacts") {
          p.min_contacts = read_integer(value, mark, source, key);
        } else if (key == "default_mu") {
          p.default_mu = non_negative(value, mark, key);
        } else if (key == "plane") {
          read_section(value, mark, source, key, {"tolerance_m", "min_spread_deg"},
                       [&](const std::string& k, const YAML::Node& v, const YAML::Mark& m) {
                         if (k == "plane.tolerance_m") {
                           p.plane_tolerance_m = positive(v, m, k);
                         } else {
                           p.min_spread_rad = non_negative(v, m, k) * kDegToRad;
                         }
                       });
        } else if (key == "balance") {
          read_section(
              value, mark, source, key,
              {"gate", "external_force_n", "literal_tolerance_n", "capacity_safety_factor"},
              [&](const std::string& k, const YAML::Node& v, const YAML::Mark& m) {
                if (k == "balance.gate") {
                  const std::string text = scalar_text(v, m, source, k);
                  const auto gate = balance_gate_from_string(text);
                  if (!gate) fail(source, m, k, "must be literal or capacity, got '" + text + "'");
                  p.balance_gate = *gate;
                } else if (k == "balance.external_force_n") {
                  p.external_force_world_n = read_optional_vector(v, m, source, k);
                } else if (k == "balance.literal_tolerance_n") {
                  p.literal_tolerance_n = positive(v, m, k);
                } else {
                  p.capacity_safety_factor = positive(v, m, k);
                }
              });
        } else if (key == "wrench") {
          read_section(value, mark, source, key,
                       {"cone_edges", "torque_length_m", "gate_force_closure", "min_epsilon",
                        "reuse_hull", "epsilon_tolerance"},
                       [&](const std::string& k, const YAML::Node& v, const YAML::Mark& m) {
                         if (k == "wrench.cone_edges") {
                           p.cone_edges = read_integer(v, m, source, k);
                         } else if (k == "wrench.torque_length_m") {
                           p.torque_length_m = non_negative(v, m, k);
                         } else if (k == "wrench.gate_force_closure") {
                           p.gate_force_closure = read_bool(v, m, source, k);
                         } else if (k == "wrench.reuse_hull") {
                           p.reuse_hull = read_bool(v, m, source, k);
                         } else if (k == "wrench.epsilon_tolerance") {
                           p.epsilon_tolerance = non_negative(v, m, k);
                         } else {
                           p.min_epsilon = non_negative(v, m, k);
                         }
                       });
        } else if (key == "hysteresis") {
          read_section(value, mark, source, key,
                       {"plane_m", "spread_deg", "balance_n", "friction", "epsilon"},
                       [&](const std::string& k, const YAML::Node& v, const YAML::Mark& m) {
                         const double h = non_negative(v, m, k);
                         if (k == "hysteresis.plane_m") {
                           p.hysteresis_plane_m = h;
                         } else if (k == "hysteresis.spread_deg") {
                           p.hysteresis_spread_rad = h * kDegToRad;
                         } else if (k == "hysteresis.balance_n") {
                           p.hysteresis_balance_n = h;
                         } else if (k == "hysteresis.friction") {
                           p.hysteresis_friction = h;
                         } else {
                           p.hysteresis_epsilon = h;
                         }
                       });
        } else if (key == "timing") {
          read_section(value, mark, source, key, {"hold_s", "release_s", "contact_loss_s"},
                       [&](const std::string& k, const YAML::Node& v, const YAML::Mark& m) {
                         const double t = non_negative(v, m, k);
                         if (k == "timing.hold_s") {
                           p.hold_s = t;
                         } else if (k == "timing.release_s") {
                           p.release_s = t;
                         } else {
                           p.contact_loss_s = t;
                         }
                       });
        } else if (key == "segments") {
          read_section(value, mark, source, key,
                       {"approach_distance_m", "approach_exit_margin_m", "place_distance_m",
                        "place_exit_margin_m"},
                       [&](const std::string& k, const YAML::Node& v, const YAML::Mark& m) {
                         if (k == "segments.approach_distance_m") {
                           p.approach_distance_m = positive(v, m, k);
                         } else if (k == "segments.approach_exit_margin_m") {
                           p.approach_exit_margin_m = non_negative(v, m, k);
                         } else if (k == "segments.place_distance_m") {
                           p.place_distance_m = positive(v, m, k);
                         } else {
                           p.place_exit_margin_m = positive(v, m, k);
                         }
                       });
        } else {
          read_section(value, mark, source, key, {"gravity_mps2", "inherit_release_velocity"},
                       [&](const std::string& k, const YAML::Node& v, const YAML::Mark& m) {
                         if (k == "fall.gravity_mps2") {
                           p.gravity_mps2 = positive(v, m, k);
                         } else {
                           p.inherit_release_velocity = read_bool(v, m, source, k);
                         }
                       });
        }
      });
  validate_parameters(p, source);
  return p;
}

}  // namespace

std::string_view to_string(BalanceGate gate) {
  const auto i = static_cast<std::size_t>(gate);
  return i < kGateNames.size() ? kGateNames[i] : std::string_view{"unknown"};
}

std::optional<BalanceGate> balance_gate_from_string(std::string_view text) {
  for (std::size_t i = 0; i < kGateNames.size(); ++i) {
    if (kGateNames[i] == text) return static_cast<BalanceGate>(i);
  }
  return std::nullopt;
}

namespace {
void check_parameters(const Parameters& p, std::string_view source) {
  if (p.palm_link.empty()) fail(source, "palm_link", "must not be empty");
  check_range(p.min_contact_force_n, Range::kNonNegative, source, "min_contact_force_n");
  if (p.min_contacts < 2 || p.min_contacts > 64) {
    fail(source, "min_contacts",
         "must lie in [2, 64] (a plane through the axis needs two contacts), got " +
             std::to_string(p.min_contacts));
  }
  check_range(p.default_mu, Range::kNonNegative, source, "default_mu");

  check_range(p.plane_tolerance_m, Range::kPositive, source, "plane.tolerance_m");
  if (!std::isfinite(p.min_spread_rad) || p.min_spread_rad < 0.0 ||
      !(p.min_spread_rad < 2.0 * kPi)) {
    fail(source, "plane.min_spread_deg",
         "must lie in [0, 360), got " + format_number(p.min_spread_rad / kDegToRad));
  }

  if (!balance_gate_from_string(to_string(p.balance_gate))) {
    fail(source, "balance.gate",
         "unknown gate " + std::to_string(static_cast<int>(p.balance_gate)));
  }
  if (p.external_force_world_n) {
    if (!p.external_force_world_n->allFinite()) {
      fail(source, "balance.external_force_n", "must be finite");
    }
    if (!(p.external_force_world_n->norm() > 1e-9)) {
      fail(source, "balance.external_force_n",
           "must be non-zero (null: the object's weight); a load of 0 N gives condition (b) "
           "nothing to hold");
    }
  }
  check_range(p.literal_tolerance_n, Range::kPositive, source, "balance.literal_tolerance_n");
  check_range(p.capacity_safety_factor, Range::kPositive, source, "balance.capacity_safety_factor");

  if (p.cone_edges < 3 || p.cone_edges > 64) {
    fail(source, "wrench.cone_edges", "must lie in [3, 64], got " + std::to_string(p.cone_edges));
  }
  check_range(p.torque_length_m, Range::kNonNegative, source, "wrench.torque_length_m");
  check_range(p.min_epsilon, Range::kNonNegative, source, "wrench.min_epsilon");
  check_range(p.epsilon_tolerance, Range::kNonNegative, source, "wrench.epsilon_tolerance");

  check_range(p.hysteresis_plane_m, Range::kNonNegative, source, "hysteresis.plane_m");
  check_range(p.hysteresis_spread_rad, Range::kNonNegative, source, "hysteresis.spread_deg");
  check_range(p.hysteresis_balance_n, Range::kNonNegative, source, "hysteresis.balance_n");
  check_range(p.hysteresis_friction, Range::kNonNegative, source, "hysteresis.friction");
  check_range(p.hysteresis_epsilon, Range::kNonNegative, source, "hysteresis.epsilon");
  // A band as wide as the condition's whole range could never be entered.
  if (!(p.hysteresis_plane_m < p.plane_tolerance_m)) {
    fail(source, "hysteresis.plane_m",
         "must be below plane.tolerance_m (" + format_number(p.plane_tolerance_m) + " m), got " +
             format_number(p.hysteresis_plane_m));
  }
  if (!(p.min_spread_rad + p.hysteresis_spread_rad < 2.0 * kPi)) {
    fail(source, "hysteresis.spread_deg",
         "plane.min_spread_deg + hysteresis.spread_deg must be "
         "below 360");
  }
  if (p.balance_gate == BalanceGate::kLiteral &&
      !(p.hysteresis_balance_n < p.literal_tolerance_n)) {
    fail(source, "hysteresis.balance_n",
         "must be below balance.literal_tolerance_n (" + format_number(p.literal_tolerance_n) +
             " N) when balance.gate is literal, got " + format_number(p.hysteresis_balance_n));
  }

  check_range(p.hold_s, Range::kNonNegative, source, "timing.hold_s");
  check_range(p.release_s, Range::kNonNegative, source, "timing.release_s");
  check_range(p.contact_loss_s, Range::kNonNegative, source, "timing.contact_loss_s");

  check_range(p.approach_distance_m, Range::kPositive, source, "segments.approach_distance_m");
  check_range(p.approach_exit_margin_m, Range::kNonNegative, source,
              "segments.approach_exit_margin_m");
  check_range(p.place_distance_m, Range::kPositive, source, "segments.place_distance_m");
  check_range(p.place_exit_margin_m, Range::kPositive, source, "segments.place_exit_margin_m");

  check_range(p.gravity_mps2, Range::kPositive, source, "fall.gravity_mps2");
}
}  // namespace

void validate_parameters(const Parameters& p, std::string_view source) {
  try {
    check_parameters(p, source);
  } catch (const config::KeyError& e) {
    throw ParameterError(e.what());
  }
}

Parameters parse_parameters(std::string_view yaml_text, std::string_view source_name) {
  try {
    return parse_node(config::parse_document(yaml_text, source_name), source_name);
  } catch (const config::KeyError& e) {
    throw ParameterError(e.what());
  }
}

Parameters load_parameters(const std::string& path) {
  std::string text;
  try {
    text = config::read_file(path, "grasp parameter file");
  } catch (const config::KeyError& e) {
    throw ParameterError(e.what());
  }
  return parse_parameters(text, path);
}

}  // namespace vdr::grasp
