// Rotations: the one place where kinema's Euler-angle convention is written down.
//
// Convention. An Euler triple (a1, a2, a3) with axis order "A1 A2 A3" means: rotate about
// A1 by a1 first, then about A2 by a2, then about A3 by a3, all about the fixed (parent)
// axes. As a matrix acting on column vectors:
//
//     R = R_A3(a3) · R_A2(a2) · R_A1(a1)
//
// So the CMU files' `axis ... XYZ` and `dof rx ry rz` both give R = Rz·Ry·Rx. The same rule
// builds a bone's axis rotation C from its `axis` line, the root's orientation from its
// `axis` line, and a bone's motion rotation M from its rotational DOFs in file order.
//
// BVH writes the same rotations the other way round. A joint's channel list "A1 A2 A3"
// means each rotation is about the joint's own axes as the ones before it left them
// (intrinsic):
//
//     R = R_A1(a1) · R_A2(a2) · R_A3(a3)
//
// which is the convention above with the axes reversed: "A3 A2 A1", applied A3 first. So a
// BVH joint's rotations are kept as an Acclaim-order list (Bone::channels, classified once by
// build_skeleton), and forward kinematics, the warp's slerp and matrix_to_euler have one code
// path for both formats; the DOFs themselves stay in the file's order, the motion's columns.
// Angles are radians everywhere inside the library; degrees exist only at the file boundary.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

namespace kinema {

// A coordinate axis, as used by ASF axis orders and rotational DOFs.
enum class Axis : std::uint8_t { x = 0, y = 1, z = 2 };

// Rotation by angle_rad about one coordinate axis.
Eigen::Matrix3d axis_rotation(Axis axis, double angle_rad);

// R = R_{axes[n-1]}(angles[n-1]) ··· R_{axes[0]}(angles[0]); the identity for n = 0.
Eigen::Matrix3d euler_to_matrix(std::span<const double> angles_rad, std::span<const Axis> axes);
// m · euler_to_matrix(angles_rad, axes) into m. Each rotation about a coordinate axis mixes
// two of m's columns, 12 products against 27 for a product of full matrices: forward
// kinematics' inner loop (bench/RESULTS.md, "Forward kinematics"), inline for it.
inline void multiply_by_euler(Eigen::Matrix3d& m, std::span<const double> angles_rad,
                              std::span<const Axis> axes) {
  // m · R_{n-1} ··· R_0, the last rotation first. About axis a, with (a, j, k) a cyclic
  // order of (x, y, z), R's columns j and k are (c, s) and (-s, c) in rows j and k.
  for (std::size_t i = axes.size(); i-- > 0;) {
    const int a = int(axes[i]), j = (a + 1) % 3, k = (a + 2) % 3;
    const double c = std::cos(angles_rad[i]), s = std::sin(angles_rad[i]);
    const Eigen::Vector3d column_j = m.col(j);
    m.col(j) = c * column_j + s * m.col(k);
    m.col(k) = c * m.col(k) - s * column_j;
  }
}
Eigen::Quaterniond euler_to_quaternion(std::span<const double> angles_rad,
                                       std::span<const Axis> axes);

// The inverse of euler_to_matrix for three distinct axes (a Tait–Bryan order). Of all the
// equivalent triples (the two solution families, each angle shifted by multiples of 2π) it
// returns the one closest to `near_rad`, so that a sequence of outputs stays continuous.
std::array<double, 3> matrix_to_euler(const Eigen::Matrix3d& rotation,
                                      std::span<const Axis, 3> axes,
                                      const std::array<double, 3>& near_rad);

// Spherical linear interpolation on the shorter arc (flips b when a·b < 0).
Eigen::Quaterniond slerp_short(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b, double t);

}  // namespace kinema
