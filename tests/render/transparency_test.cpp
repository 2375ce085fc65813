// Transparent frames composite back to the opaque render: over the --background colour,
// in encoded values for PNG (Pillow's alpha_composite) and TIFF (OpenImageIO's over), in
// linear light for EXR, each within 1/255 per channel (color.h says why).
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "kinema/image/color.h"
#include "kinema/oiio/image_oiio.h"
#include "support/test_support.h"

namespace kinema {
namespace {

using test::make_temp_dir;
using test::run_kinema;

constexpr double one_level = 1.0 / 255.0 + 1e-6;

// The largest per-channel difference between two RGB(A) images over their colour channels.
double max_rgb_difference(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b) {
  EXPECT_EQ(a.spec().width, b.spec().width);
  EXPECT_EQ(a.spec().height, b.spec().height);
  double worst = 0.0;
  for (int y = 0; y < a.spec().height; ++y) {
    for (int x = 0; x < a.spec().width; ++x) {
      for (int c = 0; c < 3; ++c) {
        worst =
            std::max(worst, double(std::abs(a.getchannel(x, y, 0, c) - b.getchannel(x, y, 0, c))));
      }
    }
  }
  return worst;
}

OIIO::ImageBuf filled(const OIIO::ImageSpec& like, const float (&rgba)[4]) {
  OIIO::ImageBuf image(OIIO::ImageSpec(like.width, like.height, 4, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::fill(image, rgba);
  return image;
}

TEST(StraightenAlpha, CompositesBackToTheOpaqueRenderOverItsBackground) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> byte(0, 255);
  for (const Rgb& background :
       {Rgb{0.953, 0.949, 0.933}, Rgb{0, 0, 0}, Rgb{1, 1, 1}, Rgb{0.2, 0.6, 0.35}}) {
    // Any opaque pixel with any coverage: a saturated highlight over the background can
    // make the opaque value unreachable at the drawn alpha, which is then raised.
    std::vector<std::uint8_t> opaque, coverage;
    for (int i = 0; i < 20000; ++i) {
      for (int c = 0; c < 3; ++c) opaque.push_back(std::uint8_t(byte(random)));
      opaque.push_back(255);
      coverage.insert(coverage.end(), {0, 0, 0, std::uint8_t(i < 256 ? i : byte(random))});
    }
    std::vector<std::uint8_t> straight = opaque;
    straighten_alpha(straight, coverage, background);
    for (std::size_t i = 0; i < straight.size(); i += 4) {
      const double a = straight[i + 3] / 255.0;
      EXPECT_GE(straight[i + 3], coverage[i + 3]) << "alpha is only ever raised";
      for (int c = 0; c < 3; ++c) {
        const double composite = a * straight[i + c] / 255.0 + (1.0 - a) * background[c];
        ASSERT_NEAR(composite, opaque[i + c] / 255.0, 0.75 / 255.0)
            << "pixel " << i / 4 << " channel " << c << " alpha " << int(coverage[i + 3]);
      }
    }
  }
}

class TransparentFrames : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = make_temp_dir();
    // A frame with the figure's edges, its shadow and the floor's grid all partly covered.
    const std::string common = "render '" + test::sample_asf + "' '" + test::sample_amc +
                               "' --camera fixed --size 320x240 --frames 60 -q";
    for (const char* output : {"opaque.png", "clear.png", "clear.tif", "clear.exr"}) {
      const bool clear = std::string(output).starts_with("clear");
      const test::RunResult r =
          run_kinema(common + (clear ? " --transparent" : "") + " -o " + output, dir_);
      ASSERT_EQ(r.status, 0) << r.err;
    }
    opaque_ = read_image(dir_ + "/opaque.png");
  }
  std::string dir_;
  OIIO::ImageBuf opaque_;
  // The default background, #f3f2ee, in sRGB-encoded values and in linear light.
  const float background_[4] = {0xf3 / 255.0f, 0xf2 / 255.0f, 0xee / 255.0f, 1.0f};
};

TEST_F(TransparentFrames, PngOverTheBackgroundWithPillowIsTheOpaqueRender) {
  // Pillow composites straight 8-bit values, as browsers and most editors do.
  test::write_text(dir_ + "/over.py",
                   "import sys\n"
                   "from PIL import Image\n"
                   "top = Image.open(sys.argv[1]).convert('RGBA')\n"
                   "under = Image.new('RGBA', top.size, (0xf3, 0xf2, 0xee, 255))\n"
                   "Image.alpha_composite(under, top).convert('RGB').save(sys.argv[2])\n");
  const std::string command = "/usr/bin/python3 '" + dir_ + "/over.py' '" + dir_ + "/clear.png' '" +
                              dir_ + "/over.png' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << "Pillow failed (scripts/bootstrap.sh installs it)";
  EXPECT_LE(max_rgb_difference(read_image(dir_ + "/over.png"), opaque_), one_level);
}

TEST_F(TransparentFrames, TiffIsTaggedStraightAndCompositesToTheOpaqueRender) {
  const OIIO::ImageBuf clear = read_image(dir_ + "/clear.tif");
  ASSERT_EQ(clear.nchannels(), 4);
  EXPECT_EQ(clear.spec().get_int_attribute("tiff:UnassociatedAlpha"), 1);
  // OpenImageIO premultiplies an unassociated TIFF as it reads it; `over` then composites.
  const OIIO::ImageBuf over = OIIO::ImageBufAlgo::over(clear, filled(clear.spec(), background_));
  EXPECT_LE(max_rgb_difference(over, opaque_), one_level);
}

TEST_F(TransparentFrames, ExrIsPremultipliedLinearAndCompositesToTheOpaqueRender) {
  const OIIO::ImageBuf clear = read_image(dir_ + "/clear.exr");
  ASSERT_EQ(clear.nchannels(), 4);
  float stats_max = 0;
  for (int y = 0; y < clear.spec().height; ++y) {
    for (int x = 0; x < clear.spec().width; ++x) {
      const float alpha = clear.getchannel(x, y, 0, 3);
      for (int c = 0; c < 3; ++c)
        stats_max = std::max(stats_max, clear.getchannel(x, y, 0, c) - alpha);
    }
  }
  EXPECT_LE(stats_max, 1e-3f) << "premultiplied colour exceeds its alpha";
  float linear[4];
  for (int c = 0; c < 3; ++c) linear[c] = float(srgb_to_linear(background_[c]));
  linear[3] = 1.0f;
  const OIIO::ImageBuf over = OIIO::ImageBufAlgo::over(clear, filled(clear.spec(), linear));
  const OIIO::ImageBuf encoded = OIIO::ImageBufAlgo::colorconvert(over, "linear", "sRGB");
  EXPECT_LE(max_rgb_difference(encoded, opaque_), one_level + 0.5 / 255.0)  // half floats
      << "largest difference from the opaque render";
}

}  // namespace
}  // namespace kinema
