// Several motions in one picture (scene_view.h, scene_job.h): time, holding, layouts.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "kinema/base/error.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/mocap/timewarp.h"
#include "kinema/render/scene_job.h"
#include "kinema/render/scene_view.h"
#include "support/render_support.h"
#include "support/test_support.h"
#include "support/walker_support.h"

namespace kinema::render {
namespace {

Clip walker_clip(const test::Walker& walker) {
  return parse_bvh(test::walker_bvh(walker), "walker.bvh");
}

test::Walker walker_at(double rate, double seconds = 2.0) {
  test::Walker w;
  w.frames_per_second = rate;
  w.seconds = seconds;
  return w;
}

// A clip resampled to `rate`, as SceneJob does.
Clip at_rate(Clip clip, double rate) {
  if (clip.motion.frames_per_second != rate)
    clip.motion = warp_motion(clip.skeleton, clip.motion, fps_warp(clip.motion, rate));
  return clip;
}

ClipOptions small(int width = 320, int height = 240) {
  ClipOptions o;
  o.width = width;
  o.height = height;
  o.ground = false;  // the background alone around the figures: masks compare shapes
  return o;
}

// Which pixels of a panel show a figure.
std::vector<bool> figure_mask(const Image& image, const PanelBox& box, const Color& background) {
  return test::figure_mask(image, box.x, box.y, box.width, box.height, background);
}

// The same walk captured at 120 and at 30 frames/s, side by side: every scene frame shows
// one instant in both panels, whether or not it falls on a frame of the 30 frames/s file
// (frame 42 of 120 lies between two of them), and not the same frame number (frame 40 of the
// 30 frames/s file is 1.33 s, not 0.33 s).
TEST(SceneView, MotionsAt120And30FramesPerSecondShowTheSameInstant) {
  const Clip fast = walker_clip(walker_at(120)), slow = at_rate(walker_clip(walker_at(30)), 120);
  const SceneMember members[] = {{&fast.skeleton, &fast.motion, "120", {}},
                                 {&slow.skeleton, &slow.motion, "30", {}}};
  SceneOptions options;
  options.layout = SceneLayout::side;
  const ClipOptions clip = small(480, 240);
  const auto view = SceneView::analyse(members, clip, options);
  ASSERT_EQ(view->frame_count(), 241);
  const auto masks = [&](int frame) {
    const Image image = view->render_image(test::renderer(), frame);
    return std::pair{figure_mask(image, view->panel(0), clip.background),
                     figure_mask(image, view->panel(1), clip.background)};
  };
  const auto start = masks(0);
  for (int frame : {40, 42, 200}) {
    const auto [left, right] = masks(frame);
    EXPECT_LT(test::mask_mismatch(left, right), 0.03) << "frame " << frame;
    EXPECT_GT(test::mask_mismatch(left, start.first), 0.3) << "the figure moved by frame " << frame;
  }
}

TEST(SceneView, AMotionThatEndsHoldsItsLastPoseDimmed) {
  const Clip gt = walker_clip(walker_at(30, 2.0)), short_one = walker_clip(walker_at(30, 1.0));
  const SceneMember members[] = {{&gt.skeleton, &gt.motion, "gt", {}},
                                 {&short_one.skeleton, &short_one.motion, "short", {}}};
  const auto view = SceneView::analyse(members, small(), {});
  EXPECT_EQ(view->frame_count(), 61);
  EXPECT_TRUE(view->playing(1, 30));
  EXPECT_FALSE(view->playing(1, 31));
  EXPECT_EQ(view->member_frame(1, 60), 30);
  EXPECT_EQ(view->caption(1, 30), "short");
  EXPECT_EQ(view->caption(1, 45), "short  ended at 1.00 s");
  const Scene playing = view->scene(20, 0), ended = view->scene(45, 0);
  ASSERT_EQ(ended.figures.size(), 2u);
  EXPECT_EQ(playing.figures[1].opacity, 1.0f);
  EXPECT_EQ(ended.figures[0].opacity, 1.0f);
  EXPECT_LT(ended.figures[1].opacity, 0.5f);
  // Held: the same capsules at every frame past the end.
  EXPECT_EQ(view->scene(50, 0).figures[1].capsules[3].end, ended.figures[1].capsules[3].end);
}

TEST(SceneView, AlignEndStartsTheShorterMotionLate) {
  const Clip gt = walker_clip(walker_at(30, 2.0)), short_one = walker_clip(walker_at(30, 1.0));
  const SceneMember members[] = {{&gt.skeleton, &gt.motion, "gt", {}},
                                 {&short_one.skeleton, &short_one.motion, "short", {}}};
  SceneOptions options;
  options.align_end = true;
  const auto view = SceneView::analyse(members, small(), options);
  EXPECT_FALSE(view->playing(1, 29));
  EXPECT_TRUE(view->playing(1, 30));
  EXPECT_EQ(view->member_frame(1, 60), 30);
  EXPECT_EQ(view->caption(1, 0), "short  starts at 1.00 s");
}

TEST(SceneView, TheFirstMotionKeepsItsColoursAndTheOthersDiffer) {
  const FigureStyle base;
  EXPECT_EQ(scene_style(base, 0).left, base.left);
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b) {
      EXPECT_NE(scene_style(base, a).left, scene_style(base, b).left) << a << " " << b;
      EXPECT_NE(scene_style(base, a).right, scene_style(base, b).right) << a << " " << b;
    }
}

TEST(SceneView, OffsetPlacesEachNextFigureToTheRightOnScreen) {
  const Clip a = walker_clip(walker_at(30, 0.5)), b = walker_clip(walker_at(30, 0.5));
  const SceneMember members[] = {{&a.skeleton, &a.motion, "a", {}},
                                 {&b.skeleton, &b.motion, "b", {}}};
  SceneOptions options;
  options.offset = 80.0;
  const auto view = SceneView::analyse(members, small(), options);
  const Scene scene = view->scene(0, 0);
  const Eigen::Vector3f forward =
      (scene.camera.target - scene.camera.eye).normalized().cast<float>();
  const Eigen::Vector3f right = forward.cross(scene.camera.screen_up->cast<float>()).normalized();
  // The first capsule of each figure (the same bone): 80 units apart along the right axis.
  const float shift =
      (scene.figures[1].capsules[0].start - scene.figures[0].capsules[0].start).dot(right);
  EXPECT_NEAR(shift, 80.0f, 0.5f);
}

TEST(SceneView, TooManyPanelsForTheSizeAreRefused) {
  const Clip a = walker_clip(walker_at(30, 0.5));
  const std::vector<SceneMember> members(6, {&a.skeleton, &a.motion, "a", {}});
  SceneOptions options;
  options.layout = SceneLayout::side;
  try {
    SceneView::analyse(members, small(), options);
    FAIL() << "six panels in a row of 320 pixels";
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "size");
    EXPECT_NE(std::string(e.what()).find("6 panels in 6 columns leave each 51x240"),
              std::string::npos)
        << e.what();
  }
  options.columns = 3;  // two rows of three: 105x119 each
  EXPECT_EQ(SceneView::analyse(members, small(), options)->panel(4).y, 121);
}

