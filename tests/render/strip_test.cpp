// Comparison strips: which instants and frames the columns show, the layout, and the
// command line. The pictures themselves are in the golden suite.
#include "kinema/render/strip.h"

#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "kinema/base/error.h"
#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/mocap/bvh/bvh.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/strip_job.h"
#include "support/prlimit_support.h"
#include "support/render_support.h"
#include "support/test_support.h"
#include "support/walker_support.h"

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
  const OIIO::ImageBuf rows =
      to_image_buf(render_strip(renderer(), skeleton, motion, warped, &curve, options));
  options.overlay = true;
  const OIIO::ImageBuf overlay =
      to_image_buf(render_strip(renderer(), skeleton, motion, warped, &curve, options));
  options.overlay = false;
  const OIIO::ImageBuf plain =
      to_image_buf(render_strip(renderer(), skeleton, motion, warped, nullptr, options));
  // Same width; the overlay has one row fewer, the strip without a curve no plot.
  EXPECT_EQ(rows.spec().width, overlay.spec().width);
  EXPECT_GT(rows.spec().width, 3 * 120);
  EXPECT_EQ(rows.spec().height - overlay.spec().height, 90 + 4);
  EXPECT_LT(plain.spec().height, rows.spec().height);
  EXPECT_EQ(rows.spec().nchannels, 3);
}

// The pixels of `image` in `roi` with a saturated colour (the figure's orange and blue, the
// curve's red): max - min channel over 0.25.
OIIO::ROI saturated_box(const OIIO::ImageBuf& image, OIIO::ROI roi) {
  OIIO::ROI box;
  box.xbegin = box.ybegin = 1 << 30;
  box.xend = box.yend = -1;
  float p[3];
  for (int y = roi.ybegin; y < roi.yend; ++y)
    for (int x = roi.xbegin; x < roi.xend; ++x) {
      image.getpixel(x, y, p, 3);
      if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 0.25f) {
        box.xbegin = std::min(box.xbegin, x), box.xend = std::max(box.xend, x + 1);
        box.ybegin = std::min(box.ybegin, y), box.yend = std::max(box.yend, y + 1);
      }
    }
  if (box.xend < 0) return {};
  box.zbegin = 0, box.zend = 1, box.chbegin = 0, box.chend = 3;
  return box;
}

// Whether every pixel of `roi` has the colour of pixel (x, y).
bool uniform(const OIIO::ImageBuf& image, OIIO::ROI roi) {
  const auto stats = OIIO::ImageBufAlgo::computePixelStats(image, roi);
  for (int c = 0; c < 3; ++c)
    if (stats.max[std::size_t(c)] != stats.min[std::size_t(c)]) return false;
  return true;
}

constexpr int font_at_small_cells = 12, margin_at_small_cells = 12 * 9;

TEST_F(StripRender, OneColumnKeepsThePlotAsWideAsTheCellAndTheTitleInside) {
  StripOptions options;
  options.columns = 1;
  options.cell_width = 320;
  options.cell_height = 240;
  options.title = "a title far wider than one narrow column of the strip, and then some more";
  const WarpCurve curve = speed_warp(motion, 2);
  const OIIO::ImageBuf strip = to_image_buf(render_strip(
      renderer(), skeleton, motion, warp_motion(skeleton, motion, curve), &curve, options));
  // Before: the plot was at least 48 text heights wide, and the title widened the strip.
  const int font = 240 / 15;
  EXPECT_EQ(strip.spec().width, font * 9 + 320 + 4);
  // The title ends before the right edge: the last columns of its line are untouched.
  const int w = strip.spec().width;
  EXPECT_TRUE(uniform(strip, OIIO::ROI(w - 4, w, 0, font * 2)));
}

