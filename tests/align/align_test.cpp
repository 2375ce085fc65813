// align.h and dtw.h: a motion warped by known smooth curves is aligned back to its source
// (also moved and turned, and at another frame rate); the banded DTW against a plain
// O(n·m) one written here; the curve's monotone fit; bad input.
#include "kinema/align/align.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "kinema/base/error.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/mocap/rotation.h"
#include "support/test_support.h"

namespace kinema {
namespace {

constexpr double pi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// An independent DTW: the whole cost matrix, the same recurrence and tie order (diagonal,
// then from above, then from the left), cells outside |j - i·slope| <= half_width barred.

struct PlainDtw {
  double cost = 0;
  std::vector<std::array<int, 2>> path;
};

double plain_distance(std::span<const float> a, std::span<const float> b) {
  double d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d += (double(a[k]) - b[k]) * (double(a[k]) - b[k]);
  return d;
}

PlainDtw plain_dtw(const FrameFeatures& a, const FrameFeatures& b, double half_width,
                   double slope) {
  const int n = a.frames, m = b.frames;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> D(std::size_t(n * m), inf);
  const auto at = [&](int i, int j) { return i < 0 || j < 0 ? inf : D[std::size_t(i * m + j)]; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      if (std::abs(j - i * slope) > half_width + 1e-9) continue;
      double before = i == 0 && j == 0 ? 0.0 : at(i - 1, j - 1);
      if (!(i == 0 && j == 0)) before = std::min({at(i - 1, j - 1), at(i - 1, j), at(i, j - 1)});
      if (before < inf) D[std::size_t(i * m + j)] = before + plain_distance(a.frame(i), b.frame(j));
    }
  PlainDtw result;
  result.cost = at(n - 1, m - 1);
  int i = n - 1, j = m - 1;
  while (true) {
    result.path.push_back({i, j});
    if (i == 0 && j == 0) break;
    const double d = at(i - 1, j - 1), up = at(i - 1, j), left = at(i, j - 1);
    if (d <= up && d <= left)
      --i, --j;
    else if (up <= left)
      --i;
    else
      --j;
  }
  std::reverse(result.path.begin(), result.path.end());
  return result;
}

FrameFeatures random_features(int frames, int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal;
  FrameFeatures f;
  f.frames = frames;
  f.size = size;
  // A random walk, so that neighbouring frames are alike as in a motion.
  f.values.resize(std::size_t(frames * size));
  for (int i = 0; i < frames; ++i)
    for (int k = 0; k < size; ++k)
      f.values[std::size_t(i * size + k)] =
          (i ? f.values[std::size_t((i - 1) * size + k)] : 0.0f) + 0.3f * normal(rng);
  return f;
}

void expect_same_as_plain(const FrameFeatures& a, const FrameFeatures& b, int half_width) {
  const double slope = double(b.frames - 1) / (a.frames - 1);
  const DtwPath banded =
      banded_dtw(a, b, sakoe_chiba_band(a.frames, b.frames, half_width, slope), false);
  const PlainDtw plain = plain_dtw(a, b, half_width, slope);
  ASSERT_TRUE(banded.reached);
  EXPECT_NEAR(banded.cost, plain.cost, 1e-5 * plain.cost);
  EXPECT_EQ(banded.cells, plain.path);
}

TEST(BandedDtw, EqualsThePlainDtwOnRandomWalks) {
  const FrameFeatures a = random_features(70, 6, 1), b = random_features(55, 6, 2);
  expect_same_as_plain(a, b, 1000);  // no band
  expect_same_as_plain(a, b, 8);
  expect_same_as_plain(b, a, 5);
}

TEST(BandedDtw, AnOpenEndStopsWhereTheMotionEnds) {
  // The motion is the reference's first 40 frames: an open end finds them.
  const FrameFeatures a = random_features(100, 4, 3);
  FrameFeatures b = a;
  b.frames = 40;
  b.values.resize(std::size_t(40 * 4));
  const DtwPath path = banded_dtw(a, b, sakoe_chiba_band(100, 40, 10, 1.0), true);
  ASSERT_TRUE(path.reached);
  EXPECT_EQ(path.cells.back(), (std::array<int, 2>{39, 39}));
  EXPECT_EQ(path.cost, 0.0);
  EXPECT_FALSE(banded_dtw(a, b, sakoe_chiba_band(100, 40, 10, 1.0), false).reached);
}

TEST(BandedDtw, MemoryIsTheBand) {
  const DtwBand band = sakoe_chiba_band(1000, 1000, 100, 1.0);
  EXPECT_LE(band.cells(), 1000LL * 201);
  EXPECT_GE(band.cells(), 1000LL * 150);
}

// ---------------------------------------------------------------------------------------------
// The curve

TEST(CurveFit, AStaircaseBecomesAStrictlyIncreasingCurveThroughItsMiddle) {
  // Every row twice as far as the one before (a motion at half speed): rows cover two
  // columns each; the row means lie on j = 2i + 0.5, the ends pinned to (0, 0) and the end.
  std::vector<std::array<int, 2>> path;
  for (int i = 0; i < 100; ++i) path.push_back({i, 2 * i}), path.push_back({i, 2 * i + 1});
  CurveFit fit;
  fit.knot_spacing = 10;
  const std::vector<double> curve = fit_warp_curve(path, fit);
  ASSERT_EQ(curve.size(), 100u);
  EXPECT_EQ(curve.front(), 0.0);
  EXPECT_EQ(curve.back(), 199.0);
  for (std::size_t i = 1; i < curve.size(); ++i) EXPECT_GT(curve[i], curve[i - 1]);
  for (int i = 20; i < 80; ++i) EXPECT_NEAR(curve[std::size_t(i)], 2 * i + 0.5, 0.05) << i;
}

TEST(CurveFit, SlopesAreLimitedByTheLargestSpeed) {
  // A path that stands still for 50 rows, then jumps 100 columns in one row.
  std::vector<std::array<int, 2>> path;
  for (int i = 0; i < 50; ++i) path.push_back({i, 0});
  for (int j = 1; j <= 100; ++j) path.push_back({50, j});
  for (int i = 51; i < 100; ++i) path.push_back({i, 100 + (i - 50)});
  CurveFit fit;
  fit.knot_spacing = 5;
  fit.max_speed = 3.0;
  const std::vector<double> curve = fit_warp_curve(path, fit);
  for (std::size_t i = 1; i < curve.size(); ++i) {
    EXPECT_GT(curve[i] - curve[i - 1], 1.0 / 3.0 - 1e-9) << i;
    EXPECT_LT(curve[i] - curve[i - 1], 3.0 + 1e-9) << i;
  }
}

TEST(MonotoneCubic, DoesNotOvershootAStep) {
  const MonotoneCubic curve({0, 1, 2, 3, 4}, {0, 0, 1, 1, 1}, 100);
  double previous = -1;
  for (double x = 0; x <= 4; x += 0.01) {
    const double y = curve(x);
    EXPECT_GE(y, previous - 1e-12);
    EXPECT_GE(y, 0.0);
    EXPECT_LE(y, 1.0);
    previous = y;
  }
}

// ---------------------------------------------------------------------------------------------
// Recovery of known warps

// A smooth warp whose speed swings between about 0.5x and 2x: new frame u shows old frame
// g(u), g' = 2^(amplitude · sin(2π u / period + phase)), up to the motion's last frame.
WarpCurve swinging_warp(const Motion& motion, double period, double phase,
                        double amplitude = 0.98) {
  const double last = motion.frame_count() - 1;
  std::vector<WarpKnot> knots{{0, 0, false}};
  for (int u = 0; knots.back().old_frame < last; ++u) {
    const double speed = std::exp2(amplitude * std::sin(2 * pi * (u + 0.5) / period + phase));
    const double old_frame = std::min(knots.back().old_frame + speed, last);
    knots.push_back({u + 1.0, old_frame, false});
  }
  return WarpCurve(std::move(knots), motion.frames_per_second);
}

// Turns the root of every frame by `turn_deg` about the up axis (y) and moves it by
// `shift` in world units: the same performance elsewhere, facing elsewhere.
Motion moved_and_turned(const Skeleton& skeleton, Motion motion, double turn_deg,
                        const Eigen::Vector3d& shift) {
  const Bone& root = skeleton.bones[0];
  const BoneChannels& kind = root.channels;
  const Eigen::Matrix3d turn = axis_rotation(Axis::y, turn_deg * pi / 180);
  for (int f = 0; f < motion.frame_count(); ++f) {
    std::span<double> frame = motion.frame(f);
    std::array<double, 3> angles{};
    for (int n = 0; n < 3; ++n)
      angles[std::size_t(n)] = frame[std::size_t(root.channel_offset + kind.rotation[n])];
    const Eigen::Matrix3d m = euler_to_matrix(angles, kind.axes());
    const Eigen::Matrix3d turned = root.axis_inverse * turn * root.axis * m;
    const std::array<double, 3> out = matrix_to_euler(turned, kind.rotation_axes, angles);
    for (int n = 0; n < 3; ++n)
      frame[std::size_t(root.channel_offset + kind.rotation[n])] = out[std::size_t(n)];
    Eigen::Vector3d t;
    for (int n = 0; n < 3; ++n)
      t[n] = frame[std::size_t(root.channel_offset + kind.translation[n])];
    t = turn * (root.offset + t) + shift - root.offset;
    for (int n = 0; n < 3; ++n)
      frame[std::size_t(root.channel_offset + kind.translation[n])] = t[n];
  }
  return motion;
}

struct Recovery {
  double largest_error = 0;  // in the motion's frames, outside the first and last 5%
  int at = 0;
};

// Aligns `warped` (the source retimed by `curve`, perhaps moved and resampled by `to_motion`
// frames per reference... ) and compares with the known inverse of the curve.
Recovery recover(const Clip& source, const Clip& warped, const WarpCurve& curve,
                 double motion_frames_per_new_frame) {
  const Alignment alignment = align_clips(source, warped, {});
  EXPECT_FALSE(alignment.band_edge_at) << *alignment.band_edge_at;
  Recovery r;
  const int n = source.motion.frame_count();
  EXPECT_EQ(int(alignment.motion_frames.size()), n);
  for (int i = n / 20; i < n - n / 20; ++i) {
    const double expected = curve.new_frame_at(i) * motion_frames_per_new_frame;
    const double error = std::abs(alignment.motion_frames[std::size_t(i)] - expected);
    if (error > r.largest_error) r.largest_error = error, r.at = i;
  }
  return r;
}

void check_recovery(const Clip& source, double length_unit_per_metre) {
  const Skeleton& skeleton = source.skeleton;
  // Held back from the code: three swings, not tuned to it.
  const std::array<std::array<double, 2>, 3> swings{{{180, 0.3}, {260, 2.0}, {130, 4.4}}};
  for (const auto& [period, phase] : swings) {
    const WarpCurve curve = swinging_warp(source.motion, period, phase);
    Clip warped = source;
    warped.motion = warp_motion(skeleton, source.motion, curve);
    const Recovery plain = recover(source, warped, curve, 1.0);
    EXPECT_LT(plain.largest_error, 1.0) << "period " << period << " at " << plain.at;

    // 3 m away and turned 90°.
    Clip moved = warped;
    moved.motion = moved_and_turned(skeleton, warped.motion, 90,
                                    Eigen::Vector3d(3 * length_unit_per_metre, 0, 0));
    const Recovery far = recover(source, moved, curve, 1.0);
    EXPECT_LT(far.largest_error, 1.0) << "period " << period << " at " << far.at;

    // The warped copy at 30 frames/s against the source at 120.
    Clip slow = warped;
    slow.motion = warp_motion(skeleton, warped.motion, fps_warp(warped.motion, 30));
    const Recovery rates = recover(source, slow, curve, 30.0 / 120.0);
    EXPECT_LT(rates.largest_error, 1.0) << "period " << period << " at " << rates.at;
  }
}

TEST(AlignRecovery, MovedAndTurnedCopyHasTheSamePoseFeatures) {
  const Clip clip = read_clip(test::sample_asf, test::sample_amc);
  const std::vector<int> joints = select_joints(clip.skeleton, {});
  const Motion moved =
      moved_and_turned(clip.skeleton, clip.motion, 90, Eigen::Vector3d(100, 0, 50));
  // The turn is a turn of the world: every tip turned and shifted.
  Pose a, b;
  forward_kinematics(clip.skeleton, clip.motion.frame(10), a);
  forward_kinematics(clip.skeleton, moved.frame(10), b);
  const Eigen::Matrix3d turn = axis_rotation(Axis::y, pi / 2);
  for (std::size_t k = 0; k < a.tip.size(); ++k)
    EXPECT_LT((turn * a.tip[k] + Eigen::Vector3d(100, 0, 50) - b.tip[k]).norm(), 1e-6);
  const FrameFeatures fa = motion_features(clip.skeleton, clip.motion, joints, 0.5);
  const FrameFeatures fb = motion_features(clip.skeleton, moved, joints, 0.5);
  for (std::size_t k = 0; k < fa.values.size(); ++k)
    ASSERT_NEAR(fa.values[k], fb.values[k], 1e-4) << k;
}

TEST(AlignRecovery, SampleWalk) {
  // data/sample.asf is in decimetres.
  check_recovery(read_clip(test::sample_asf, test::sample_amc), 10);
}

TEST(AlignRecovery, CmuWalk) {
  KINEMA_REQUIRE_SHARED();
  // CMU's ASF: `length 0.45`, a unit of 1/0.45 inches.
  check_recovery(read_clip(test::shared_path("mocap/cmu/07-walk.asf"),
                           test::shared_path("mocap/cmu/07_05-walk.amc")),
                 0.45 / 0.0254);
}

TEST(AlignRecovery, PiecewiseLinearMapIsFoundNearItsCorners) {
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  const std::vector<WarpPin> pins{{100, 160}, {250, 260}};  // slow, then fast
  const WarpCurve curve = map_warp(source.motion, pins);
  Clip warped = source;
  warped.motion = warp_motion(source.skeleton, source.motion, curve);
  // The first pin is 60 frames off the diagonal: a band of a tenth (40 frames) misses it,
  // and says so.
  const Alignment narrow = align_clips(source, warped, {});
  ASSERT_TRUE(narrow.band_edge_at);
  EXPECT_GT(*narrow.band_edge_at, 20);
  EXPECT_LT(*narrow.band_edge_at, 100);
  AlignOptions options;
  options.window_seconds = 1.0;
  const Alignment alignment = align_clips(source, warped, options);
  EXPECT_FALSE(alignment.band_edge_at);
  for (const WarpPin& pin : pins) {
    const int reference = int(pin.old_frame) - source.motion.first_frame;
    EXPECT_NEAR(alignment.motion_frames[std::size_t(reference)],
                pin.new_frame - warped.motion.first_frame, 3.0);
  }
}

TEST(AlignDtw, AgreesWithThePlainDtwOnAWalk) {
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  const WarpCurve curve = swinging_warp(source.motion, 150, 1.0);
  const Motion warped = warp_motion(source.skeleton, source.motion, curve);
  const std::vector<int> joints = select_joints(source.skeleton, {"arms", "legs"});
  const FrameFeatures a = motion_features(source.skeleton, source.motion, joints, 0.0);
  FrameFeatures b = motion_features(source.skeleton, warped, joints, 0.0);
  expect_same_as_plain(a, b, 40);
  expect_same_as_plain(a, b, 10000);
}

// ---------------------------------------------------------------------------------------------
// Bad input

std::string subject_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.subject();
  }
  return "(no error)";
}

