// kinema/image/image.h: comparison with idiff's semantics, atomic writing, frame patterns.
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/oiio/image_oiio.h"
#include "support/image_support.h"
#include "support/test_support.h"

namespace kinema {
namespace {
namespace fs = std::filesystem;

using test::flat;
using test::set;

TEST(Compare, IdenticalImagesPassWithNoError) {
  const auto a = flat(10, 10, 0.5f), b = flat(10, 10, 0.5f);
  const CompareResult r = compare_images(a, b, {});
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.max_error, 0.0);
  EXPECT_EQ(r.pixels_over, 0);
  EXPECT_EQ(r.pixel_count, 100);
}

TEST(Compare, FailPercentAndHardFailMeanWhatIdiffMeans) {
  auto a = flat(10, 10, 0.5f), b = flat(10, 10, 0.5f);
  set(b, 3, 4, 1.0f);  // one pixel of 100 off by 0.5
  CompareThresholds t;
  t.fail = 0.02;
  const CompareResult strict = compare_images(a, b, t);
  EXPECT_FALSE(strict.passed);
  EXPECT_EQ(strict.pixels_over, 1);
  EXPECT_NEAR(strict.max_error, 0.5, 1e-2);
  EXPECT_EQ(strict.max_x, 3);
  EXPECT_EQ(strict.max_y, 4);
  t.fail_percent = 1.0;  // 1 pixel is not *more* than 1% of 100
  EXPECT_TRUE(compare_images(a, b, t).passed);
  t.fail_percent = 0.5;
  EXPECT_FALSE(compare_images(a, b, t).passed);
  t.fail_percent = 1.0;
  t.hard_fail = 0.4;  // but one value is off by more than 0.4
  EXPECT_FALSE(compare_images(a, b, t).passed);
  t.hard_fail = 0.6;
  EXPECT_TRUE(compare_images(a, b, t).passed);
  t.fail = 0.6;  // a difference below the threshold does not count
  t.fail_percent = 0.0;
  EXPECT_TRUE(compare_images(a, b, t).passed);
  t.hard_fail = 0.4;  // nor does hardfail when no value fails (as in idiff 2.4)
  EXPECT_TRUE(compare_images(a, b, t).passed);
}

TEST(Compare, DifferentSizesOrChannelsAreInputErrors) {
  EXPECT_THROW(compare_images(flat(10, 10, 0), flat(10, 11, 0), {}), InputError);
  EXPECT_THROW(compare_images(flat(10, 10, 0), flat(10, 10, 0, 1), {}), InputError);
  // RGB against RGBA compares the colour channels, as idiff does (compared_channels).
  EXPECT_TRUE(compare_images(flat(10, 10, 0), flat(10, 10, 0, 4), {}).passed);
}

TEST(Compare, DifferenceImageMarksFailingPixels) {
  auto a = flat(8, 8, 0.5f), b = flat(8, 8, 0.5f);
  set(b, 2, 2, 0.9f);
  set(b, 5, 5, 0.51f);
  const OIIO::ImageBuf diff = difference_image(a, b, 0.02);
  float p[3];
  diff.getpixel(2, 2, p, 3);
  EXPECT_GT(p[0], 0.99f);  // magenta
  EXPECT_LT(p[1], 0.01f);
  EXPECT_GT(p[2], 0.99f);
  diff.getpixel(5, 5, p, 3);  // under the threshold: grey ghost plus a faint difference
  EXPECT_LT(p[0], 0.3f);
  EXPECT_GT(p[0], 0.1f);
}

TEST(WriteImage, AtomicCreatesDirectoryAndLeavesNoTemporaries) {
  const std::string dir = test::make_temp_dir();
  const std::string path = dir + "/a/b/frame.png";
  auto image = flat(6, 4, 0.25f);
  write_image_atomic(path, image);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/a/b"), {}), 1);
  const OIIO::ImageBuf back = read_image(path);
  EXPECT_EQ(back.spec().width, 6);
  EXPECT_EQ(back.spec().height, 4);
  EXPECT_EQ(back.nchannels(), 3);
  EXPECT_TRUE(compare_images(image, back, {}).passed);
  fs::remove_all(dir);
}

TEST(WriteImage, ExrHoldsLinearLight) {
  const std::string dir = test::make_temp_dir();
  write_image_atomic(dir + "/grey.exr", flat(4, 4, 0.5f));  // sRGB 0.5 (128 of 255)
  const OIIO::ImageBuf back = read_image(dir + "/grey.exr");
  float value[3];
  back.getpixel(1, 1, value, 3);
  EXPECT_NEAR(value[0], 0.2158, 2e-3);  // the sRGB decoding of 128/255
  fs::remove_all(dir);
}

TEST(WriteImage, FormatsAreCheckedByExtension) {
  EXPECT_NO_THROW(check_writable_format("x/a.png"));
  EXPECT_NO_THROW(check_writable_format("x/a.tif"));
  EXPECT_NO_THROW(check_writable_format("x/a.jpg"));
  EXPECT_THROW(check_writable_format("x/a.xyz"), InputError);
  EXPECT_THROW(check_writable_format("x/a"), InputError);
}

TEST(WriteImage, UnwritableDirectoryIsAnInputError) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/file", "not a directory");
  EXPECT_THROW(ensure_writable_directory(dir + "/file/sub"), InputError);
  EXPECT_THROW(write_image_atomic(dir + "/file/a.png", flat(2, 2, 0)), InputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), {}), 1);
  fs::remove_all(dir);
}

TEST(ReadImage, MissingFileIsAnInputError) {
  EXPECT_THROW(read_image("/nonexistent/a.png"), InputError);
}

}  // namespace
}  // namespace kinema
