#include <vdr/robot/robot_config.hpp>

#include <vdr/yaml/fields.hpp>

#include <vector>

namespace vdr::robot {
namespace {

using yaml::Bounds;

const yaml::ParameterFile<RobotConfig, RobotError>& file() {
  using C = RobotConfig;
  using F = yaml::Field<C>;
  // Member pointers into the nested structs, for number_field.
  const auto physics = [](std::string key, double SimParameters::*m, Bounds b) {
    return F{"physics." + key,
             [=](const yaml::Reader& r, const YAML::Node& v, const std::string& path, C& c) {
               c.physics.*m = r.number(v, path, b);
             },
             [=](const yaml::Reader& r, const C& c) {
               r.check_range(c.physics.*m, b, "physics." + key);
             }};
  };
  const auto safety = [](std::string key, double SafetyLimits::*m, Bounds b) {
    return F{
        "safety." + key,
        [=](const yaml::Reader& r, const YAML::Node& v, const std::string& path, C& c) {
          c.safety.*m = r.number(v, path, b);
        },
        [=](const yaml::Reader& r, const C& c) { r.check_range(c.safety.*m, b, "safety." + key); }};
  };
  static const std::vector<F> kFields{
      // 1 kHz or finer: the physics rate; 10 us is as fine as makes sense in real time.
      physics("timestep_s", &SimParameters::timestep_s, Bounds{1e-5, 1e-3, "s"}),
      physics("gravity_m_s2", &SimParameters::gravity_m_s2, Bounds{0.0, 100.0, "m/s^2"}),
      physics("friction", &SimParameters::friction, Bounds{0.0, 10.0, ""}),
      physics("joint_kp", &SimParameters::joint_kp, Bounds{1e-3, 1e5, "N m/rad"}),
      physics("joint_kv", &SimParameters::joint_kv, Bounds{0.0, 1e4, "N m s/rad"}),
      physics("joint_armature", &SimParameters::joint_armature, Bounds{0.0, 10.0, "kg m^2"}),
      physics("default_link_mass_kg", &SimParameters::default_link_mass_kg,
              Bounds{1e-6, 100.0, "kg"}),
      physics("wrist_time_constant_s", &SimParameters::wrist_time_constant_s,
              Bounds{1e-5, 10.0, "s"}),
      safety("max_joint_speed_rad_s", &SafetyLimits::max_joint_speed_rad_s,
             Bounds{1e-3, 100.0, "rad/s"}),
      safety("max_wrist_speed_m_s", &SafetyLimits::max_wrist_speed_m_s, Bounds{1e-4, 10.0, "m/s"}),
      safety("max_wrist_turn_rad_s", &SafetyLimits::max_wrist_turn_rad_s,
             Bounds{1e-3, 100.0, "rad/s"}),
      safety("lifespan_s", &SafetyLimits::lifespan_s, Bounds{1e-3, 60.0, "s"}),
      safety("deadline_s", &SafetyLimits::deadline_s, Bounds{1e-3, 60.0, "s"}),
      safety("joint_limit_margin_rad", &SafetyLimits::joint_limit_margin_rad,
             Bounds{0.0, 1.0, "rad"}),
      F{"safety.playout_delay_s",
        [](const yaml::Reader& r, const YAML::Node& v, const std::string& path, C& c) {
          c.safety.playout_delay_s = r.number(v, path, Bounds{0.0, 60.0, "s"});
        },
        [](const yaml::Reader& r, const C& c) {
          r.check_range(c.safety.playout_delay_s, Bounds{0.0, 60.0, "s"}, "safety.playout_delay_s");
          // Played out within the deadline: holding never cuts off a command in the buffer.
          if (!(c.safety.playout_delay_s < c.safety.deadline_s)) {
            r.fail("safety.playout_delay_s", "must be less than safety.deadline_s (" +
                                                 yaml::format_number(c.safety.deadline_s) + " s)");
          }
        }},
      F{"home.wrist_position_m",
        [](const yaml::Reader& r, const YAML::Node& v, const std::string& path, C& c) {
          c.home_position_m = r.vector3(v, path);
        },
        [](const yaml::Reader& r, const C& c) {
          if (!c.home_position_m.allFinite() || c.home_position_m.cwiseAbs().maxCoeff() > 100.0) {
            r.fail("home.wrist_position_m", "must be finite and within 100 m of the origin");
          }
        }},
      F{"home.wrist_rpy_rad",
        [](const yaml::Reader& r, const YAML::Node& v, const std::string& path, C& c) {
          c.home_rpy_rad = r.vector3(v, path);
        },
        [](const yaml::Reader& r, const C& c) {
          if (!c.home_rpy_rad.allFinite()) r.fail("home.wrist_rpy_rad", "must be finite");
        }},
      yaml::number_field("telemetry.rate_hz", &C::telemetry_rate_hz, Bounds{0.1, 1000.0, "Hz"}),
      F{"feedback.attach_min_links",
        [](const yaml::Reader& r, const YAML::Node& v, const std::string& path, C& c) {
          c.attach_min_links = r.integer(v, path);
        },
        [](const yaml::Reader& r, const C& c) {
          if (c.attach_min_links < 1 || c.attach_min_links > 16) {
            r.fail("feedback.attach_min_links",
                   "must be 1..16, got " + std::to_string(c.attach_min_links));
          }
        }},
      yaml::number_field("feedback.attach_force_n", &C::attach_force_n, Bounds{0.0, 1000.0, "N"}),
      yaml::number_field("feedback.release_force_n", &C::release_force_n, Bounds{0.0, 1000.0, "N"}),
  };
  static const yaml::ParameterFile<RobotConfig, RobotError> kFile{kFields};
  return kFile;
}

}  // namespace

RobotConfig load_robot_config(const std::string& path) { return file().load(path); }

RobotConfig parse_robot_config(std::string_view text, std::string_view source) {
  return file().parse(text, source);
}

}  // namespace vdr::robot
