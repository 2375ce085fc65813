// Trails (trail.h): which frames a video's trail runs through, that its capsules join the
// joints' positions of those frames, their fading, and bad joint names.
#include "kinema/render/trail.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/scene_view.h"
#include "support/render_support.h"
#include "support/test_support.h"
#include "support/walker_support.h"

namespace kinema::render {
namespace {

const test::SampleClip& sample() { return test::sample_clip(); }

ClipView trail_view(std::vector<std::string> trail, double seconds = 0.5) {
  ClipOptions options;
  options.width = 320;
  options.height = 240;
  options.trail = std::move(trail);
  options.trail_seconds = seconds;
  return ClipView::analyse(sample().skeleton, sample().motion, options);
}

TEST(TrailFrames, TheLastWindowOfFramesOldestFirst) {
  EXPECT_EQ(trail_frame_indices(10, 4), (std::vector<int>{6, 7, 8, 9, 10}));
  EXPECT_EQ(trail_frame_indices(2, 4), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(trail_frame_indices(0, 4), (std::vector<int>{0}));
  EXPECT_EQ(trail_frame_indices(13, 8, 4), (std::vector<int>{5, 8, 12, 13}));
  EXPECT_EQ(trail_frame_indices(12, 8, 4), (std::vector<int>{4, 8, 12}));
}

TEST(TrailFrames, SomeThirtyPointsASecond) {
  EXPECT_EQ(trail_frame_step(120), 4);
  EXPECT_EQ(trail_frame_step(60), 2);
  EXPECT_EQ(trail_frame_step(30), 1);
  EXPECT_EQ(trail_frame_step(24), 1);
  EXPECT_EQ(trail_frame_step(1), 1);
}

TEST(TrailFrames, ALongWindowIsSteppedAtFixedFrames) {
  const std::vector<int> a = trail_frame_indices(5000, 1000), b = trail_frame_indices(5001, 1000);
  EXPECT_LE(a.size(), std::size_t(max_trail_segments) + 1);
  EXPECT_EQ(a.back(), 5000);
  EXPECT_EQ(b.back(), 5001);
  EXPECT_GE(a.front(), 4000);
  const int step = a[1] - a[0];
  EXPECT_GT(step, 1);
  // The points between the window's ends are at multiples of the step, so that they stay
  // where they were a frame earlier: b's are a's, but for a's oldest, now out of the window.
  for (std::size_t k = 1; k + 1 < b.size(); ++k) EXPECT_EQ(b[k] % step, 0) << k;
  EXPECT_EQ(b.front(), 4001);
  for (int g : std::vector<int>(a.begin() + 1, a.end()))
    EXPECT_NE(std::find(b.begin(), b.end(), g), b.end()) << g;
}

// At 120 frames/s, 0.5 s is 60 frames, a point every 4th: 16 segments from frame 141 to
// frame 201, each joining the forward kinematics of two of those frames in turn.
TEST(ClipViewTrail, CapsulesJoinTheJointsPositionsOfTheLastSeconds) {
  const ClipView view = trail_view({"lhand", "root"});
  const int f = 201;
  std::vector<int> frames{141};  // from f - 60
  for (int g = 144; g < f; g += 4) frames.push_back(g);
  frames.push_back(f);
  EXPECT_EQ(view.trail_frames(f), frames);
  const Figure hand = view.trails(f, view.options().figure, 0, 1);
  ASSERT_EQ(hand.capsules.size(), frames.size() - 1);
  const int bone = sample().skeleton.find_bone("lhand");
  const auto tip = [&](int g) -> Eigen::Vector3f {
    return view.pose(g).tip[std::size_t(bone)].cast<float>();
  };
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) {
    EXPECT_TRUE(hand.capsules[k].start.isApprox(tip(frames[k]), 1e-5f)) << k;
    EXPECT_TRUE(hand.capsules[k].end.isApprox(tip(frames[k + 1]), 1e-5f)) << k;
  }
  EXPECT_FALSE(hand.casts_shadow);
  // The root's path lies on the floor of frame f, under the root.
  const Figure root = view.trails(f, view.options().figure, 1, 1);
  ASSERT_EQ(root.capsules.size(), frames.size() - 1);
  const Eigen::Vector3f up = view.up().cast<float>();
  for (std::size_t k = 0; k + 1 < frames.size(); ++k) {
    const Eigen::Vector3f root_tip = view.pose(frames[k + 1]).tip[0].cast<float>();
    const Eigen::Vector3f& end = root.capsules[k].end;
    EXPECT_NEAR(up.dot(end), view.ground_height(f), 1e-3);
    EXPECT_LT((end - up * up.dot(end) - (root_tip - up * up.dot(root_tip))).norm(), 1e-3f);
  }
}

TEST(ClipViewTrail, OlderSegmentsAreThinnerAndNearerTheBackground) {
  const ClipView view = trail_view({"lhand"});
  const Figure trail = view.trails(200, view.options().figure, 0, 1);
  const Color& left = view.options().figure.left;
  const Color& page = view.options().background;
  const auto distance = [](const Color& a, const Color& b) {
    return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
  };
  for (std::size_t k = 1; k < trail.capsules.size(); ++k) {
    EXPECT_GT(trail.capsules[k].radius, trail.capsules[k - 1].radius);
    EXPECT_LT(distance(trail.capsules[k].color, left), distance(trail.capsules[k - 1].color, left));
  }
  // The newest in the colour of the hand's side (left), the oldest close to the page.
  EXPECT_LT(distance(trail.capsules.back().color, left), 0.05f);
  EXPECT_LT(distance(trail.capsules.front().color, page), 0.3f * distance(left, page));
  EXPECT_LT(trail.capsules.back().radius, view.bone_radius());
}

TEST(ClipViewTrail, TheSceneHasTheTrailsAfterTheFigure) {
  EXPECT_EQ(trail_view({}).scene(100).figures.size(), 1u);
  const Scene scene = trail_view({"lhand", "rhand", "root"}).scene(100);
  ASSERT_EQ(scene.figures.size(), 2u);
  EXPECT_TRUE(scene.figures[0].casts_shadow);
  EXPECT_EQ(scene.figures[1].capsules.size(), 3u * 15u);  // 0.5 s from 40 to 100, every 4th
  // The first frame has no past: nothing drawn yet.
  EXPECT_TRUE(trail_view({"lhand"}).scene(0).figures[1].capsules.empty());
}

TEST(ClipViewTrail, AJointNotInTheSkeletonIsRefusedNamingIt) {
  try {
    trail_view({"lhand", "lhandd"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "trail");
    EXPECT_NE(std::string(e.what()).find("no joint named 'lhandd'; the nearest names: lhand, "),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(trail_view({"root"}, 0.0), InputError);
}

// In a scene each motion's trail follows its own joint, in its own colours.
TEST(SceneViewTrail, EachMotionsTrailInItsColours) {
  test::Walker a, b;
  b.phase_s = 0.25;
  const Clip first = parse_bvh(test::walker_bvh(a), "a.bvh");
  const Clip second = parse_bvh(test::walker_bvh(b), "b.bvh");
  const SceneMember members[] = {{&first.skeleton, &first.motion, "a", {}},
                                 {&second.skeleton, &second.motion, "b", {}}};
  ClipOptions clip;
  clip.trail = {"LeftForeArm"};
  const auto view = SceneView::analyse(members, clip, {});
  const Scene scene = view->scene(40, 0);
  ASSERT_EQ(scene.figures.size(), 4u);  // a figure and its trail each
  const Figure& trail_a = scene.figures[1];
  const Figure& trail_b = scene.figures[3];
  ASSERT_EQ(trail_a.capsules.size(), 30u);  // 1 s at 30 frames/s, every frame
  const auto near = [](const Color& a, const Color& b) {
    return std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b) < 0.05f;
  };
  EXPECT_TRUE(near(trail_a.capsules.back().color, clip.figure.left));
  EXPECT_TRUE(near(trail_b.capsules.back().color, scene_style(clip.figure, 1).left));
  const int bone = first.skeleton.find_bone("LeftForeArm");
  Pose pose;
  forward_kinematics(second.skeleton, second.motion.frame(40), pose);
  EXPECT_TRUE(
      trail_b.capsules.back().end.isApprox(pose.tip[std::size_t(bone)].cast<float>(), 1e-5f));
  forward_kinematics(first.skeleton, first.motion.frame(40), pose);
  EXPECT_TRUE(
      trail_a.capsules.back().end.isApprox(pose.tip[std::size_t(bone)].cast<float>(), 1e-5f));
  EXPECT_FALSE(trail_a.capsules.back().end.isApprox(trail_b.capsules.back().end, 1e-3f));
  try {
    clip.trail = {"lhand"};
    SceneView::analyse(members, clip, {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "trail");
    EXPECT_NE(std::string(e.what()).find("a: no joint named 'lhand'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace kinema::render