TEST_F(StripRender, SmallCellsKeepLabelsInsideAndThePlotAsWideAsTheCells) {
  StripOptions options;
  options.cell_width = 80;
  options.cell_height = 60;
  const WarpCurve curve = speed_warp(motion, 1.5);
  const OIIO::ImageBuf strip = to_image_buf(render_strip(
      renderer(), skeleton, motion, warp_motion(skeleton, motion, curve), &curve, options));
  // 6 cells of 80 and 5 gaps; before, the plot made it 576 + 112 wide.
  EXPECT_EQ(strip.spec().width, margin_at_small_cells + 6 * 80 + 5 * 4 + 4);
  // Each cell's label ends inside its cell: no dark text in the last 3 columns of its label
  // band (before, "0.00 s  frame 1" at 11 px ran on past the cell's edge and was cut).
  for (int c = 0; c < 6; ++c) {
    const int right = margin_at_small_cells + c * 84 + 80;
    const auto stats =
        OIIO::ImageBufAlgo::computePixelStats(strip, OIIO::ROI(right - 3, right, 60 - 16, 60));
    EXPECT_GT(*std::min_element(stats.min.begin(), stats.min.end()), 0.3f) << "column " << c;
  }
}

// One 80 px cell: the legend beneath the plot in one column, the plotting area between
// narrower margins. Before, two columns of 40 px ran into each other and the margins left
// the area no width at all.
TEST_F(StripRender, OneSmallColumnStacksTheLegendAndKeepsAPlottingArea) {
  StripOptions options;
  options.columns = 1;
  options.cell_width = 80;
  options.cell_height = 60;
  const WarpCurve curve = speed_warp(motion, 1.5);
  const OIIO::ImageBuf strip = to_image_buf(render_strip(
      renderer(), skeleton, motion, warp_motion(skeleton, motion, curve), &curve, options));
  const int plot_top = 2 * (60 + 4), height = strip.spec().height;
  // The legend's swatches of the curve's red (its first and last entry) in the left column,
  // one above the other: two runs of red rows at x = margin + font.
  const int x = margin_at_small_cells + font_at_small_cells;
  int runs = 0;
  bool in_run = false;
  for (int y = plot_top; y < height; ++y) {
    float p[3];
    strip.getpixel(x, y, p, 3);
    const bool red = std::abs(p[0] - 0.80f) < 0.02f && std::abs(p[1] - 0.16f) < 0.02f &&
                     std::abs(p[2] - 0.30f) < 0.02f;
    runs += red && !in_run;
    in_run = red;
  }
  EXPECT_EQ(runs, 2);
  // The curve itself: red (saturated) pixels within the plot's top part, right of the
  // ticks' numbers, a plotting area some 30 px wide.
  const OIIO::ROI curve_box =
      saturated_box(strip, OIIO::ROI(margin_at_small_cells + 30, margin_at_small_cells + 80,
                                     plot_top, plot_top + 12 * 14));
  ASSERT_TRUE(curve_box.defined());
  EXPECT_GE(curve_box.width(), 20);
  EXPECT_GE(curve_box.height(), 40);
}

TEST_F(StripRender, LongNamesAreShortenedInTheMiddleNotCutAtTheLeft) {
  StripOptions options;
  options.columns = 2;
  options.cell_width = 160;
  options.cell_height = 120;
  const std::string name = "an_extremely_long_motion_capture_file_name_that_goes_on_and_on.amc";
  const WarpCurve curve = speed_warp(motion, 1.5);
  const Motion warped = warp_motion(skeleton, motion, curve);
  const StripRow rows[] = {{&skeleton, &motion, name, {}}, {&skeleton, &warped, name, {}}};
  const OIIO::ImageBuf strip = to_image_buf(render_strip(renderer(), rows, nullptr, options));
  // The left edge of the margin is page colour in every row: no text runs off it.
  EXPECT_TRUE(uniform(strip, OIIO::ROI(0, 4, 0, strip.spec().height)));
}

