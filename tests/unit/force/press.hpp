#pragma once
// A contact sample of the force tests: exact mode, on a face with normal +x;
// the fingertip pushes along -x, so theta = 0.

#include <vdr/force/force_model.hpp>

#include <Eigen/Geometry>

#include <string>

namespace vdr::force::test {

inline ContactSample press(double time_s, double depth_m, const std::string& link = "index_tip") {
  constexpr double kPi = 3.14159265358979323846;
  ContactSample s;
  s.link = link;
  s.object = "box";
  s.time_s = time_s;
  s.exact_depth_m = depth_m;
  s.T_object_link.linear() =
      Eigen::AngleAxisd(-kPi / 2.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.normal_object = Eigen::Vector3d::UnitX();
  return s;
}

}  // namespace vdr::force::test