TEST(AlignBadInput, SkeletonsWithoutSharedNames) {
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  Clip other = source;
  for (Bone& bone : other.skeleton.bones) bone.name = "x" + bone.name;
  EXPECT_EQ(subject_of([&] { align_clips(source, other, {}); }), "joints");
}

TEST(AlignBadInput, EmptySelection) {
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  AlignOptions options;
  options.joints = {"nosuchbone"};
  EXPECT_EQ(subject_of([&] { align_clips(source, source, options); }), "joints");
  // Every arm renamed in the motion: the selection shares nothing.
  Clip other = source;
  const std::vector<int> arms = select_joints(source.skeleton, {"arms"});
  ASSERT_FALSE(arms.empty());
  for (int b : arms) other.skeleton.bones[std::size_t(b)].name += "_renamed";
  options.joints = {"arms"};
  EXPECT_EQ(subject_of([&] { align_clips(source, other, options); }), "joints");
}

TEST(AlignBadInput, WindowTooNarrow) {
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  Clip fast = source;
  fast.motion = warp_motion(source.skeleton, source.motion, speed_warp(source.motion, 2.0));
  AlignOptions options;
  options.window_seconds = 0;
  try {
    align_clips(source, fast, options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "window");
    EXPECT_NE(std::string(e.what()).find("widen the window"), std::string::npos) << e.what();
  }
}