TEST_F(StripRender, ColumnCameraMakesTheFigureFillItsCell) {
  StripOptions options;
  options.columns = 3;
  options.cell_width = 320;
  options.cell_height = 240;
  const WarpCurve curve = speed_warp(motion, 1.25);
  const Motion warped = warp_motion(skeleton, motion, curve);
  const int margin = 16 * 9;
  const OIIO::ROI first_cell(margin, margin + 320, 0, 240);
  const OIIO::ImageBuf column =
      to_image_buf(render_strip(renderer(), skeleton, motion, warped, nullptr, options));
  options.camera = StripCamera::fixed;
  const OIIO::ImageBuf fixed =
      to_image_buf(render_strip(renderer(), skeleton, motion, warped, nullptr, options));
  const int column_height = saturated_box(column, first_cell).height();
  const int fixed_height = saturated_box(fixed, first_cell).height();
  RecordProperty("column_figure_px", column_height);
  RecordProperty("fixed_figure_px", fixed_height);
  EXPECT_GT(column_height, 240 * 6 / 10);  // was about 95 px
  EXPECT_LT(fixed_height, 240 / 2);
}

TEST_F(StripRender, AnEndedMotionSaysSoOnceThenLeavesItsCellsEmpty) {
  StripOptions options;
  options.columns = 4;
  options.cell_width = 160;
  options.cell_height = 120;
  const WarpCurve curve = speed_warp(motion, 2);  // the warped motion lasts half as long
  const Motion warped = warp_motion(skeleton, motion, curve);
  const OIIO::ImageBuf strip =
      to_image_buf(render_strip(renderer(), skeleton, motion, warped, &curve, options));
  const int margin = 12 * 9, y = 120 + 4;
  const auto cell = [&](int c) {
    return OIIO::ROI(margin + c * 164, margin + c * 164 + 160, y, y + 120);
  };
  // Instants 0, 1.10, 2.19, 3.29 s; the warped motion ends at 1.64 s.
  EXPECT_TRUE(saturated_box(strip, cell(1)).defined());   // a figure
  EXPECT_FALSE(saturated_box(strip, cell(2)).defined());  // no figure: "ended at 1.65 s"
  EXPECT_FALSE(uniform(strip, cell(2)));                  // but the text
  EXPECT_TRUE(uniform(strip, cell(3)));                   // said once
}

TEST_F(StripRender, PlotOfAnFpsWarpIsInSecondsAndShowsTheIdentity) {
  StripOptions options;
  options.columns = 3;
  options.cell_width = 160;
  options.cell_height = 120;
  const WarpCurve curve = fps_warp(motion, 30);
  const Motion warped = warp_motion(skeleton, motion, curve);
  const OIIO::ImageBuf strip =
      to_image_buf(render_strip(renderer(), skeleton, motion, warped, &curve, options));
  const int font = 12, margin = font * 9, plot_top = 2 * (120 + 4);
  const int plot_height = strip.spec().height - plot_top;
  // The curve's red inside the plotting area (left of the legend): in seconds it runs from
  // the bottom-left corner to the top-right one, as tall as the area. In frames (120 fps
  // against 30) it rose to a quarter of it.
  const int grid_width = 3 * 160 + 2 * 4, area_width = grid_width - font * 5 - font * 14;
  const OIIO::ROI area(margin + font * 5 + 4, margin + font * 5 + area_width - 4, plot_top,
                       plot_top + plot_height);
  const OIIO::ROI red = saturated_box(strip, area);
  ASSERT_TRUE(red.defined());
  EXPECT_GT(red.height(), 0.8 * (plot_height - font * 5));
}

// The walker (walker_support.h) at `rate`, its head named `head` (another skeleton when it
// is not "Head").
Clip walker_at(double rate, double seconds = 2.0, const std::string& head = "Head",
               double phase_s = 0.0) {
  test::Walker w;
  w.frames_per_second = rate;
  w.seconds = seconds;
  w.phase_s = phase_s;
  std::string bvh = test::walker_bvh(w);
  bvh.replace(bvh.find("JOINT Head"), 10, "JOINT " + head);
  return parse_bvh(bvh, "walker.bvh");
}

