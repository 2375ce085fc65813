// Rotation math written out by hand, independent of rotation.cpp and of Eigen's
// AngleAxis/Quaternion, for the tests to check the library against.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "kinema/mocap/rotation.h"

namespace kinema::test {

// The elementary rotations, written out by hand (not through Eigen::AngleAxis).
inline Eigen::Matrix3d hand_rotation(Axis axis, double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  switch (axis) {
    case Axis::x:
      r << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case Axis::y:
      r << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    case Axis::z:
      r << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return r;
}

// Rotation angle between two rotation matrices (no quaternions involved): cos from the
// trace, sin from the skew part, so it is precise near 0 and near π alike.
inline double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d r = a.transpose() * b;
  const Eigen::Vector3d skew(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(skew.norm() / 2, (r.trace() - 1) / 2);
}

// Slerp from an independent formula: a·exp(t·log(aᵀb)), the axis-angle of the relative
// rotation taken by hand (trace and skew part), exp by Rodrigues' formula.
inline Eigen::Matrix3d geodesic(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double t) {
  const Eigen::Matrix3d relative = a.transpose() * b;
  const double angle = angle_between(a, b);
  if (angle < 1e-12) return a;
  EXPECT_LT(angle, std::numbers::pi - 1e-3) << "too close to a half turn for this formula";
  Eigen::Vector3d axis(relative(2, 1) - relative(1, 2), relative(0, 2) - relative(2, 0),
                       relative(1, 0) - relative(0, 1));
  axis /= 2 * std::sin(angle);
  Eigen::Matrix3d k;
  k << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  const double theta = t * angle;
  return a * (Eigen::Matrix3d::Identity() + std::sin(theta) * k + (1 - std::cos(theta)) * k * k);
}

}  // namespace kinema::test
