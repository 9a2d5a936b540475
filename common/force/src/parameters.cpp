#include <vdr/force/parameters.hpp>

#include <vdr/core/enum_names.hpp>
#include <vdr/yaml/fields.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace vdr::force {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr auto kModeNames = core::enum_names<DeformationMode>("paper", "paper_radial", "exact");
static_assert(kModeNames.size() == static_cast<std::size_t>(DeformationMode::kExact) + 1);

using yaml::Bounds;
using yaml::format_number;
using yaml::Range;
using yaml::Reader;
using MuTable = std::map<std::string, double, std::less<>>;

// Physical ranges: beyond them a value is a typo or an attack, and eq. (1)
// would turn it into a force nobody means (stiffness 1e308 N/m: 5e306 N).
constexpr Bounds kStepRange{1e-5, 10.0, "s"};
constexpr Bounds kMuRange{0.0, 10.0, ""};

Eigen::Vector3d read_axis(const Reader& r, const YAML::Node& node, const std::string& path) {
  const std::string text = r.scalar(node, path);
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
  r.fail(node, path, "must be one of +x, -x, +y, -y, +z, -z, got '" + text + "'");
}

// friction.links, friction.objects: a map of names to mu.
void read_mu_table(const Reader& r, const YAML::Node& node, const std::string& path,
                   MuTable& table) {
  table.clear();
  if (node.IsNull()) return;
  r.check_unique_keys(node, path);
  for (const auto& entry : node) {
    const std::string name = entry.first.Scalar();
    table[name] = r.number(entry.second, yaml::join_path(path, name), kMuRange);
  }
}

// friction.pairs: a list of {link, object, mu}.
void read_mu_pairs(const Reader& r, const YAML::Node& node, const std::string& path,
                   Parameters& p) {
  p.mu_by_link_object.clear();
  if (node.IsNull()) return;
  r.require_sequence(node, path);
  for (std::size_t i = 0; i < node.size(); ++i) {
    const YAML::Node item = node[i];
    const std::string item_path = yaml::index_path(path, i);
    r.check_keys(item, item_path, {"link", "object", "mu"});
    const std::string link = r.text(r.require(item, item_path, "link"), item_path + ".link");
    const std::string object = r.text(r.require(item, item_path, "object"), item_path + ".object");
    const double mu = r.number(r.require(item, item_path, "mu"), item_path + ".mu", kMuRange);
    if (!p.mu_by_link_object.emplace(std::make_pair(link, object), mu).second) {
      r.fail(item, item_path, "duplicate pair " + link + "/" + object);
    }
  }
}

// A cone wider than the cap would make a capped contact (reported outside
// the cone) geometrically inside it.
void check_mu(const Reader& r, const Parameters& p, double mu, const std::string& path) {
  r.check_range(mu, kMuRange, path);
  const double max_mu = std::tan(p.max_friction_angle_rad);
  if (!(mu < max_mu)) {
    r.fail(path, "mu " + format_number(mu) +
                     " is not below tan(max_friction_angle_deg) = " + format_number(max_mu));
  }
}

// friction.links or friction.objects: a map of names (of a `what`) to mu.
yaml::Field<Parameters> mu_table_field(std::string key, MuTable Parameters::*member,
                                       std::string what) {
  return {key,
          [=](const Reader& r, const YAML::Node& v, const std::string& path, Parameters& p) {
            read_mu_table(r, v, path, p.*member);
          },
          [=](const Reader& r, const Parameters& p) {
            for (const auto& [name, mu] : p.*member) {
              if (name.empty()) r.fail(key, "empty " + what + " name");
              check_mu(r, p, mu, key + "." + name);
            }
          }};
}

