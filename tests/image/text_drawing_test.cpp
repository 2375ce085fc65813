// image.h's drawing without OpenImageIO (draw_text, text_width, fill, paste) against
// OpenImageIO's own (render_text, text_size, ImageBufAlgo::fill and paste), which drew
// kinema's pictures before: the same pixels, to the bit, so that the golden images stand.
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "kinema/oiio/image_oiio.h"

namespace kinema {
namespace {

// A background of noise, so that every blended value is tested, not only white.
Image noise(int width, int height, int channels, unsigned seed) {
  Image image(width, height, channels);
  std::mt19937 random(seed);
  for (std::uint8_t& v : image.data) v = std::uint8_t(random() & 0xFF);
  return image;
}

bool same_pixels(const Image& image, const OIIO::ImageBuf& reference) {
  return std::memcmp(image.data.data(), reference.localpixels(), image.data.size()) == 0;
}

OIIO::ImageBufAlgo::TextAlignX oiio_align(AlignX a) {
  return a == AlignX::left    ? OIIO::ImageBufAlgo::TextAlignX::Left
         : a == AlignX::right ? OIIO::ImageBufAlgo::TextAlignX::Right
                              : OIIO::ImageBufAlgo::TextAlignX::Center;
}
OIIO::ImageBufAlgo::TextAlignY oiio_align(AlignY a) {
  return a == AlignY::baseline ? OIIO::ImageBufAlgo::TextAlignY::Baseline
         : a == AlignY::top    ? OIIO::ImageBufAlgo::TextAlignY::Top
         : a == AlignY::bottom ? OIIO::ImageBufAlgo::TextAlignY::Bottom
                               : OIIO::ImageBufAlgo::TextAlignY::Center;
}

// ASCII: OpenImageIO 2.4 decodes other UTF-8 wrongly (it drew U+2026 as "&"), and the
// golden images hold none.
const std::vector<std::string> texts = {"frame 12   0.100 s", "07_05-wa...walk.amc",
                                        "AVAWAY fi ffl Tj",   "old frame (original)",
                                        "-0.25:130",          "g"};

TEST(TextDrawing, WidthsAreOpenImageIOs) {
  for (const std::string& text : texts) {
    for (int size : {6, 7, 11, 12, 17, 28, 35}) {
      EXPECT_EQ(text_width(text, size),
                OIIO::ImageBufAlgo::text_size(text, size, label_font_path).width())
          << text << " at " << size;
    }
  }
}

TEST(TextDrawing, PixelsAreOpenImageIOs) {
  const Rgb inks[] = {{0.08, 0.08, 0.08}, {0.95, 0.95, 0.95}, {0.2, 0.55, 0.9}};
  unsigned seed = 1;
  int cases = 0;
  for (int channels : {3, 4}) {
    for (const std::string& text : texts) {
      for (int size : {7, 12, 17, 28}) {
        for (AlignX ax : {AlignX::left, AlignX::right, AlignX::center}) {
          for (AlignY ay : {AlignY::baseline, AlignY::top, AlignY::bottom, AlignY::center}) {
            const Rgb& ink = inks[seed % 3];
            // Near an edge as well as inside: text clipped by the image (never wholly outside
            // it, which OpenImageIO 2.4 does not allow).
            const bool low = ay == AlignY::baseline || ay == AlignY::center;
            const int x = seed % 5 == 0 ? 2 : 60, y = seed % 7 == 0 && low ? 77 : 40;
            Image image = noise(160, 80, channels, seed++);
            OIIO::ImageBuf reference = to_image_buf(image);
            draw_text(image, x, y, text, size, ink, ax, ay);
            const float colour[] = {float(ink[0]), float(ink[1]), float(ink[2]), 1.0f};
            ASSERT_TRUE(OIIO::ImageBufAlgo::render_text(
                reference, x, y, text, size, label_font_path,
                {colour, OIIO::cspan<float>::size_type(channels)}, oiio_align(ax), oiio_align(ay)));
            ASSERT_TRUE(same_pixels(image, reference))
                << text << " at " << size << ", " << channels << " channels, align " << int(ax)
                << "/" << int(ay);
            ++cases;
          }
        }
      }
    }
  }
  EXPECT_EQ(cases, 2 * 6 * 4 * 3 * 4);
}

TEST(TextDrawing, TextIsDrawn) {
  // The comparison above would pass if neither drew anything.
  Image image(100, 40, 3);
  fill(image, {1.0f, 1.0f, 1.0f});
  const std::vector<std::uint8_t> blank = image.data;
  draw_text(image, 5, 30, "frame 1", 17, {0, 0, 0});
  EXPECT_NE(image.data, blank);
  EXPECT_GT(text_width("frame 1", 17), 40);
}

TEST(TextDrawing, DecodesUtf8) {
  // "é" is one glyph, as wide as "e" plus nothing: not two glyphs of its two bytes.
  EXPECT_EQ(text_width("caf\xc3\xa9", 17), text_width("cafe", 17));
  EXPECT_NE(text_width("caf\xc3\xa9", 17), text_width("caf\xc3", 17) + text_width("\xa9", 17));
  // A malformed byte is left out.
  EXPECT_EQ(text_width("ab\xff", 17), text_width("ab", 17));
}

TEST(ImageOperations, FillAndPasteAreOpenImageIOs) {
  for (int channels : {3, 4}) {
    Image image = noise(50, 30, channels, 7);
    OIIO::ImageBuf reference = to_image_buf(image);
    // Values that round differently in each direction, and one outside 0..1.
    const std::array<float, 3> rgb = {0.30196f, 0.5f / 255.0f, 1.2f};
    const float oiio_rgb[] = {rgb[0], rgb[1], rgb[2], 1.0f};
    fill(image, rgb, {5, 4, 20, 9});
    ASSERT_TRUE(OIIO::ImageBufAlgo::fill(reference, {oiio_rgb, channels}, OIIO::ROI(5, 20, 4, 9)));
    EXPECT_TRUE(same_pixels(image, reference));

    const Image cell = noise(20, 12, channels, 9);
    paste(image, 40, 25, cell);  // clipped at the right and the bottom
    ASSERT_TRUE(OIIO::ImageBufAlgo::paste(reference, 40, 25, 0, 0, to_image_buf(cell)));
    EXPECT_TRUE(same_pixels(image, reference));
    EXPECT_EQ(image.pixel(40, 25)[0], cell.pixel(0, 0)[0]);
  }
}

TEST(ImageOperations, LevelsRoundAsOpenImageIO) {
  EXPECT_EQ(to_level(0.0f), 0);
  EXPECT_EQ(to_level(1.0f), 255);
  EXPECT_EQ(to_level(-0.3f), 0);
  EXPECT_EQ(to_level(2.0f), 255);
  for (int v = 0; v < 256; ++v) EXPECT_EQ(to_level(float(v) * (1.0f / 255.0f)), v);
}

}  // namespace
}  // namespace kinema