TEST(AlignBadInput, BadOptions) {
  const Clip source = read_clip(test::sample_asf, test::sample_amc);
  AlignOptions options;
  options.max_speed = 0.5;
  EXPECT_EQ(subject_of([&] { align_clips(source, source, options); }), "max_speed");
  options = {};
  options.velocity_weight = -1;
  EXPECT_EQ(subject_of([&] { align_clips(source, source, options); }), "velocity_weight");
  options = {};
  options.window_seconds = -1;
  EXPECT_EQ(subject_of([&] { align_clips(source, source, options); }), "window");
}

TEST(AlignPresets, ArmsAndLegsFromTheNames) {
  const Clip clip = read_clip(test::sample_asf, test::sample_amc);
  const auto names = [&](const std::string& preset) {
    std::vector<std::string> out;
    for (int b : select_joints(clip.skeleton, {preset}))
      out.push_back(clip.skeleton.bones[std::size_t(b)].name);
    return out;
  };
  const std::vector<std::string> arms = names("arms"), legs = names("legs");
  EXPECT_NE(std::find(arms.begin(), arms.end(), "lhumerus"), arms.end());
  EXPECT_NE(std::find(arms.begin(), arms.end(), "rhand"), arms.end());
  EXPECT_EQ(std::find(arms.begin(), arms.end(), "lfemur"), arms.end());
  EXPECT_NE(std::find(legs.begin(), legs.end(), "lfemur"), legs.end());
  EXPECT_NE(std::find(legs.begin(), legs.end(), "rtoes"), legs.end());
  EXPECT_EQ(std::find(legs.begin(), legs.end(), "thorax"), legs.end());
  EXPECT_EQ(names("body").size(), clip.skeleton.bones.size() - 1);
}

}  // namespace
}  // namespace kinema
