// RenderJob: what it takes from its caller instead of reading it again.
#include "kinema/render/render_job.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "kinema/base/error.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/render/strip_job.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {

const char* const pose_bvh =
    "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation "
    "Xrotation Yrotation\n JOINT LeftUpLeg\n {\n  OFFSET 1 -1 0\n  CHANNELS 3 Zrotation Xrotation "
    "Yrotation\n  End Site\n  {\n   OFFSET 0 -8 0\n  }\n }\n}\nMOTION\nFrames: 1\n"
    "Frame Time: 0.1\n0 9 0 0 0 0 0 0 0\n";

// kinema batch reads a still's clip to check its frames, and hands it to the run.
// The camera's ranges have one owner, the library: the CLI's validators and the Python
// keywords use its bounds, and every job refuses what is outside them by the option's name.
TEST(RenderJob, TheCamerasAnglesAreCheckedByTheLibrary) {
  const auto subject_of = [](auto change) {
    RenderJob job;
    change(job.clip.camera);
    try {
      job.validate();
    } catch (const InputError& e) {
      return e.subject() + ": " + e.what();
    }
    return std::string();
  };
  EXPECT_EQ(subject_of([](CameraOptions& c) { c.elevation_deg = 91; }),
            "elevation: expected a number from -90 to 90, not 91");
  EXPECT_EQ(subject_of([](CameraOptions& c) { c.fov_deg = 0.5; }),
            "fov: expected a number from 1 to 150, not 0.5");
  EXPECT_EQ(subject_of([](CameraOptions& c) { c.azimuth_deg = INFINITY; }),
            "azimuth: expected a finite number, not inf");
  EXPECT_EQ(subject_of([](CameraOptions& c) { c.distance = 0; }),
            "distance: expected a number more than 0, not 0");
  EXPECT_EQ(subject_of([](CameraOptions& c) { c.elevation_deg = -90; }), "");
  StripJob strip;
  strip.warp.kind = WarpRequest::Kind::speed;
  strip.warp.speed = 2;
  strip.output_path = "strip.png";
  strip.strip.clip.camera.elevation_deg = -91;
  EXPECT_THROW(strip.validate(), InputError);
}

TEST(RenderJob, AClipGivenIsNotReadAgain) {
  const std::string dir = test::make_temp_dir();
  RenderJob job;
  job.skeleton_path = dir + "/gone.bvh";  // never written
  job.output_pattern = dir + "/still.png";
  job.clip.width = 24;
  job.clip.height = 16;
  JobRun run;
  run.gl = test::gl_backend();
  std::unique_ptr<Renderer> renderer;
  EXPECT_THROW(job.run(renderer, run), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/still.png"));
  job.source = std::make_shared<const Clip>(parse_bvh(pose_bvh, "pose.bvh"));
  const JobSummary summary = job.run(renderer, run);
  EXPECT_EQ(summary.frames_written, 1);
  EXPECT_TRUE(std::filesystem::exists(dir + "/still.png"));
  std::filesystem::remove_all(dir);
}

// Issue 7's budget for the default PNG level: at most 110 KB a frame on average over the
// CMU walk at 640x480 with the default look (every 40th frame here, to keep it quick).
TEST(RenderJob, TheWalkAt640x480MeetsTheFrameBudget) {
  KINEMA_REQUIRE_SHARED();
  const std::string dir = test::make_temp_dir();
  RenderJob job;
  job.skeleton_path = test::shared_path("mocap/cmu/07-walk.asf");
  job.motion_path = test::shared_path("mocap/cmu/07_05-walk.amc");
  job.output_pattern = dir + "/f_%05d.png";
  job.frames.list = parse_frame_list("1:517:40");
  JobRun run;
  run.gl = test::gl_backend();
  std::unique_ptr<Renderer> renderer;
  const JobSummary summary = job.run(renderer, run);
  ASSERT_EQ(summary.frames_written, 13);
  EXPECT_LE(summary.bytes_written / summary.frames_written, 110'000);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinema::render
