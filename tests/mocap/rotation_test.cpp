// rotation.h: the Euler convention, Euler ↔ quaternion/matrix, the nearest-triple inverse,
// and slerp on the short arc, each checked against formulas written out here.
#include "kinema/mocap/rotation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "support/independent_rotation.h"

namespace kinema {
namespace {

using test::angle_between;
using test::geodesic;
using test::hand_rotation;

constexpr double pi = std::numbers::pi;
using Order = std::array<Axis, 3>;

const std::vector<Order> tait_bryan_orders = {
    {Axis::x, Axis::y, Axis::z}, {Axis::x, Axis::z, Axis::y}, {Axis::y, Axis::x, Axis::z},
    {Axis::y, Axis::z, Axis::x}, {Axis::z, Axis::x, Axis::y}, {Axis::z, Axis::y, Axis::x}};

// The documented convention: R = R_A3(a3) · R_A2(a2) · R_A1(a1).
Eigen::Matrix3d hand_euler(const std::array<double, 3>& a, const Order& order) {
  return hand_rotation(order[2], a[2]) * hand_rotation(order[1], a[1]) *
         hand_rotation(order[0], a[0]);
}

std::string order_name(const Order& order) {
  std::string s;
  for (Axis a : order) s += "xyz"[int(a)];
  return s;
}

TEST(Rotation, EulerToMatrixFollowsTheDocumentedConvention) {
  const std::array<double, 3> angles{0.3, -1.1, 2.4};
  for (const Order& order : tait_bryan_orders) {
    SCOPED_TRACE(order_name(order));
    EXPECT_TRUE(euler_to_matrix(angles, order).isApprox(hand_euler(angles, order), 1e-14));
  }
  // The CMU case spelled out: dof rx ry rz gives Rz·Ry·Rx.
  const Order xyz{Axis::x, Axis::y, Axis::z};
  const Eigen::Matrix3d cmu =
      hand_rotation(Axis::z, 2.4) * hand_rotation(Axis::y, -1.1) * hand_rotation(Axis::x, 0.3);
  EXPECT_TRUE(euler_to_matrix(angles, xyz).isApprox(cmu, 1e-14));
  // Fewer axes, and none.
  const std::array<double, 2> two{0.5, -0.7};
  const std::array<Axis, 2> zx{Axis::z, Axis::x};
  EXPECT_TRUE(euler_to_matrix(two, zx).isApprox(
      hand_rotation(Axis::x, -0.7) * hand_rotation(Axis::z, 0.5), 1e-14));
  EXPECT_TRUE(euler_to_matrix({}, {}).isIdentity(0));
}

TEST(Rotation, QuaternionAgreesWithMatrix) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  for (const Order& order : tait_bryan_orders) {
    for (int n = 0; n < 20; ++n) {
      const std::array<double, 3> a{angle(random), angle(random), angle(random)};
      const Eigen::Quaterniond q = euler_to_quaternion(a, order);
      EXPECT_NEAR(q.norm(), 1.0, 1e-14);
      EXPECT_TRUE(q.toRotationMatrix().isApprox(hand_euler(a, order), 1e-13)) << order_name(order);
    }
  }
}

TEST(Rotation, MatrixToEulerRoundTripsEveryTaitBryanOrder) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> outer(-pi + 1e-3, pi - 1e-3);
  std::uniform_real_distribution<double> middle(-pi / 2 + 1e-3, pi / 2 - 1e-3);
  for (const Order& order : tait_bryan_orders) {
    SCOPED_TRACE(order_name(order));
    for (int n = 0; n < 200; ++n) {
      const std::array<double, 3> a{outer(random), middle(random), outer(random)};
      const Eigen::Matrix3d r = hand_euler(a, order);
      // Near the triple itself: the triple itself.
      const std::array<double, 3> same = matrix_to_euler(r, order, a);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(same[k], a[k], 1e-9);
      // Near zero: of the two families (a, b, c) and (a+π, π−b, c+π), each angle taken to
      // within π of 0, the one closer to 0.
      const std::array<double, 3> from_zero = matrix_to_euler(r, order, {0, 0, 0});
      EXPECT_TRUE(hand_euler(from_zero, order).isApprox(r, 1e-12));
      auto wrap = [](double x) { return std::remainder(x, 2 * pi); };
      const std::array<double, 3> other{wrap(a[0] + pi), wrap(pi - a[1]), wrap(a[2] + pi)};
      auto norm2 = [](const std::array<double, 3>& e) {
        return e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
      };
      const std::array<double, 3>& closer = norm2(a) <= norm2(other) ? a : other;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(from_zero[k], closer[k], 1e-9);
    }
  }
}

TEST(Rotation, MatrixToEulerPicksTheFamilyAndTurnNearest) {
  const std::array<double, 3> a{0.4, 0.9, -2.0};
  for (const Order& order : tait_bryan_orders) {
    SCOPED_TRACE(order_name(order));
    const Eigen::Matrix3d r = hand_euler(a, order);
    // The other family (a+π, π−b, c+π) describes the same rotation…
    const std::array<double, 3> other{a[0] + pi, pi - a[1], a[2] + pi};
    ASSERT_TRUE(hand_euler(other, order).isApprox(r, 1e-12));
    // …and is chosen when the reference is next to it.
    const std::array<double, 3> got_other =
        matrix_to_euler(r, order, {other[0] + 0.05, other[1] - 0.05, other[2] + 0.05});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got_other[k], other[k], 1e-9);
    // Whole turns follow the reference, angle by angle.
    const std::array<double, 3> turned{a[0] + 2 * pi, a[1] - 4 * pi, a[2] + 6 * pi};
    const std::array<double, 3> got_turned = matrix_to_euler(r, order, turned);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got_turned[k], turned[k], 1e-9);
  }
}

