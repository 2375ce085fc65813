// timewarp.h: warp curves (frame counts, pins, bad input) and sampling a motion between
// frames (lerp for translations, slerp for 3-DOF rotations, continuous Euler output),
// checked against formulas written out here and against forward kinematics on a sparse
// CMU clip whose neighbouring poses are far apart.
#include "kinema/mocap/timewarp.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/kinematics.h"
#include "support/independent_rotation.h"
#include "support/test_support.h"

namespace kinema {
namespace {

using test::angle_between;
using test::geodesic;
using test::hand_rotation;

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

// ---------------------------------------------------------------------------------------------
// Independent rotation math (independent_rotation.h), applied to a bone.

// The rotation of a bone's rotational channels, applied in DOF order (first DOF first).
Eigen::Matrix3d hand_motion_rotation(const Bone& bone, std::span<const double> channels) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::size_t d = 0; d < bone.dofs.size(); ++d)
    if (is_rotation(bone.dofs[d]))
      r = hand_rotation(dof_axis(bone.dofs[d]), channels[bone.channel_offset + d]) * r;
  return r;
}

int rotation_count(const Bone& bone) {
  return int(std::count_if(bone.dofs.begin(), bone.dofs.end(), is_rotation));
}

// ---------------------------------------------------------------------------------------------
// Test data

// A skeleton with a non-XYZ root order, a 3-DOF bone in ZXY order with a tilted axis, a 1-DOF
// and a 2-DOF bone, and a bone with translations and a length channel.
const char* const test_asf = R"(:version 1.10
:name warp-test
:units
  mass 1.0
  length 1.0
  angle deg
:root
  order TX TY TZ RZ RY RX
  axis ZYX
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    id 1
    name spine
    direction 0 1 0
    length 2
    axis 10 20 30 XYZ
    dof rz rx ry
  end
  begin
    id 2
    name elbow
    direction 1 0 0
    length 1.5
    axis 0 0 0 XYZ
    dof rx
  end
  begin
    id 3
    name wrist
    direction 1 0 0
    length 0.5
    axis 0 45 0 XYZ
    dof ry rz
  end
  begin
    id 4
    name tail
    direction 0 -1 0
    length 1
    axis 0 0 0 XYZ
    dof tx ty tz l ry rx rz
  end
:hierarchy
  begin
    root spine tail
    spine elbow
    elbow wrist
  end
)";

Skeleton test_skeleton() { return parse_asf(test_asf, "warp-test.asf"); }

// `frames` frames of smooth but lively channels (angles change by tens of degrees per frame).
Motion lively_motion(const Skeleton& skeleton, int frames, unsigned seed = 3) {
  Motion motion;
  motion.channel_count = skeleton.channel_count;
  motion.channels.resize(std::size_t(frames) * skeleton.channel_count);
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> phase(0, 2 * pi);
  std::vector<double> phases(std::size_t(skeleton.channel_count));
  for (double& p : phases) p = phase(random);
  for (int f = 0; f < frames; ++f)
    for (int c = 0; c < skeleton.channel_count; ++c)
      motion.frame(f)[c] = 1.2 * std::sin(0.7 * f + phases[std::size_t(c)]) + 0.1 * c;
  return motion;
}

Motion zero_motion(int channels, int frames) {
  Motion motion;
  motion.channel_count = channels;
  motion.channels.assign(std::size_t(frames) * channels, 0.0);
  return motion;
}