// Which pixels of a cell show a figure, above the label's band.
std::vector<bool> figure_mask(const Image& image, int x0, int y0, int width, int height,
                              const Color& background) {
  return test::figure_mask(image, x0, y0, width, height - 24, background);
}

// The same walk captured at 120, 30 and 60 frames/s, a row each: every column shows one
// instant in every row (0, 0.67, 1.33 and 2 s, frames 0, 80, 160, 240 of the first and 0,
// 20, 40, 60 of the second), not one frame number. With the third row of another skeleton
// the rows are merged side by side: still one instant per column, and each framed alike.
TEST_F(StripRender, MotionsAtDifferentRatesShowTheSameInstantInEachColumn) {
  for (const char* head : {"Head", "Skull"}) {
    const Clip clips[] = {walker_at(120), walker_at(30), walker_at(60, 2.0, head)};
    std::vector<StripRow> rows;  // in one style: the masks then compare shapes alone
    for (const Clip& clip : clips)
      rows.push_back({&clip.skeleton, &clip.motion, "walker", FigureStyle{}});
    StripOptions options;
    options.columns = 4;
    options.cell_width = 160;
    options.cell_height = 120;
    options.clip.ground = false;
    const Image strip = render_strip(renderer(), rows, nullptr, options);
    ASSERT_EQ(strip.height, 3 * (120 + 4));
    const auto mask = [&](int row, int column) {
      return figure_mask(strip, margin_at_small_cells + column * 164, row * 124, 160, 120,
                         options.clip.background);
    };
    for (int c = 0; c < 4; ++c)
      for (int row : {1, 2})
        EXPECT_LT(test::mask_mismatch(mask(0, c), mask(row, c)), 0.03)
            << head << ": row " << row << ", column " << c;
    EXPECT_GT(test::mask_mismatch(mask(0, 0), mask(0, 1)), 0.2) << head << ": the walker moved";
  }
}

// Three rows: a row each, each in the scene's colours (the first keeps the clip's), and the
// overlay of the other two over the first's ghost, in theirs (the third lags a quarter of a
// stride, so that it does not hide behind the second).
TEST_F(StripRender, ThreeRowsAndTheirOverlay) {
  const Clip clips[] = {walker_at(120), walker_at(30), walker_at(60, 1.0, "Skull", 0.25)};
  std::vector<StripRow> rows;
  for (const Clip& clip : clips) rows.push_back({&clip.skeleton, &clip.motion, "walker", {}});
  StripOptions options;
  options.columns = 3;
  options.cell_width = 160;
  options.cell_height = 120;
  const OIIO::ImageBuf strip = to_image_buf(render_strip(renderer(), rows, nullptr, options));
  EXPECT_EQ(strip.spec().height, 3 * 124);
  const auto has_colour = [&](const OIIO::ImageBuf& image, OIIO::ROI roi, const Color& colour) {
    float p[3];
    for (int y = roi.ybegin; y < roi.yend; ++y)
      for (int x = roi.xbegin; x < roi.xend; ++x) {
        image.getpixel(x, y, p, 3);
        if (std::abs(p[0] - colour.r) + std::abs(p[1] - colour.g) + std::abs(p[2] - colour.b) <
            0.12f)
          return true;
      }
    return false;
  };
  const auto cell = [](int row, int column) {
    return OIIO::ROI(margin_at_small_cells + column * 164,
                     margin_at_small_cells + column * 164 + 160, row * 124, row * 124 + 120);
  };
  const FigureStyle base, second = scene_style(base, 1), third = scene_style(base, 2);
  EXPECT_TRUE(has_colour(strip, cell(0, 0), base.right));
  EXPECT_FALSE(has_colour(strip, cell(0, 0), second.right));
  EXPECT_TRUE(has_colour(strip, cell(1, 0), second.right));
  EXPECT_FALSE(has_colour(strip, cell(1, 0), base.right));
  EXPECT_TRUE(has_colour(strip, cell(2, 0), third.left));
  // The third ended at 1 s: its last cell (at 2 s) says so, with no figure.
  EXPECT_FALSE(has_colour(strip, cell(2, 2), third.left));
  options.overlay = true;
  const OIIO::ImageBuf overlay = to_image_buf(render_strip(renderer(), rows, nullptr, options));
  EXPECT_EQ(overlay.spec().height, 124);
  EXPECT_TRUE(has_colour(overlay, cell(0, 0), second.right));
  EXPECT_TRUE(has_colour(overlay, cell(0, 0), third.left));
  EXPECT_FALSE(has_colour(overlay, cell(0, 0), base.right));  // the first is a ghost
  EXPECT_FALSE(has_colour(overlay, cell(0, 2), third.left));  // ended
  const WarpCurve curve = speed_warp(clips[0].motion, 2);
  EXPECT_THROW(render_strip(renderer(), rows, &curve, options), InputError);  // of two rows
}

