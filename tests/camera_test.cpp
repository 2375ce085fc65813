// The camera (kinema/render/camera.h): the fixed camera's one target.
#include <gtest/gtest.h>

#include "kinema/acclaim.h"
#include "kinema/render/clip.h"
#include "test_support.h"

namespace kinema::render {
namespace {

struct Sample {
  Skeleton skeleton = read_asf(test::sample_asf);
  Motion motion = read_amc(test::sample_amc, skeleton);
};

const Sample& sample() {
  static const Sample clip;
  return clip;
}

ClipView view_of(const CameraOptions& camera, int width = 320, int height = 240) {
  ClipOptions options;
  options.width = width;
  options.height = height;
  options.camera = camera;
  return ClipView::analyse(sample().skeleton, sample().motion, options);
}

TEST(Camera, FixedCameraHasOneTargetForEveryFrame) {
  CameraOptions camera;
  camera.mode = CameraMode::fixed;
  const ClipView clip = view_of(camera);
  const Camera first = clip.camera(0);
  for (int f = 1; f < clip.frame_count(); f += 37) {
    EXPECT_EQ(clip.camera(f).target, first.target) << "frame " << f;
    EXPECT_EQ(clip.camera(f).eye, first.eye) << "frame " << f;
  }
}

}  // namespace
}  // namespace kinema::render