TEST(SceneJob, ValidateRefusesAWarpAndAnOffsetBesidePanels) {
  SceneJob job;
  job.motions.push_back({"a.bvh", "", nullptr, ""});
  job.motions.push_back({"s.asf", "dir/b.amc", nullptr, ""});
  EXPECT_EQ(job.names(), (std::vector<std::string>{"a", "b"}));
  job.validate();
  job.output.warp.kind = WarpRequest::Kind::speed;
  job.output.warp.speed = 2.0;
  EXPECT_THROW(job.validate(), InputError);
  job.output.warp = {};
  job.scene.layout = SceneLayout::side;
  job.scene.offset = 1.0;
  EXPECT_THROW(job.validate(), InputError);
}

// A run writes the frames of the scene at the first motion's rate, numbered from 0.
TEST(SceneJob, WritesTheScenesFramesAtTheFirstMotionsRate) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/gt.bvh", test::walker_bvh(walker_at(60, 0.5)));
  test::write_text(dir + "/pred.bvh", test::walker_bvh(walker_at(30, 0.5)));
  SceneJob job;
  job.motions = {{dir + "/gt.bvh", "", nullptr, ""}, {dir + "/pred.bvh", "", nullptr, ""}};
  job.output.output_pattern = dir + "/out/f_%03d.png";
  job.output.clip = small(160, 120);
  job.output.frames.list = parse_frame_list("0,30");
  std::unique_ptr<Renderer> renderer;
  const JobSummary summary = job.run(renderer, {});
  EXPECT_EQ(summary.frames_written, 2);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/f_030.png"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinema::render