// The video of three rows: a cell each side by side, as many frames as the longest lasts.
TEST_F(StripRender, AnimationOfThreeRows) {
  const Clip clips[] = {walker_at(120), walker_at(30, 1.0), walker_at(60, 1.5, "Skull")};
  std::vector<StripRow> rows;
  for (const Clip& clip : clips) rows.push_back({&clip.skeleton, &clip.motion, "walker", {}});
  StripOptions options;
  options.cell_width = 161;
  options.cell_height = 120;
  const StripAnimation animation(renderer(), rows, nullptr, options, 25);
  EXPECT_EQ(animation.frame_count(), 50);
  EXPECT_EQ(animation.width(), 3 * 161 + 2 * 4 + 1);  // even
  EXPECT_EQ(animation.height(), 120 + 4);
  const Image last = animation.frame(49);
  EXPECT_EQ(last.width, animation.width());
  EXPECT_EQ(last.height, animation.height());
}

TEST(StripJobChecks, NamesAndRatesAreOneForEachMotion) {
  StripJob job;
  job.skeleton_path = "gt.bvh";
  job.after = {{"a.bvh", "", nullptr, ""}, {"b.bvh", "", nullptr, ""}};
  job.output_path = "s.png";
  EXPECT_NO_THROW(job.validate());
  EXPECT_EQ(job.row_names(), (std::vector<std::string>{"gt", "a", "b"}));
  job.names = {"ground truth", "model A"};
  try {
    job.validate();
    ADD_FAILURE() << "two names for three motions";
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "names");
    EXPECT_STREQ(e.what(), "2 names for 3 motions");
  }
  job.names.push_back("model B");
  EXPECT_EQ(job.row_names()[2], "model B");
  job.fps_after = {30};
  EXPECT_NO_THROW(job.validate());
  job.fps_after = {30, 60, 120};
  try {
    job.validate();
    ADD_FAILURE() << "three rates for two motions";
  } catch (const InputError& e) {
    EXPECT_EQ(e.subject(), "fps_after");
  }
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

// Ground truth against two predictions from the command line (issue 25): BVH files of their
// own rates, and an ASF/AMC pair, whose AMC takes the nearest ASF before it.
class StripMotionsCli : public test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    test::write_three_walkers(dir);
  }
  // As CliTest's, and the strip is not written.
  void expect_refused(const std::string& arguments, const std::string& text) const {
    CliTest::expect_refused(arguments, text);
    EXPECT_FALSE(std::filesystem::exists(dir + "/s.png"));
  }
};

