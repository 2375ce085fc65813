// Comparison strips: which instants and frames the columns show, the layout, and the
// command line. The pictures themselves are in the golden suite.
#include "kinema/render/strip.h"

#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "kinema/acclaim.h"
#include "kinema/error.h"
#include "kinema/image.h"
#include "render_support.h"
#include "test_support.h"

namespace kinema::render {
namespace {

using test::sample_amc;
using test::sample_asf;

Motion frames(int count, double fps) {
  Motion m;
  m.channel_count = 1;
  m.channels.assign(std::size_t(count), 0.0);
  m.frames_per_second = fps;
  return m;
}

TEST(Strip, InstantsSpanTheLongerMotion) {
  const auto t = strip_instants(frames(121, 120), frames(241, 120), 5);  // 1 s and 2 s
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_DOUBLE_EQ(t[2], 1.0);
  EXPECT_DOUBLE_EQ(t.back(), 2.0);
  EXPECT_EQ(strip_instants(frames(10, 120), frames(10, 120), 1), std::vector<double>{0.0});
}

TEST(Strip, FrameAtAnInstantIsTheNearestClamped) {
  const Motion m = frames(121, 120);
  EXPECT_EQ(frame_index_at(m, 0.0), 0);
  EXPECT_EQ(frame_index_at(m, 0.5), 60);
  EXPECT_EQ(frame_index_at(m, 0.504), 60);
  EXPECT_EQ(frame_index_at(m, 0.505), 61);
  EXPECT_EQ(frame_index_at(m, 5.0), 120);              // past the end: the last frame
  EXPECT_EQ(frame_index_at(frames(31, 30), 0.5), 15);  // at its own rate
}

class StripRender : public testing::Test {
 protected:
  static render::Renderer& renderer() {
    static render::Renderer instance(test::gl_backend());
    return instance;
  }
  Skeleton skeleton = read_asf(sample_asf);
  Motion motion = read_amc(sample_amc, skeleton);
};

TEST_F(StripRender, LayoutOfRowsOverlayAndNoCurve) {
  StripOptions options;
  options.columns = 3;
  options.cell_width = 120;
  options.cell_height = 90;
  const WarpCurve curve = speed_warp(motion, 1.5);
  const Motion warped = warp_motion(skeleton, motion, curve);
  const OIIO::ImageBuf rows = render_strip(renderer(), skeleton, motion, warped, &curve, options);
  options.overlay = true;
  const OIIO::ImageBuf overlay =
      render_strip(renderer(), skeleton, motion, warped, &curve, options);
  options.overlay = false;
  const OIIO::ImageBuf plain = render_strip(renderer(), skeleton, motion, warped, nullptr, options);
  // Same width; the overlay has one row fewer, the strip without a curve no plot.
  EXPECT_EQ(rows.spec().width, overlay.spec().width);
  EXPECT_GT(rows.spec().width, 3 * 120);
  EXPECT_EQ(rows.spec().height - overlay.spec().height, 90 + 4);
  EXPECT_LT(plain.spec().height, rows.spec().height);
  EXPECT_EQ(rows.spec().nchannels, 3);
}

TEST_F(StripRender, OneColumnStillFitsThePlotAndTitle) {
  StripOptions options;
  options.columns = 1;
  options.cell_width = 100;
  options.cell_height = 80;
  options.title = "a title far wider than one narrow column of the strip";
  const WarpCurve curve = speed_warp(motion, 2);
  const OIIO::ImageBuf strip = render_strip(renderer(), skeleton, motion,
                                            warp_motion(skeleton, motion, curve), &curve, options);
  const int title_width = OIIO::ImageBufAlgo::text_size(options.title, 12, label_font_path).width();
  EXPECT_GT(strip.spec().width, std::max(100 + 12 * 9, title_width));
  EXPECT_GE(strip.spec().width, 12 * 48);
}

TEST_F(StripRender, TooLargeIsAnInputError) {
  StripOptions options;
  options.columns = 64;
  options.cell_width = 1000;
  const WarpCurve curve = speed_warp(motion, 2);
  EXPECT_THROW(render_strip(renderer(), skeleton, motion, motion, &curve, options), InputError);
}

TEST(StripCli, WritesOnePngOfTheExpectedSize) {
  const std::string dir = test::make_temp_dir();
  const auto r =
      test::run_kinema("strip '" + sample_asf + "' '" + sample_amc +
                       "' --map 100:150 --columns 4 --cell 160x120 -o '" + dir + "/sub/strip.png'");
  ASSERT_EQ(r.status, 0) << r.err;
  const OIIO::ImageBuf strip = read_image(dir + "/sub/strip.png");
  EXPECT_GT(strip.spec().width, 4 * 160);
  EXPECT_GT(strip.spec().height, 2 * 120);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir + "/sub"), {}), 1);
  std::filesystem::remove_all(dir);
}

