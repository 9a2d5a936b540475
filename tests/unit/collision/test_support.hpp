#pragma once
// Helpers shared by the collision tests, over the fixtures they share with
// benchmarks/collision.

#include "fixtures.hpp"

#include <vdr/collision/geometry.hpp>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

namespace vdr::collision::test {

// A rigid transform with a uniformly random rotation and a translation within
// +-0.5 m on each axis.
inline Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> offset(-0.5, 0.5);
  Eigen::Quaterniond q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
  return T;
}

// Angle between two unit vectors, rad, accurate for small angles.
inline double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The message of the CollisionError `f` throws; a test failure when it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const CollisionError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no CollisionError";
  return "";
}

}  // namespace vdr::collision::test
