#include <vdr/force/parameters.hpp>

#include <vdr/config/keys.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

namespace vdr::force {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::array<std::string_view, 3> kModeNames{"paper", "paper_radial", "exact"};

using config::check_range;
using config::fail;
using config::for_each_entry;
using config::format_number;
using config::KeySet;
using config::Range;
using config::read_name;
using config::read_number;
using config::scalar_text;

Eigen::Vector3d read_axis(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                          std::string_view key) {
  const std::string text = scalar_text(node, at, source, key);
  static const std::array<std::pair<std::string_view, Eigen::Vector3d>, 9> kAxes{{
      {"x", Eigen::Vector3d::UnitX()},
      {"+x", Eigen::Vector3d::UnitX()},
      {"-x", -Eigen::Vector3d::UnitX()},
      {"y", Eigen::Vector3d::UnitY()},
      {"+y", Eigen::Vector3d::UnitY()},
      {"-y", -Eigen::Vector3d::UnitY()},
      {"z", Eigen::Vector3d::UnitZ()},
      {"+z", Eigen::Vector3d::UnitZ()},
      {"-z", -Eigen::Vector3d::UnitZ()},
  }};
  for (const auto& [name, axis] : kAxes) {
    if (name == text) return axis;
  }
  fail(source, at, key, "must be one of +x, -x, +y, -y, +z, -z, got '" + text + "'");
}

void read_mu_table(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                   const std::string& key, std::map<std::string, double, std::less<>>& table) {
  table.clear();
  if (node.IsNull()) return;
  for_each_entry(node, at, source, key, nullptr,
                 [&](const std::string& entry_key, const YAML::Node& mu, const YAML::Mark& mark) {
                   const std::string name = entry_key.substr(key.size() + 1);
                   if (name.empty()) fail(source, mark, entry_key, "empty name");
                   table[name] = read_number(mu, mark, Range::kNonNegative, source, entry_key);
                 });
}

// friction.pairs: a sequence of {link, object, mu}.
void read_mu_pairs(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                   const std::string& key, Parameters& p) {
  p.mu_by_link_object.clear();
  if (node.IsNull()) return;
  if (!node.IsSequence()) fail(source, at, key, "must be a sequence of {link, object, mu}");
  static const KeySet kPairKeys{"link", "object", "mu"};
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string item_key = key + "[" + std::to_string(i) + "]";
    std::optional<std::string> link;
    std::optional<std::string> object;
    std::optional<double> mu;
    for_each_entry(
        item, item.Mark(), source, item_key, &kPairKeys,
        [&](const std::string& field_key, const YAML::Node& field, const YAML::Mark& mark) {
          if (field_key == item_key + ".link") {
            link = read_name(field, mark, source, field_key);
          } else if (field_key == item_key + ".object") {
            object = read_name(field, mark, source, field_key);
          } else {
            mu = read_number(field, mark, Range::kNonNegative, source, field_key);
          }
        });
    if (!link || !object || !mu) {
      fail(source, item.Mark(), item_key, "needs all of link, object and mu");
    }
    if (!p.mu_by_link_object.emplace(std::make_pair(*link, *object), *mu).second) {
      fail(source, item.Mark(), item_key, "duplicate pair " + *link + "/" + *object);
    }
  }
}

void read_friction(const YAML::Node& node, const YAML::Mark& at, std::string_view source,
                   Parameters& p) {
  static const KeySet kKnown{"mu", "links", "objects", "pairs"};
  if (node.IsNull()) return;  // an empty section: no overrides
  for_each_entry(node, at, source, "friction", &kKnown,
                 [&](const std::string& key, const YAML::Node& value, const YAML::Mark& mark) {
                   if (key == "friction.mu") {
                     p.mu = read_number(value, mark, Range::kNonNegative, source, key);
                   } else if (key == "friction.links") {
                     read_mu_table(value, mark, source, key, p.mu_by_link);
                   } else if (key == "friction.objects") {
                     read_mu_table(value, mark, source, key, p.mu_by_object);
                   } else {
                     read_mu_pairs(value, mark, source, key, p);
                   }
                 });
}

void read_top_level(const std::string& key, const YAML::Node& value, const YAML::Mark& mark,
                    std::string_view source, Parameters& p) {
  if (key == "nominal_step_s") {
    p.nominal_step_s = read_number(value, mark, Range::kPositive, source, key);
  } else if (key == "mass_kg") {
    p.mass_kg = read_number(value, mark, Range::kNonNegative, source, key);
  } else if (key == "damping_n_s_per_m") {
    p.damping_n_s_per_m = read_number(value, mark, Range::kNonNegative, source, key);
  } else if (key == "stiffness_n_per_m") {
    p.stiffness_n_per_m = read_number(value, mark, Range::kPositive, source, key);
  } else if (key == "fingertip_radius_m") {
    p.fingertip_radius_m = read_number(value, mark, Range::kPositive, source, key);
  } else if (key == "mode") {
    const std::string text = scalar_text(value, mark, source, key);
    const auto mode = deformation_mode_from_string(text);
    if (!mode) {
      fail(source, mark, key, "must be one of paper, paper_radial, exact, got '" + text + "'");
    }
    p.mode = *mode;
  } else if (key == "paper_axis") {
    p.paper_axis_object = read_axis(value, mark, source, key);
  } else if (key == "max_step_s") {
    p.max_step_s = read_number(value, mark, Range::kPositive, source, key);
  } else if (key == "max_friction_angle_deg") {
    const double degrees = read_number(value, mark, Range::kPositive, source, key);
    if (!(degrees < 90.0)) fail(source, mark, key, "must be < 90, got " + format_number(degrees));
    p.max_friction_angle_rad = degrees * kPi / 180.0;
  } else {
    read_friction(value, mark, source, p);
  }
}