// The file's keys, in the order they are checked.
const yaml::ParameterFile<Parameters, ParameterError>& file() {
  using P = Parameters;
  using F = yaml::Field<P>;
  static const std::vector<F> kFields{
      yaml::number_field("nominal_step_s", &P::nominal_step_s, kStepRange),
      yaml::number_field("mass_kg", &P::mass_kg, Bounds{0.0, 100.0, "kg"}),
      yaml::number_field("damping_n_s_per_m", &P::damping_n_s_per_m, Bounds{0.0, 1e6, "N s/m"}),
      yaml::number_field("stiffness_n_per_m", &P::stiffness_n_per_m, Bounds{1.0, 1e8, "N/m"}),
      yaml::number_field("fingertip_radius_m", &P::fingertip_radius_m, Bounds{1e-4, 0.1, "m"}),
      yaml::number_field("max_deformation_m", &P::max_deformation_m, Bounds{1e-5, 1.0, "m"}),
      F{"mode",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          const std::string text = r.scalar(v, path);
          const auto mode = kModeNames.parse(text);
          if (!mode) {
            r.fail(v, path, "must be one of " + kModeNames.joined() + ", got '" + text + "'");
          }
          p.mode = *mode;
        },
        [](const Reader& r, const P& p) {
          if (!kModeNames.parse(kModeNames(p.mode))) {
            r.fail("mode", "unknown deformation mode " + std::to_string(static_cast<int>(p.mode)));
          }
        }},
      F{"paper_axis",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.paper_axis_object = read_axis(r, v, path);
        },
        [](const Reader& r, const P& p) {
          if (!p.paper_axis_object.allFinite() ||
              std::abs(p.paper_axis_object.norm() - 1.0) > 1e-9) {
            r.fail("paper_axis", "must be a unit vector");
          }
        }},
      F{"max_step_s",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.max_step_s = r.number(v, path, kStepRange);
        },
        [](const Reader& r, const P& p) {
          r.check_range(p.max_step_s, kStepRange, "max_step_s");
          if (!(p.max_step_s > p.nominal_step_s)) {
            r.fail("max_step_s", "must exceed nominal_step_s (" + format_number(p.nominal_step_s) +
                                     " s), got " + format_number(p.max_step_s));
          }
        }},
      F{"max_friction_angle_deg",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          const double degrees = r.number(v, path, Range::kPositive);
          if (!(degrees < 90.0)) r.fail(v, path, "must be < 90, got " + format_number(degrees));
          p.max_friction_angle_rad = degrees * kPi / 180.0;
        },
        [](const Reader& r, const P& p) {
          const double max_angle = p.max_friction_angle_rad;
          if (!std::isfinite(max_angle) || !(max_angle > 0.0) || !(max_angle < kPi / 2.0)) {
            r.fail("max_friction_angle_deg",
                   "must lie in (0, 90) degrees, got " + format_number(max_angle * 180.0 / kPi));
          }
        }},
      F{"friction.mu",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          p.mu = r.number(v, path, kMuRange);
        },
        [](const Reader& r, const P& p) { check_mu(r, p, p.mu, "friction.mu"); }},
      mu_table_field("friction.links", &P::mu_by_link, "link"),
      mu_table_field("friction.objects", &P::mu_by_object, "object"),
      F{"friction.pairs",
        [](const Reader& r, const YAML::Node& v, const std::string& path, P& p) {
          read_mu_pairs(r, v, path, p);
        },
        [](const Reader& r, const P& p) {
          for (const auto& [names, mu] : p.mu_by_link_object) {
            if (names.first.empty() || names.second.empty()) {
              r.fail("friction.pairs", "empty link or object name");
            }
            check_mu(r, p, mu, "friction.pairs " + names.first + "/" + names.second);
          }
        }},
  };
  static const yaml::ParameterFile<Parameters, ParameterError> kFile{kFields};
  return kFile;
}

}  // namespace

std::string_view to_string(DeformationMode mode) { return kModeNames(mode); }

std::optional<DeformationMode> deformation_mode_from_string(std::string_view text) {
  return kModeNames.parse(text);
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

void validate_parameters(const Parameters& p, std::string_view source) {
  file().validate(p, source);
}

Parameters parse_parameters(std::string_view text, std::string_view source) {
  return file().parse(text, source);
}

Parameters load_parameters(const std::string& path) { return file().load(path); }

}  // namespace vdr::force
