// The still of a whole motion (still.h): which poses, and what is refused.
#include "kinema/render/still.h"

#include <gtest/gtest.h>

#include "kinema/base/error.h"
#include "kinema/mocap/bvh/bvh.h"
#include "support/render_support.h"
#include "support/walker_support.h"

namespace kinema::render {
namespace {

Motion walker_motion(double rate, double seconds) {
  test::Walker w;
  w.frames_per_second = rate;
  w.seconds = seconds;
  return parse_bvh(test::walker_bvh(w), "walker.bvh").motion;
}

TEST(Still, DefaultPosesFollowTheLength) {
  EXPECT_EQ(default_pose_count(0.2), 3);
  EXPECT_EQ(default_pose_count(2.0), 6);
  EXPECT_EQ(default_pose_count(60.0), 8);
  const Motion motion = walker_motion(30, 2.0);  // 61 frames
  EXPECT_EQ(still_frames(motion, {}), (std::vector<int>{0, 12, 24, 36, 48, 60}));
}

TEST(Still, PosesEveryOrFramesInstead) {
  const Motion motion = walker_motion(30, 2.0);
  StillOptions every;
  every.every_seconds = 0.75;
  EXPECT_EQ(still_frames(motion, every), (std::vector<int>{0, 23, 45}));
  StillOptions listed;
  listed.frames = parse_frame_list("5,10:30:10");
  EXPECT_EQ(still_frames(motion, listed), (std::vector<int>{5, 10, 20, 30}));
  StillOptions many;
  many.poses = 100;  // no more poses than frames
  EXPECT_EQ(still_frames(walker_motion(30, 0.1), many), (std::vector<int>{0, 1, 2, 3}));
}

TEST(Still, MoreThanAHundredPosesAreRefused) {
  const Motion motion = walker_motion(30, 2.0);
  StillOptions every;
  every.every_seconds = 0.02;  // 101 poses
  EXPECT_THROW(still_frames(motion, every), InputError);
  every.every_seconds = 0.0201;
  EXPECT_EQ(still_frames(motion, every).size(), 100u);
  StillOptions listed;
  listed.frames = parse_frame_list("0:100");  // 101 poses
  EXPECT_THROW(still_frames(walker_motion(30, 4.0), listed), InputError);
  listed.frames = parse_frame_list("0:99");
  EXPECT_EQ(still_frames(walker_motion(30, 4.0), listed).size(), 100u);
}

TEST(Still, AOneFrameMotionIsRefusedSayingWhatToDo) {
  const Motion motion = walker_motion(30, 0.0);
  ASSERT_EQ(motion.frame_count(), 1);
  try {
    still_frames(motion, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "poses");
    EXPECT_NE(std::string(e.what()).find("kinema render MOTION --frames 0"), std::string::npos);
  }
}

TEST(Still, JobChecksItsOptions) {
  StillJob job;
  job.motions.push_back({
      "a.bvh",
      "",
      nullptr,
      "",
  });
  job.output_path = "still.png";
  job.validate();
  job.still.poses = 4;
  job.still.every_seconds = 0.5;
  EXPECT_THROW(job.validate(), InputError);
  job.still.every_seconds = 0;
  job.still.clip.transparent = true;
  job.output_path = "still.jpg";
  EXPECT_THROW(job.validate(), InputError);
}

// The filmstrip's poses stand at even spacing: the figure's pixel columns come in as many
// runs as there are poses, their centres evenly apart.
TEST(Still, FilmstripPosesAreEvenlySpaced) {
  test::Walker w;
  w.seconds = 2.0;
  const Clip clip = parse_bvh(test::walker_bvh(w), "walker.bvh");
  StillOptions still;
  still.style = StillStyle::filmstrip;
  still.poses = 4;
  still.clip.width = 640;
  still.clip.height = 200;
  still.clip.ground = false;
  const Image image = render_still(test::renderer(), {&clip}, {""}, still);
  std::vector<bool> column(std::size_t(image.width), false);
  const Color& page = still.clip.background;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      if (std::abs(int(p[0]) - int(to_level(page.r))) +
              std::abs(int(p[2]) - int(to_level(page.b))) >
          60)
        column[std::size_t(x)] = true;
    }
  std::vector<double> centres;
  for (int x = 0; x < image.width; ++x) {
    if (!column[std::size_t(x)] || (x > 0 && column[std::size_t(x - 1)])) continue;
    int end = x;
    while (end + 1 < image.width && column[std::size_t(end + 1)]) ++end;
    centres.push_back(0.5 * (x + end));
  }
  ASSERT_EQ(centres.size(), 4u);
  const double step = (centres[3] - centres[0]) / 3;
  EXPECT_GT(step, 60);
  for (int k = 1; k < 3; ++k)
    EXPECT_NEAR(centres[std::size_t(k)] - centres[0], k * step, 0.15 * step);
}

}  // namespace
}  // namespace kinema::render
