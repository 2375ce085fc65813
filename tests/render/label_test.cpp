// Labels (image.h's draw_label, text_width, fit_text_middle): their size follows the
// image's smaller side, they stay inside the image, and long texts lose fields or their
// middle rather than run off an edge.
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include "kinema/mocap/acclaim/acclaim.h"
#include "kinema/oiio/image_oiio.h"
#include "kinema/render/clip_view.h"
#include "support/render_support.h"
#include "support/test_support.h"

namespace kinema::render {
namespace {

using test::sample_amc;
using test::sample_asf;

TEST(LabelLayout, SizeFollowsTheSmallerSide) {
  const std::string text = "frame 100   0.825 s";
  EXPECT_EQ(label_layout(640, 480, text).size_px, 17);  // the goldens' size, unchanged
  EXPECT_EQ(label_layout(320, 240, text).size_px, 11);
  // Tall: the width decides, not the height (1000 / 28 = 35 px would be wider than 300).
  EXPECT_EQ(label_layout(300, 1000, text).size_px, 11);
  EXPECT_EQ(label_layout(300, 1000, text).text, text);
  EXPECT_EQ(label_layout(1000, 1000, text).size_px, 35);
}

TEST(LabelLayout, TinyImagesKeepTheFirstFields) {
  const LabelLayout tiny = label_layout(64, 48, "frame 100   0.825 s");
  EXPECT_EQ(tiny.text, "frame 100");
  EXPECT_EQ(tiny.size_px, 6);
  EXPECT_LE(text_width(tiny.text, tiny.size_px), 64 - 2 * tiny.margin_px);
}

TEST(FitTextMiddle, KeepsBothEndsOfALongName) {
  const std::string name = "a_very_long_motion_capture_file_name_from_some_exporter_07_05.amc";
  const std::string fitted = fit_text_middle(name, 12, 100);
  EXPECT_LE(text_width(fitted, 12), 100);
  EXPECT_NE(fitted.find("..."), std::string::npos);
  EXPECT_EQ(fitted.substr(0, 3), "a_v");
  EXPECT_EQ(fitted.substr(fitted.size() - 4), ".amc");
  EXPECT_EQ(fit_text_middle("short.amc", 12, 100), "short.amc");
}

class LabelRender : public testing::Test {
 protected:
  static Renderer& renderer() {
    static Renderer instance(test::gl_backend());
    return instance;
  }
  // Frame 100 of the sample at width x height, with and without its label: the box of the
  // pixels the label changed.
  OIIO::ROI label_box(int width, int height) {
    ClipOptions options;
    options.width = width;
    options.height = height;
    const ClipView view = ClipView::analyse(skeleton, motion, options);
    const OIIO::ImageBuf plain = to_image_buf(render_frame(renderer(), view, 100));
    options.label = true;
    const ClipView labelled = ClipView::analyse(skeleton, motion, options);
    const OIIO::ImageBuf with = to_image_buf(render_frame(renderer(), labelled, 100));
    return OIIO::ImageBufAlgo::nonzero_region(OIIO::ImageBufAlgo::absdiff(with, plain));
  }
  Skeleton skeleton = read_asf(sample_asf);
  Motion motion = read_amc(sample_amc, skeleton);
};

TEST_F(LabelRender, TallImageGetsTextSizedByItsWidthAndInside) {
  const OIIO::ROI box = label_box(300, 1000);
  ASSERT_TRUE(box.defined());
  EXPECT_GT(box.xbegin, 0);
  EXPECT_LT(box.xend, 300 - 2);  // the whole label: not cut at the right edge
  EXPECT_LT(box.yend, 1000);
  // DejaVu at 11 px: digits and 'f' about 9 px high. At 1000 / 28 = 35 px it was 27.
  EXPECT_LE(box.height(), 12);
  EXPECT_GE(box.height(), 7);
}

TEST_F(LabelRender, TinyImageShowsAShortLabelInside) {
  const OIIO::ROI box = label_box(64, 48);
  ASSERT_TRUE(box.defined());
  EXPECT_GT(box.xbegin, 0);
  EXPECT_LT(box.xend, 64 - 1);
  EXPECT_GT(box.ybegin, 48 / 2);  // in the lower half, under the figure's middle
  EXPECT_LT(box.yend, 48);
  EXPECT_LE(box.height(), 7);
}

}  // namespace
}  // namespace kinema::render