TEST_F(StripMotionsCli, ThreeMotionsAsAVideoOfThreeCells) {
  const auto r = run("strip gt.bvh --after pred1.bvh --after pred2.bvh --cell 160x120 -o s.gif");
  ASSERT_EQ(r.status, 0) << r.err;
  OIIO::ImageBuf gif(dir + "/s.gif");
  ASSERT_TRUE(gif.read()) << gif.geterror();
  // 1 s at a GIF's 15 frames/s; three cells of 160 and two gaps, the title over them.
  EXPECT_EQ(gif.nsubimages(), 15);
  EXPECT_EQ(gif.spec().width, 3 * 160 + 2 * 4);
  EXPECT_EQ(gif.spec().height, 24 + 120 + 4);
}

TEST_F(StripMotionsCli, AsfAmcPairsBesideBvhFiles) {
  const std::string pair = " --after '" + sample_asf + "' --after '" + sample_amc + "'";
  const auto r = run("strip gt.bvh" + pair + " --after pred2.bvh --names 'gt,sample,short' " +
                     "--columns 3 --cell 80x60 -o s.png");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_image(dir + "/s.png").spec().height, 3 * (60 + 4) + 24);
  // The first motion's ASF pairs with an AMC after it.
  const auto same = run("strip '" + sample_asf + "' '" + sample_amc + "' --after '" + sample_amc +
                        "' --after gt.bvh --columns 2 --cell 80x60 -o t.png");
  EXPECT_EQ(same.status, 0) << same.err;
}

// Joint positions of the walker (a .npy, with its chain) under the BVH they came from: the
// chain goes to the file of joint positions, not to the BVH.
TEST_F(StripMotionsCli, JointPositionsWithAChainUnderABvh) {
  ASSERT_EQ(run("positions gt.bvh -o p.npy").status, 0);
  const std::string parents = " --parents -1,0,1,2,3,1,5,6,1,8,9,0,11,12,0,14,15";
  const auto r = run("strip gt.bvh --after p.npy" + parents + " --columns 2 --cell 80x60 -o s.png");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_image(dir + "/s.png").spec().height, 2 * (60 + 4) + 24);
  // With no file of joint positions, the first says the chain is not for it.
  std::filesystem::remove(dir + "/s.png");
  expect_refused("strip gt.bvh --after pred1.bvh" + parents + " -o s.png",
                 "a chain is for joint positions");
}

TEST_F(StripMotionsCli, BadMotionsAreOneLineAndStatusTwo) {
  const std::string three = "strip gt.bvh --after pred1.bvh --after pred2.bvh -o s.png ";
  expect_refused(three + "--names 'a,b'", "--names: 2 names for 3 motions");
  expect_refused(three + "--fps-after 30 --fps-after 60 --fps-after 24",
                 "--fps-after: 3 rates for 2 other motions");
  expect_refused("strip gt.bvh --after '" + sample_amc + "' -o s.png",
                 "an AMC motion needs its ASF skeleton before it");
  expect_refused("strip gt.bvh --after '" + sample_asf + "' -o s.png",
                 "an ASF skeleton with no AMC motion after it");
  expect_refused("strip gt.bvh --speed 2 --names 'a,b,c' -o s.png", "--names: 3 names for 2 rows");
}

// A video strip has render's cap on frames (WarpCurve::max_warped_frames, 1,000,000), checked
// before its length becomes an integer (issue 22: a 2-frame BVH with a Frame Time of 100000
// s encoded for minutes). Six frames 1000 s apart at --fps-out 240 would be 1,200,000: refused
// at once, nothing written. Held to 60 CPU seconds, so that a regression fails, not hangs.
TEST(StripCli, VideoFramesAreCapped) {
  const std::string dir = test::make_temp_dir();
  test::write_text(dir + "/slow.bvh",
                   "HIERARCHY\nROOT r\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n"
                   "End Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 6\nFrame Time: 1000\n"
                   "0\n1\n2\n3\n4\n5\n");
  const auto r = test::run_kinema_limited(
      "--cpu=60", "strip slow.bvh --speed 1 --fps-out 240 --cell 64x48 -o out/s.mp4", dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err,
            "kinema: the video would have 1200000 frames (5000 s at 240 frames per second), more "
            "than 1000000\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/s.mp4"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinema::render
