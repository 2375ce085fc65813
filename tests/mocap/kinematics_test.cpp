// Forward kinematics on skeletons small enough to check by hand, and on real CMU clips
// against positions computed by an independent ASF/AMC implementation.
#include "kinema/mocap/kinematics.h"

#include <gtest/gtest.h>

#include <map>
#include <numbers>

#include "kinema/mocap/acclaim/acclaim.h"
#include "support/test_support.h"

namespace kinema {
namespace {

constexpr double deg = std::numbers::pi / 180.0;

// An arm on the root: upper (length 2) and lower (length 1), both along +x at rest.
std::string arm_asf(const std::string& upper_axis, const std::string& upper_dof,
                    const std::string& root_extra = "") {
  return ":version 1.10\n:units\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n"
         "  position 0 0 0\n  orientation 0 0 0\n" +
         root_extra +
         ":bonedata\n"
         "  begin\n    id 1\n    name upper\n    direction 1 0 0\n    length 2\n    axis " +
         upper_axis + "\n    dof " + upper_dof +
         "\n  end\n"
         "  begin\n    id 2\n    name lower\n    direction 1 0 0\n    length 1\n    axis 0 0 0 "
         "XYZ\n"
         "    dof rz\n  end\n"
         ":hierarchy\n  begin\n    root upper\n    upper lower\n  end\n";
}

struct Result {
  std::vector<Eigen::Matrix3d> rotation;
  std::vector<Eigen::Vector3d> start, tip;
};

Result solve(const Skeleton& s, std::vector<double> channels) {
  Result r;
  r.rotation.resize(s.bones.size());
  r.start.resize(s.bones.size());
  r.tip.resize(s.bones.size());
  forward_kinematics(s, channels, r.rotation, r.start, r.tip);
  return r;
}

void expect_near(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_LT((actual - expected).norm(), 1e-12)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

TEST(Kinematics, TwoBoneArmAboutZ) {
  const Skeleton s = parse_asf(arm_asf("0 0 0 XYZ", "rz"), "arm.asf");
  // Root at (1, 0, 0); shoulder bends 90°, elbow -90°: the forearm points along +x again.
  const Result r = solve(s, {1, 0, 0, 0, 0, 0, 90 * deg, -90 * deg});
  expect_near(r.tip[0], {1, 0, 0});
  expect_near(r.start[1], {1, 0, 0});
  expect_near(r.tip[1], {1, 2, 0});
  expect_near(r.start[2], {1, 2, 0});
  expect_near(r.tip[2], {2, 2, 0});
  EXPECT_TRUE(r.rotation[2].isIdentity(1e-12));
}

TEST(Kinematics, AxisRotationChangesTheJointAxis) {
  // axis 0 0 90: the bone's local x is the world's y, so `rx` turns about world y:
  // +90° about y takes the +x direction to -z.
  const Skeleton s = parse_asf(arm_asf("0 0 90 XYZ", "rx"), "arm.asf");
  const Result r = solve(s, {0, 0, 0, 0, 0, 0, 90 * deg, 0});
  expect_near(r.tip[1], {0, 0, -2});
  expect_near(r.tip[2], {0, 0, -3});
}

TEST(Kinematics, DofOrderIsApplicationOrder) {
  // dof rx rz: M = Rz·Rx; dof rz rx: M = Rx·Rz. Both 90°, starting along +x.
  const Skeleton xz = parse_asf(arm_asf("0 0 0 XYZ", "rx rz"), "arm.asf");
  const Skeleton zx = parse_asf(arm_asf("0 0 0 XYZ", "rz rx"), "arm.asf");
  // Rx(90) leaves +x; Rz(90) takes it to +y.
  expect_near(solve(xz, {0, 0, 0, 0, 0, 0, 90 * deg, 90 * deg, 0}).tip[1], {0, 2, 0});
  // Rz(90) takes +x to +y; Rx(90) takes +y to +z.
  expect_near(solve(zx, {0, 0, 0, 0, 0, 0, 90 * deg, 90 * deg, 0}).tip[1], {0, 0, 2});
}

TEST(Kinematics, RootRotationOrderIsXThenYThenZ) {
  // Root rx 90 then rz 90: the arm (+x) stays +x under Rx, then goes to +y under Rz.
  const Skeleton s = parse_asf(arm_asf("0 0 0 XYZ", "rz"), "arm.asf");
  const Result r = solve(s, {0, 0, 0, 90 * deg, 0, 90 * deg, 0, 0});
  expect_near(r.tip[1], {0, 2, 0});
  // Ry 90 alone takes +x to -z.
  expect_near(solve(s, {0, 0, 0, 0, 90 * deg, 0, 0, 0}).tip[1], {0, 0, -2});
}

TEST(Kinematics, RootPositionAndOrientationFromTheSkeleton) {
  std::string text = arm_asf("0 0 0 XYZ", "rz");
  text.replace(text.find("position 0 0 0"), 14, "position 0 5 0");
  text.replace(text.find("orientation 0 0 0"), 17, "orientation 0 0 90");
  const Skeleton s = parse_asf(text, "arm.asf");
  const Result r = solve(s, {1, 0, 0, 0, 0, 0, 0, 0});
  expect_near(r.tip[0], {1, 5, 0});
  expect_near(r.tip[1], {1, 7, 0});  // the orientation turns +x to +y
}

TEST(Kinematics, LengthChannelStretchesTheBone) {
  std::string text = arm_asf("0 0 0 XYZ", "rz l");
  const Skeleton s = parse_asf(text, "arm.asf");
  expect_near(solve(s, {0, 0, 0, 0, 0, 0, 0, 0.5, 0}).tip[2], {3.5, 0, 0});
}

TEST(Kinematics, WholeMotionAndBounds) {
  const Skeleton s = parse_asf(arm_asf("0 0 0 XYZ", "rz"), "arm.asf");
  const Motion m = parse_amc(
      "1\nroot 0 0 0 0 0 0\nupper 0\nlower 0\n2\nroot 0 1 0 0 0 0\nupper 90\n"
      "lower 0\n",
      "arm.amc", s);
  const Poses p = forward_kinematics(s, m);
  ASSERT_EQ(p.frame_count(), 2);
  expect_near(p.tips(0)[2], {3, 0, 0});
  expect_near(p.tips(1)[2], {0, 4, 0});
  const Bounds box = bounds(p);
  expect_near(box.min, {0, 0, 0});
  expect_near(box.max, {3, 4, 0});
}

// --- Real clips against the independent implementation ---------------------------------

void expect_matches_reference(const std::string& asf, const std::string& amc,
                              const std::string& reference) {
  const Skeleton s = read_asf(test::shared_path("mocap/cmu/" + asf));
  const Motion m = read_amc(test::shared_path("mocap/cmu/" + amc), s);
  std::map<std::pair<int, std::string>, Eigen::Vector3d> expected;
  for (const test::PositionRow& row : test::parse_positions_csv(
           test::read_text(test::shared_path("mocap/reference/" + reference))))
    expected[{row.frame, row.bone}] = {row.x, row.y, row.z};
  const Poses poses = forward_kinematics(s, m);
  ASSERT_EQ(expected.size(), std::size_t(m.frame_count()) * s.bones.size());
  double worst = 0;
  for (int f = 0; f < m.frame_count(); ++f)
    for (std::size_t b = 0; b < s.bones.size(); ++b) {
      const auto it = expected.find({m.frame_number(f), s.bones[b].name});
      ASSERT_NE(it, expected.end()) << "frame " << m.frame_number(f) << " " << s.bones[b].name;
      worst = std::max(worst, (poses.tips(f)[b] - it->second).cwiseAbs().maxCoeff());
    }
  EXPECT_LT(worst, 1e-4);
  testing::Test::RecordProperty("worst_error", std::to_string(worst));
}

TEST(KinematicsCmu, WalkMatchesReference) {
  KINEMA_REQUIRE_SHARED();
  expect_matches_reference("07-walk.asf", "07_05-walk.amc", "07_05-walk.positions.csv");
}

TEST(KinematicsCmu, RunMatchesReference) {
  KINEMA_REQUIRE_SHARED();
  expect_matches_reference("09-run.asf", "09_06-run.amc", "09_06-run.positions.csv");
}

}  // namespace
}  // namespace kinema
