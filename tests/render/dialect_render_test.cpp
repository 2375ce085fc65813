// Files from other tools through the renderer (issue 10): a zero-length dummy bone draws
// nothing, and the mocapPlayer, HDM05 and MotionData dialects (tests/data/dialects) render
// the sample's figure, whole and in frame.
#include <gtest/gtest.h>

#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/io/read_clip.h"
#include "kinema/mocap/kinematics.h"
#include "kinema/render/clip_view.h"
#include "kinema/render/figure.h"
#include "kinema/render/renderer.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {

const std::string dialects = std::string(KINEMA_SOURCE_DIR) + "/tests/data/dialects/";

TEST(DummyBoneFigure, DrawsNoCapsuleAndNoJointOfItsOwn) {
  const Clip clip = read_clip(dialects + "motiondata.asf", dialects + "motiondata.amc");
  const Skeleton& s = clip.skeleton;
  const int hips = s.find_bone("hips");  // direction 0 0 0 between the root and the legs
  ASSERT_GT(hips, 0);
  const std::vector<bool> joints = joint_at_tip(s);
  EXPECT_FALSE(joints[std::size_t(hips)]);  // the root's joint is drawn there
  EXPECT_TRUE(joints[0]);
  const Poses poses = forward_kinematics(s, clip.motion);
  const auto starts = poses.starts(0), tips = poses.tips(0);
  EXPECT_TRUE(tips[std::size_t(hips)].isApprox(tips[0]));
  const Figure figure =
      make_figure(starts, tips, body_sides(s), joints, offset_parents(s), FigureStyle{}, 0.1);
  // One sphere at the root (its joint), not a second for the dummy; no capsule of its own.
  int spheres_at_root = 0;
  for (const Capsule& c : figure.capsules)
    spheres_at_root += (c.start - tips[0].cast<float>()).norm() < 1e-5f && c.start == c.end;
  EXPECT_EQ(spheres_at_root, 1);
}

TEST(DialectRender, EveryDialectShowsTheWholeFigure) {
  ClipOptions options;
  options.width = 320;
  options.height = 240;
  Renderer renderer(test::gl_backend());
  for (const auto& [asf, amc] :
       {std::pair{test::sample_asf, dialects + "mocapplayer.amc"},
        std::pair{dialects + "hdm05.asf", dialects + "hdm05.amc"},
        std::pair{dialects + "motiondata.asf", dialects + "motiondata.amc"}}) {
    const Clip clip = read_clip(asf, amc);
    const ClipView view = ClipView::analyse(clip.skeleton, clip.motion, options);
    const test::Box box = test::figure_box(renderer.render(view.scene(20)));
    EXPECT_GT(box.count, 1500) << amc;                      // both sides drawn
    EXPECT_GT(box.y1 - box.y0, options.height / 2) << amc;  // a standing figure
    EXPECT_GT(box.x0, 2) << amc;
    EXPECT_LT(box.y1, options.height - 3) << amc;
  }
}

}  // namespace
}  // namespace kinema::render