Parameters parse_node(const YAML::Node& root, std::string_view source) {
  Parameters p;
  if (!root.IsNull()) {
    static const KeySet kKnown{
        "nominal_step_s",         "mass_kg", "damping_n_s_per_m", "stiffness_n_per_m",
        "fingertip_radius_m",     "mode",    "paper_axis",        "max_step_s",
        "max_friction_angle_deg", "friction"};
    for_each_entry(root, root.Mark(), source, "", &kKnown,
                   [&](const std::string& key, const YAML::Node& value, const YAML::Mark& mark) {
                     read_top_level(key, value, mark, source, p);
                   });
  }
  validate_parameters(p, source);
  return p;
}

}  // namespace

std::string_view to_string(DeformationMode mode) {
  const auto i = static_cast<std::size_t>(mode);
  return i < kModeNames.size() ? kModeNames[i] : std::string_view{"unknown"};
}

std::optional<DeformationMode> deformation_mode_from_string(std::string_view text) {
  for (std::size_t i = 0; i < kModeNames.size(); ++i) {
    if (kModeNames[i] == text) return static_cast<DeformationMode>(i);
  }
  return std::nullopt;
}

double friction_coefficient(const Parameters& parameters, std::string_view link,
                            std::string_view object) {
  if (!parameters.mu_by_link_object.empty()) {
    const auto pair = parameters.mu_by_link_object.find({std::string{link}, std::string{object}});
    if (pair != parameters.mu_by_link_object.end()) return pair->second;
  }
  const auto by_link = parameters.mu_by_link.find(link);
  const auto by_object = parameters.mu_by_object.find(object);
  const bool has_link = by_link != parameters.mu_by_link.end();
  const bool has_object = by_object != parameters.mu_by_object.end();
  if (has_link && has_object) return std::min(by_link->second, by_object->second);
  if (has_link) return by_link->second;
  if (has_object) return by_object->second;
  return parameters.mu;
}

namespace {
void check_parameters(const Parameters& p, std::string_view source) {
  check_range(p.nominal_step_s, Range::kPositive, source, "nominal_step_s");
  check_range(p.mass_kg, Range::kNonNegative, source, "mass_kg");
  check_range(p.damping_n_s_per_m, Range::kNonNegative, source, "damping_n_s_per_m");
  check_range(p.stiffness_n_per_m, Range::kPositive, source, "stiffness_n_per_m");
  check_range(p.fingertip_radius_m, Range::kPositive, source, "fingertip_radius_m");
  if (!deformation_mode_from_string(to_string(p.mode))) {
    fail(source, "mode", "unknown deformation mode " + std::to_string(static_cast<int>(p.mode)));
  }
  if (!p.paper_axis_object.allFinite() || std::abs(p.paper_axis_object.norm() - 1.0) > 1e-9) {
    fail(source, "paper_axis", "must be a unit vector");
  }
  check_range(p.max_step_s, Range::kPositive, source, "max_step_s");
  if (!(p.max_step_s > p.nominal_step_s)) {
    fail(source, "max_step_s",
         "must exceed nominal_step_s (" + format_number(p.nominal_step_s) + " s), got " +
             format_number(p.max_step_s));
  }
  const double max_angle = p.max_friction_angle_rad;
  if (!std::isfinite(max_angle) || !(max_angle > 0.0) || !(max_angle < kPi / 2.0)) {
    fail(source, "max_friction_angle_deg",
         "must lie in (0, 90) degrees, got " + format_number(max_angle * 180.0 / kPi));
  }
  // A cone wider than the cap would make a capped contact (reported outside
  // the cone) geometrically inside it.
  const double max_mu = std::tan(max_angle);
  const auto check_mu = [&](double mu, const std::string& key) {
    check_range(mu, Range::kNonNegative, source, key);
    if (!(mu < max_mu)) {
      fail(source, key,
           "mu " + format_number(mu) +
               " is not below tan(max_friction_angle_deg) = " + format_number(max_mu));
    }
  };
  check_mu(p.mu, "friction.mu");
  for (const auto& [name, mu] : p.mu_by_link) {
    if (name.empty()) fail(source, "friction.links", "empty link name");
    check_mu(mu, "friction.links." + name);
  }
  for (const auto& [name, mu] : p.mu_by_object) {
    if (name.empty()) fail(source, "friction.objects", "empty object name");
    check_mu(mu, "friction.objects." + name);
  }
  for (const auto& [names, mu] : p.mu_by_link_object) {
    if (names.first.empty() || names.second.empty()) {
      fail(source, "friction.pairs", "empty link or object name");
    }
    check_mu(mu, "friction.pairs " + names.first + "/" + names.second);
  }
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
    text = config::read_file(path, "force parameter file");
  } catch (const config::KeyError& e) {
    throw ParameterError(e.what());
  }
  return parse_parameters(text, path);
}

}  // namespace vdr::force