// The one definition of a duration (motion.h): from the first frame to the last.
TEST(Motion, DurationIsFromFirstToLastFrame) {
  EXPECT_EQ(zero_motion(1, 0).duration_seconds(), 0.0);
  EXPECT_EQ(zero_motion(1, 1).duration_seconds(), 0.0);
  EXPECT_DOUBLE_EQ(zero_motion(1, 121).duration_seconds(), 1.0);  // 120 fps
  Motion at_30 = zero_motion(1, 91);
  at_30.frames_per_second = 30;
  EXPECT_DOUBLE_EQ(at_30.duration_seconds(), 3.0);
  // --speed 2 halves it exactly when the halved last frame is whole.
  EXPECT_DOUBLE_EQ(
      zero_motion(1, speed_warp(zero_motion(1, 241), 2).new_frame_count()).duration_seconds(), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Curves

TEST(WarpCurve, FrameCountsForMapSpeedAndFps) {
  const Motion clip = zero_motion(1, 400);  // AMC frames 1..400 at 120 fps
  const std::vector<WarpPin> before{{328, 300}}, after{{150, 160}};
  EXPECT_EQ(map_warp(clip, before).new_frame_count(), 372);  // shortened by 28
  EXPECT_EQ(map_warp(clip, after).new_frame_count(), 410);   // lengthened by 10
  EXPECT_EQ(speed_warp(clip, 1).new_frame_count(), 400);
  EXPECT_EQ(speed_warp(clip, 2).new_frame_count(), 200);  // old 0, 2, …, 398
  EXPECT_EQ(speed_warp(clip, 3).new_frame_count(), 134);  // old 0, 3, …, 399
  EXPECT_EQ(speed_warp(clip, 0.5).new_frame_count(), 799);
  EXPECT_EQ(fps_warp(clip, 60).new_frame_count(), 200);
  EXPECT_EQ(fps_warp(clip, 30).new_frame_count(), 100);
  EXPECT_EQ(fps_warp(clip, 240).new_frame_count(), 799);
  EXPECT_EQ(fps_warp(clip, 120).new_frame_count(), 400);
  EXPECT_DOUBLE_EQ(fps_warp(clip, 30).new_frames_per_second(), 30);
  EXPECT_DOUBLE_EQ(speed_warp(clip, 2).new_frames_per_second(), 120);
  // fps resampling keeps the duration (first to last frame): the last new frame lands on
  // or less than one new frame before the old last frame's instant.
  Motion to_24 = zero_motion(1, fps_warp(clip, 24).new_frame_count());
  to_24.frames_per_second = 24;
  EXPECT_LE(to_24.duration_seconds(), clip.duration_seconds());
  EXPECT_GT(to_24.duration_seconds(), clip.duration_seconds() - 1 / 24.0);
  // The source rate counts: the same clip taken as 60 fps, resampled to 30, halves.
  Motion at_60 = clip;
  at_60.frames_per_second = 60;
  EXPECT_EQ(fps_warp(at_60, 30).new_frame_count(), 200);
}

TEST(WarpCurve, MapPinsLandWhereAsked) {
  Motion clip = zero_motion(1, 400);
  clip.first_frame = 1;
  const std::vector<WarpPin> pins{{101, 121}, {301, 251}};  // AMC numbers
  const WarpCurve curve = map_warp(clip, pins);
  // Indices are AMC numbers minus 1.
  EXPECT_EQ(curve.old_frame_at(0), 0);
  EXPECT_EQ(curve.old_frame_at(120), 100);
  EXPECT_EQ(curve.old_frame_at(250), 300);
  EXPECT_DOUBLE_EQ(curve.old_frame_at(60), 50);  // slow first stretch: 100/120
  EXPECT_DOUBLE_EQ(curve.old_frame_at(185), 100 + 65 * 200.0 / 130);
  EXPECT_EQ(curve.old_frame_at(260), 310);  // own speed after the last pin
  EXPECT_EQ(curve.new_frame_count(), 250 + 99 + 1);
  EXPECT_EQ(curve.old_frame_at(curve.new_frame_count() - 1), 399);

  const auto knots = curve.knots();
  ASSERT_EQ(knots.size(), 4u);
  EXPECT_FALSE(knots[0].pinned);
  EXPECT_TRUE(knots[1].pinned);
  EXPECT_TRUE(knots[2].pinned);
  EXPECT_FALSE(knots[3].pinned);
  EXPECT_EQ(knots[1].old_frame, 100);
  EXPECT_EQ(knots[1].new_frame, 120);
  EXPECT_EQ(knots[3].old_frame, 399);
  EXPECT_EQ(knots[3].new_frame, 349);

  // The inverse.
  EXPECT_EQ(curve.new_frame_at(100), 120);
  EXPECT_EQ(curve.new_frame_at(310), 260);
  EXPECT_DOUBLE_EQ(curve.new_frame_at(50), 60);
  EXPECT_EQ(curve.new_frame_at(399), 349);
  for (double x : {3.5, 77.0, 180.25, 333.0})
    EXPECT_NEAR(curve.old_frame_at(curve.new_frame_at(x)), x, 1e-12);

  // Non-default first frame numbers: pins are AMC numbers.
  clip.first_frame = 1000;
  const std::vector<WarpPin> late{{1100, 1050}};
  EXPECT_EQ(map_warp(clip, late).old_frame_at(50), 100);

  // Monotone everywhere, and old_frames() agrees with old_frame_at().
  const std::vector<double> olds = curve.old_frames();
  ASSERT_EQ(int(olds.size()), curve.new_frame_count());
  for (std::size_t i = 1; i < olds.size(); ++i) EXPECT_GT(olds[i], olds[i - 1]);
  EXPECT_EQ(olds[120], 100);
}

TEST(WarpCurve, ParsesPins) {
  const std::vector<WarpPin> pins = parse_warp_pins("328:300, 400:390 ,500:+510");
  ASSERT_EQ(pins.size(), 3u);
  EXPECT_EQ(pins[0].old_frame, 328);
  EXPECT_EQ(pins[0].new_frame, 300);
  EXPECT_EQ(pins[1].old_frame, 400);
  EXPECT_EQ(pins[2].new_frame, 510);
  EXPECT_EQ(parse_warp_pins("10.5:12").front().old_frame, 10.5);
  for (const char* bad : {"", " ", "abc", "328", "328:", ":300", "1:2:3", "1:2,", ",1:2", "1;2",
                          "1:2,,3:4", "1:x", "nan:3", "1:inf"}) {
    EXPECT_THROW(parse_warp_pins(bad), InputError) << "'" << bad << "'";
  }
}

// A map file saved by a Windows editor: its byte order mark is not part of the first row
// (it was, and made that row of numbers a header, losing its pin), and CRLF ends a line.
TEST(WarpCurve, MapFileWithAByteOrderMarkKeepsItsFirstRow) {
  const std::vector<WarpPin> pins = parse_warp_map_file(
      "\xEF\xBB\xBF"
      "1,1\r\n5,9\r\n",
      "map.csv", 1);
  ASSERT_EQ(pins.size(), 2u);
  EXPECT_EQ(pins[0].old_frame, 1);
  EXPECT_EQ(pins[0].new_frame, 1);
  EXPECT_EQ(pins[1].old_frame, 9);
  EXPECT_EQ(pins[1].new_frame, 5);
}

TEST(WarpCurve, RejectsBadPinsAndSpeeds) {
  {
    // Lengths that cannot be meant, or held: an error, not an allocation failure.
    const Motion m = zero_motion(1, 400);
    EXPECT_THROW(speed_warp(m, 1e-6), InputError);
    EXPECT_THROW(fps_warp(m, 1e12), InputError);
    const WarpPin far[] = {{300, 2e9}};
    EXPECT_THROW(map_warp(m, far), InputError);
    EXPECT_EQ(speed_warp(m, 399.0 / (WarpCurve::max_warped_frames - 1)).new_frame_count(),
              WarpCurve::max_warped_frames);
  }
  const Motion clip = zero_motion(1, 400);
  auto map = [&](std::vector<WarpPin> pins) { return map_warp(clip, pins); };
  EXPECT_THROW(map({{200, 150}, {100, 180}}), InputError);  // old column decreases
  EXPECT_THROW(map({{100, 180}, {200, 150}}), InputError);  // new column decreases
  EXPECT_THROW(map({{100, 180}, {100, 190}}), InputError);  // old column repeats
  EXPECT_THROW(map({{100, 180}, {150, 180}}), InputError);  // new column repeats
  EXPECT_THROW(map({{1, 5}}), InputError);                  // would move the first frame
  EXPECT_THROW(map({{50, 1}}), InputError);                 // lands on the first frame
  EXPECT_THROW(map({{0, 10}}), InputError);                 // before the first frame
  EXPECT_THROW(map({{401, 420}}), InputError);              // after the last frame
  EXPECT_NO_THROW(map({{400, 420}}));                       // the last frame itself
  EXPECT_NO_THROW(map({{1, 1}, {100, 90}}));                // first frame on itself
  try {
    map({{200, 150}, {100, 180}});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("100:180"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
  for (double s : {0.0, -1.0, -0.0, std::nan(""), HUGE_VAL})
    EXPECT_THROW(speed_warp(clip, s), InputError) << s;
  for (double f : {0.0, -24.0, std::nan("")}) EXPECT_THROW(fps_warp(clip, f), InputError) << f;
  EXPECT_THROW(WarpCurve({{0, 0}, {5, 3}, {4, 6}}, 120), InputError);
  EXPECT_THROW(WarpCurve({{1, 0}, {5, 3}}, 120), InputError);
  EXPECT_THROW(WarpCurve({{0, 0}, {5, 3}}, 0), InputError);
}

// ---------------------------------------------------------------------------------------------
// Sampling

TEST(Sampling, IdentityWarpsReproduceTheChannelsExactly) {
  const Skeleton skeleton = test_skeleton();
  Motion motion = lively_motion(skeleton, 60);
  motion.first_frame = 1;
  const std::vector<WarpPin> on_themselves{{1, 1}, {20, 20}, {45, 45}};
  const std::vector<WarpPin> none;
  for (const WarpCurve& curve : {speed_warp(motion, 1), map_warp(motion, on_themselves),
                                 map_warp(motion, none), fps_warp(motion, 120)}) {
    const Motion warped = warp_motion(skeleton, motion, curve);
    EXPECT_EQ(warped.first_frame, motion.first_frame);
    EXPECT_EQ(warped.channel_count, motion.channel_count);
    EXPECT_EQ(warped.channels, motion.channels);  // bit for bit
  }
}

TEST(Sampling, WholeOldFramesAreCopiedBitForBit) {
  const Skeleton skeleton = test_skeleton();
  const Motion motion = lively_motion(skeleton, 31);
  const Motion slow = warp_motion(skeleton, motion, speed_warp(motion, 0.25));
  ASSERT_EQ(slow.frame_count(), 121);
  for (int f = 0; f < motion.frame_count(); ++f)
    for (int c = 0; c < motion.channel_count; ++c)
      ASSERT_EQ(slow.frame(4 * f)[c], motion.frame(f)[c]) << "frame " << f << " channel " << c;
  const Motion fast = warp_motion(skeleton, motion, speed_warp(motion, 3));
  ASSERT_EQ(fast.frame_count(), 11);
  for (int f = 0; f < fast.frame_count(); ++f)
    for (int c = 0; c < motion.channel_count; ++c)
      ASSERT_EQ(fast.frame(f)[c], motion.frame(3 * f)[c]);
}

TEST(Sampling, MidpointLerpsTranslationsAndSlerpsThreeDofRotations) {
  const Skeleton skeleton = test_skeleton();
  ASSERT_EQ(skeleton.bones.size(), 5u);
  // Two poses far apart: every channel differs a lot.
  Motion motion = zero_motion(skeleton.channel_count, 2);
  for (int c = 0; c < skeleton.channel_count; ++c) {
    motion.frame(0)[c] = 0.3 + 0.2 * std::sin(c);
    motion.frame(1)[c] = -0.9 + 1.4 * std::cos(2 * c);
  }
  for (double u : {0.5, 0.25, 0.9}) {
    SCOPED_TRACE(u);
    std::vector<double> out(std::size_t(skeleton.channel_count));
    sample_motion(skeleton, motion, u, {}, out);
    const auto a = motion.frame(0), b = motion.frame(1);
    for (const Bone& bone : skeleton.bones) {
      SCOPED_TRACE(bone.name);
      const int rotations = rotation_count(bone);
      for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
        const int c = bone.channel_offset + int(d);
        // Translations, lengths, and the angles of 1- and 2-DOF bones: linear.
        if (!is_rotation(bone.dofs[d]) || rotations < 3) {
          EXPECT_NEAR(out[c], a[c] + u * (b[c] - a[c]), 1e-15) << dof_name(bone.dofs[d]);
        }
      }
      if (rotations == 3) {
        // The Euler output, rebuilt in the bone's own DOF order, is the geodesic point.
        const Eigen::Matrix3d ra = hand_motion_rotation(bone, a),
                              rb = hand_motion_rotation(bone, b);
        const Eigen::Matrix3d got = hand_motion_rotation(bone, out);
        EXPECT_GT(angle_between(ra, rb), 1.0);
        EXPECT_LT(angle_between(got, geodesic(ra, rb, u)), 1e-12);
        EXPECT_NEAR(angle_between(ra, got), u * angle_between(ra, rb), 1e-12);
        EXPECT_NEAR(angle_between(got, rb), (1 - u) * angle_between(ra, rb), 1e-12);
      }
    }
  }
}

TEST(Sampling, SlerpTakesTheShorterArc) {
  const Skeleton skeleton = test_skeleton();
  const Bone& root = skeleton.bones[0];
  Motion motion = zero_motion(skeleton.channel_count, 2);
  // Root RZ from 170° to -170°: 20° apart the short way (through 180°), 340° the long way.
  motion.frame(0)[root.channel_offset + 3] = 170 * deg;
  motion.frame(1)[root.channel_offset + 3] = -170 * deg;
  std::vector<double> out(std::size_t(skeleton.channel_count));
  sample_motion(skeleton, motion, 0.5, motion.frame(0), out);
  EXPECT_NEAR(out[root.channel_offset + 3], 180 * deg, 1e-12);  // not 0
  EXPECT_NEAR(out[root.channel_offset + 4], 0, 1e-12);
  EXPECT_NEAR(out[root.channel_offset + 5], 0, 1e-12);
}

// A root turning through 400° in steps of 100° (with some tilt): sampled finely, every
// angle moves in small steps, the heading keeps counting past 180° and 360°, and the
// whole frames are the input's.
TEST(Sampling, EulerOutputIsContinuousAcrossAFullTurnOfTheRoot) {
  const Skeleton skeleton = test_skeleton();
  const Bone& root = skeleton.bones[0];  // order TX TY TZ RZ RY RX
  const int rz = root.channel_offset + 3, ry = root.channel_offset + 4,
            rx = root.channel_offset + 5;
  Motion motion = zero_motion(skeleton.channel_count, 5);
  for (int f = 0; f < 5; ++f) {
    motion.frame(f)[rz] = 100 * deg * f;
    motion.frame(f)[ry] = (f % 2 ? 12 : -8) * deg;
    motion.frame(f)[rx] = (f % 2 ? -15 : 10) * deg;
  }
  const Motion warped = warp_motion(skeleton, motion, speed_warp(motion, 0.05));
  ASSERT_EQ(warped.frame_count(), 81);
  for (int i = 1; i < warped.frame_count(); ++i) {
    const auto previous = warped.frame(i - 1), now = warped.frame(i);
    EXPECT_GT(now[rz], previous[rz]) << "frame " << i;
    EXPECT_LT(now[rz] - previous[rz], 10 * deg) << "frame " << i;
    EXPECT_LT(std::abs(now[ry] - previous[ry]), 5 * deg) << "frame " << i;
    EXPECT_LT(std::abs(now[rx] - previous[rx]), 5 * deg) << "frame " << i;
  }
  EXPECT_EQ(warped.frame(80)[rz], 400 * deg);
  EXPECT_NEAR(warped.frame(50)[rz], 250 * deg, 8 * deg);
}

// ---------------------------------------------------------------------------------------------
// A sparse CMU clip: every 20th frame of a walk, so neighbouring poses are far apart.

struct Clip {
  Skeleton skeleton;
  Motion sparse;
};

Clip sparse_walk() {
  Clip clip;
  clip.skeleton = read_asf(test::shared_path("mocap/cmu/07-walk.asf"));
  const Motion dense = read_amc(test::shared_path("mocap/cmu/07_05-walk.amc"), clip.skeleton);
  clip.sparse.channel_count = dense.channel_count;
  clip.sparse.first_frame = 1;
  clip.sparse.frames_per_second = dense.frames_per_second / 20;
  for (int f = 0; f < dense.frame_count(); f += 20)
    clip.sparse.channels.insert(clip.sparse.channels.end(), dense.frame(f).begin(),
                                dense.frame(f).end());
  return clip;
}

// Forward kinematics written out again for the expected poses: each bone's motion rotation
// comes from `local_rotation` (so the sampled Euler angles are never used), the rest follows
// kinematics.h's formula.
std::vector<Eigen::Vector3d> expected_tips(const Skeleton& skeleton,
                                           std::span<const double> translations_and_lengths,
                                           const std::vector<Eigen::Matrix3d>& local_rotation) {
  std::vector<Eigen::Matrix3d> world(skeleton.bones.size());
  std::vector<Eigen::Vector3d> tip(skeleton.bones.size());
  for (std::size_t i = 0; i < skeleton.bones.size(); ++i) {
    const Bone& bone = skeleton.bones[i];
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    double length = bone.length;
    for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
      const double v = translations_and_lengths[bone.channel_offset + d];
      if (is_translation(bone.dofs[d])) translation[int(dof_axis(bone.dofs[d]))] = v;
      if (bone.dofs[d] == Dof::l) length += v;
    }
    if (bone.parent < 0) {
      world[i] = bone.axis * local_rotation[i];
      tip[i] = bone.offset + translation;
      continue;
    }
    const Eigen::Matrix3d parent_frame = world[std::size_t(bone.parent)] * bone.axis;
    world[i] = parent_frame * local_rotation[i] * bone.axis_inverse;
    tip[i] = tip[std::size_t(bone.parent)] + parent_frame * translation +
             world[i] * bone.direction * length;
  }
  return tip;
}

TEST(SparseClip, WarpedForwardKinematicsMatchesIndependentSlerp) {
  KINEMA_REQUIRE_SHARED();
  const Clip clip = sparse_walk();
  const Skeleton& skeleton = clip.skeleton;
  const Motion& sparse = clip.sparse;
  ASSERT_GT(sparse.frame_count(), 10);

  // Ten new frames per old one: old frame i/10.
  const Motion warped = warp_motion(skeleton, sparse, speed_warp(sparse, 0.1));
  ASSERT_EQ(warped.frame_count(), 10 * (sparse.frame_count() - 1) + 1);
  const Poses poses = forward_kinematics(skeleton, warped);

  double largest_step = 0, worst = 0, worst_if_euler_lerped = 0;
  std::vector<double> lerped(std::size_t(sparse.channel_count));
  for (int i = 0; i < warped.frame_count(); ++i) {
    const int below = std::min(i / 10, sparse.frame_count() - 2);
    const double u = (i - 10 * below) / 10.0;
    const auto a = sparse.frame(below), b = sparse.frame(below + 1);
    for (int c = 0; c < sparse.channel_count; ++c) lerped[c] = a[c] + u * (b[c] - a[c]);
    std::vector<Eigen::Matrix3d> local(skeleton.bones.size()), local_lerped(skeleton.bones.size());
    for (std::size_t n = 0; n < skeleton.bones.size(); ++n) {
      const Bone& bone = skeleton.bones[n];
      const Eigen::Matrix3d ra = hand_motion_rotation(bone, a), rb = hand_motion_rotation(bone, b);
      local_lerped[n] = hand_motion_rotation(bone, lerped);
      local[n] = rotation_count(bone) == 3 ? geodesic(ra, rb, u) : local_lerped[n];
      largest_step = std::max(largest_step, angle_between(ra, rb));
    }
    const std::vector<Eigen::Vector3d> expected = expected_tips(skeleton, lerped, local);
    const std::vector<Eigen::Vector3d> naive = expected_tips(skeleton, lerped, local_lerped);
    const auto tips = poses.tips(i);
    for (std::size_t n = 0; n < skeleton.bones.size(); ++n) {
      worst = std::max(worst, (tips[n] - expected[n]).norm());
      worst_if_euler_lerped = std::max(worst_if_euler_lerped, (naive[n] - expected[n]).norm());
    }
    // The midpoint of each 3-DOF bone is the geodesic midpoint.
    if (u == 0.5) {
      for (const Bone& bone : skeleton.bones) {
        if (rotation_count(bone) != 3) continue;
        const Eigen::Matrix3d ra = hand_motion_rotation(bone, a),
                              rb = hand_motion_rotation(bone, b);
        const Eigen::Matrix3d mid = hand_motion_rotation(bone, warped.frame(i));
        EXPECT_NEAR(angle_between(ra, mid), angle_between(mid, rb), 1e-9) << bone.name;
        EXPECT_NEAR(angle_between(ra, mid), angle_between(ra, rb) / 2, 1e-9) << bone.name;
      }
    }
  }
  // The data really is sparse (neighbours tens of degrees apart), and the check has teeth:
  // interpolating the Euler angles linearly would miss by far more than the tolerance.
  EXPECT_GT(largest_step, 60 * deg);
  EXPECT_GT(worst_if_euler_lerped, 1e-2);
  EXPECT_LT(worst, 1e-6);
}

TEST(SparseClip, WarpedEulerCurvesAreContinuous) {
  KINEMA_REQUIRE_SHARED();
  const Clip clip = sparse_walk();
  const std::vector<WarpPin> pins{{10, 30}, {20, 35}};
  const Motion warped = warp_motion(clip.skeleton, clip.sparse, map_warp(clip.sparse, pins));
  for (const Bone& bone : clip.skeleton.bones) {
    for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
      if (!is_rotation(bone.dofs[d])) continue;
      const int c = bone.channel_offset + int(d);
      for (int i = 1; i < warped.frame_count(); ++i) {
        // Neighbouring outputs are at most half an old step apart; no output jumps by turns.
        ASSERT_LT(std::abs(warped.frame(i)[c] - warped.frame(i - 1)[c]), 120 * deg)
            << bone.name << " " << dof_name(bone.dofs[d]) << " frame " << i;
      }
    }
  }
}

}  // namespace
}  // namespace kinema
