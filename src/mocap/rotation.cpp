#include "kinema/mocap/rotation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kinema {

Eigen::Matrix3d axis_rotation(Axis axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::Unit(int(axis))).toRotationMatrix();
}

Eigen::Matrix3d euler_to_matrix(std::span<const double> angles_rad, std::span<const Axis> axes) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  multiply_by_euler(r, angles_rad, axes);
  return r;
}

Eigen::Quaterniond euler_to_quaternion(std::span<const double> angles_rad,
                                       std::span<const Axis> axes) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (std::size_t i = 0; i < axes.size(); ++i)
    q = Eigen::Quaterniond(Eigen::AngleAxisd(angles_rad[i], Eigen::Vector3d::Unit(int(axes[i])))) *
        q;
  return q;
}

namespace {

constexpr double pi = std::numbers::pi;

// The representative of `angle` + 2πk closest to `near`.
double closest_turn(double angle, double near) {
  return angle + 2 * pi * std::round((near - angle) / (2 * pi));
}

}  // namespace

std::array<double, 3> matrix_to_euler(const Eigen::Matrix3d& r, std::span<const Axis, 3> axes,
                                      const std::array<double, 3>& near) {
  // R = R_k(c) · R_j(b) · R_i(a) for the order (i, j, k). With s = +1 when (i, j, k) is a
  // cyclic permutation of (x, y, z) and -1 otherwise, the entries of R are
  //   R(k, i) = -s·sin b,   R(k, j) = s·cos b·sin a,   R(k, k) = cos b·cos a,
  //   R(j, i) =  s·cos b·sin c,   R(i, i) = cos b·cos c.
  const int i = int(axes[0]), j = int(axes[1]), k = int(axes[2]);
  const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
  const double sin_b = std::clamp(-s * r(k, i), -1.0, 1.0);
  const double cos_b = std::hypot(r(i, i), s * r(j, i));
  std::array<double, 3> first{}, second{};
  if (cos_b > 1e-9) {
    first = {std::atan2(s * r(k, j), r(k, k)), std::atan2(sin_b, cos_b),
             std::atan2(s * r(j, i), r(i, i))};
  } else {
    // Gimbal lock: only a combination of a and c is determined. Keep a at its nearby
    // value and solve for c from the remaining 2×2 block.
    // b is kept as computed (not rounded to ±π/2) so that just off the lock the residual
    // below stays a rotation about axis k to within cos b.
    const double a = near[0];
    const double b = std::atan2(sin_b, cos_b);
    const Eigen::Matrix3d rest = r * axis_rotation(axes[0], a).transpose() *
                                 axis_rotation(axes[1], b).transpose();  // = R_k(c)
    const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
    first = {a, b, std::atan2(rest(k2, k1), rest(k1, k1))};
  }
  // The other solution family: (a + π, π − b, c + π).
  second = {first[0] + pi, pi - first[1], first[2] + pi};
  auto distance = [&](std::array<double, 3>& e) {
    double d = 0;
    for (int n = 0; n < 3; ++n) {
      e[n] = closest_turn(e[n], near[n]);
      d += (e[n] - near[n]) * (e[n] - near[n]);
    }
    return d;
  };
  const double d_first = distance(first), d_second = distance(second);
  return d_first <= d_second ? first : second;
}

Eigen::Quaterniond slerp_short(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t) {
  // Eigen's slerp already takes the shorter arc; writing the flip out keeps it explicit.
  const Eigen::Quaterniond b_near = a.dot(b) < 0 ? Eigen::Quaterniond(-b.coeffs()) : b;
  return a.slerp(t, b_near);
}

}  // namespace kinema