TEST(StripCli, AfterAnotherMotion) {
  const std::string dir = test::make_temp_dir();
  ASSERT_EQ(test::run_kinema("warp '" + sample_asf + "' '" + sample_amc + "' --speed 0.8 -o '" +
                             dir + "/slow.amc'")
                .status,
            0);
  const auto r =
      test::run_kinema("strip '" + sample_asf + "' '" + sample_amc + "' --after '" + dir +
                       "/slow.amc' --columns 3 --cell 160x120 -o '" + dir + "/s.png'");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/s.png"));
  std::filesystem::remove_all(dir);
}

// The --after motion plays at its own rate: what its file records (the comment kinema's
// warp wrote), or --fps-after. Before, it took the first motion's rate (120).
TEST(StripCli, AfterMotionAtItsOwnRate) {
  const std::string dir = test::make_temp_dir();
  ASSERT_EQ(test::run_kinema("warp '" + sample_asf + "' '" + sample_amc + "' --fps 30 -o '" + dir +
                             "/w30.amc'")
                .status,
            0);
  const auto strip = [&](const std::string& name, const std::string& rate) {
    const auto r = test::run_kinema("strip '" + sample_asf + "' '" + sample_amc + "' --after '" +
                                    dir + "/w30.amc' " + rate + " --columns 3 --cell 80x60 -o '" +
                                    dir + "/" + name + "'");
    EXPECT_EQ(r.status, 0) << r.err;
    return test::read_text(dir + "/" + name);
  };
  const std::string own = strip("own.png", "");
  EXPECT_FALSE(own.empty());
  EXPECT_EQ(own, strip("at30.png", "--fps-after 30"));
  EXPECT_NE(own, strip("at120.png", "--fps-after 120"));  // 99 frames at 120: ends early
  const auto alone = test::run_kinema("strip '" + sample_asf + "' '" + sample_amc +
                                      "' --speed 2 --fps-after 30 -o '" + dir + "/x.png'");
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.err.find("--fps-after"), std::string::npos) << alone.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.png"));
  std::filesystem::remove_all(dir);
}

TEST(StripCli, BadUsageExitsTwoAndWritesNothing) {
  const std::string dir = test::make_temp_dir();
  const std::string out = " -o '" + dir + "/s.png'";
  const std::string base = "strip '" + sample_asf + "' '" + sample_amc + "' ";
  for (const std::string& args :
       std::vector<std::string>{base + out,                              // no warp
                                base + "--map 100:150 --speed 2" + out,  // two warps
                                base + "--map 150:100,120:130" + out,    // pins not increasing
                                base + "--speed 0" + out,                // speed 0
                                base + "--speed 2 --columns 0" + out,    // no columns
                                base + "--speed 2 --cell 0x10" + out,    // empty cell
                                base + "--speed 2 --after /nonexistent.amc" + out,  // two sources
                                base + "--speed 2 -o '" + dir + "/s.xyz'",  // unknown format
                                "strip '" + sample_asf + "' /nonexistent.amc --speed 2" + out}) {
    const auto r = test::run_kinema(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinema::render