TEST(Rotation, MatrixToEulerAtAndNearGimbalLock) {
  for (const Order& order : tait_bryan_orders) {
    SCOPED_TRACE(order_name(order));
    for (double b : {pi / 2, -pi / 2, pi / 2 - 1e-10, -pi / 2 + 1e-11, pi / 2 - 1e-7}) {
      const std::array<double, 3> a{0.7, b, -1.3};
      const Eigen::Matrix3d r = hand_euler(a, order);
      // Whatever reference: the output must reproduce the rotation.
      for (const std::array<double, 3>& near :
           {a, std::array<double, 3>{0, 0, 0}, std::array<double, 3>{2.0, 1.0, 0.5}}) {
        const std::array<double, 3> got = matrix_to_euler(r, order, near);
        EXPECT_LT(angle_between(hand_euler(got, order), r), 1e-8) << "b = " << b;
        for (double v : got) EXPECT_TRUE(std::isfinite(v));
      }
      // Near its own triple it gives (a rotation very close to) the same angles: no flip of
      // the first and last angles across the lock.
      const std::array<double, 3> got = matrix_to_euler(r, order, a);
      EXPECT_NEAR(got[0], a[0], 1e-6) << "b = " << b;
      EXPECT_NEAR(got[1], a[1], 1e-6) << "b = " << b;
      EXPECT_NEAR(got[2], a[2], 1e-6) << "b = " << b;
    }
  }
}

// A continuous path of rotations, converted frame by frame with the previous output as the
// reference, gives continuous angles that keep counting past ±π.
TEST(Rotation, NearestBranchKeepsCurvesContinuousThroughFullTurns) {
  for (const Order& order : tait_bryan_orders) {
    SCOPED_TRACE(order_name(order));
    std::array<double, 3> previous{0.2, 0.3, 0.0};
    const int steps = 720;
    for (int n = 0; n <= steps; ++n) {
      // Outer angle turns twice round; the others wobble; the middle stays clear of the lock.
      const double t = double(n) / steps;
      const std::array<double, 3> truth{0.2 + 0.3 * std::sin(6 * pi * t),
                                        0.3 + 0.8 * std::sin(2 * pi * t), 4 * pi * t};
      const std::array<double, 3> got = matrix_to_euler(hand_euler(truth, order), order, previous);
      for (int k = 0; k < 3; ++k) {
        EXPECT_LT(std::abs(got[k] - previous[k]), 0.1) << "step " << n;
        EXPECT_NEAR(got[k], truth[k], 1e-9) << "step " << n;
      }
      previous = got;
    }
    EXPECT_NEAR(previous[2], 4 * pi, 1e-9);
  }
}

// A path through the gimbal lock: continuous output, every output reproducing its rotation.
TEST(Rotation, NearestBranchPassesThroughGimbalLockWithoutJumps) {
  for (const Order& order : tait_bryan_orders) {
    SCOPED_TRACE(order_name(order));
    std::array<double, 3> previous{0.5, 0.0, -0.25};
    for (int n = 0; n <= 400; ++n) {
      const double t = n / 400.0;
      const std::array<double, 3> truth{0.5 - t, pi * t, -0.25 + 0.5 * t};  // b passes π/2
      const Eigen::Matrix3d r = hand_euler(truth, order);
      const std::array<double, 3> got = matrix_to_euler(r, order, previous);
      EXPECT_LT(angle_between(hand_euler(got, order), r), 1e-7) << "step " << n;
      if (n > 0 && std::abs(truth[1] - pi / 2) > 0.05) {
        // Away from the lock itself each angle moves by about its own speed.
        for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(got[k] - previous[k]), 0.1) << "step " << n;
      }
      previous = got;
    }
  }
}

TEST(Rotation, SlerpShortMatchesTheGeodesicOnRotationsFarApart) {
  const Order xyz{Axis::x, Axis::y, Axis::z};
  const std::array<double, 3> ea{0.3, -0.4, 0.2}, eb{2.0, 0.9, -1.2};
  const Eigen::Matrix3d ra = hand_euler(ea, xyz), rb = hand_euler(eb, xyz);
  ASSERT_GT(angle_between(ra, rb), 2.0);  // far apart, but short of π where the axis of
  ASSERT_LT(angle_between(ra, rb), 2.8);  // the relative rotation is ill-conditioned
  const Eigen::Quaterniond qa = euler_to_quaternion(ea, xyz), qb = euler_to_quaternion(eb, xyz);
  for (double t : {0.0, 0.1, 0.25, 0.5, 0.8, 1.0}) {
    const Eigen::Matrix3d expected = geodesic(ra, rb, t);
    EXPECT_LT(angle_between(slerp_short(qa, qb, t).toRotationMatrix(), expected), 1e-12) << t;
    // The other sign of b is the same rotation; the result must not change (short arc).
    const Eigen::Quaterniond minus_b(-qb.coeffs());
    EXPECT_LT(angle_between(slerp_short(qa, minus_b, t).toRotationMatrix(), expected), 1e-12) << t;
  }
  // The midpoint is equidistant, half the way.
  const Eigen::Matrix3d mid = slerp_short(qa, qb, 0.5).toRotationMatrix();
  EXPECT_NEAR(angle_between(ra, mid), angle_between(ra, rb) / 2, 1e-12);
  EXPECT_NEAR(angle_between(mid, rb), angle_between(ra, rb) / 2, 1e-12);
}

}  // namespace
}  // namespace kinema
