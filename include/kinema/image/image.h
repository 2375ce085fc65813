// Images in kinema without OpenImageIO: the 8-bit picture every frame, strip and label is
// drawn into, the few operations on it that rendering needs (fill, paste, text), and writing
// it to a file. PNG is written by kinema's own encoder (png.h); any other format, and
// reading and comparing images, go through OpenImageIO (image_oiio.h), which is loaded only
// then (oiio_module.h), as loading it costs more than all else a short command does.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/image/color.h"
#include "kinema/image/png.h"

namespace kinema {

// 8-bit RGBA as the renderer reads it back: rows top to bottom, sRGB-encoded colour,
// straight (not premultiplied) alpha, relative to `background` where partly transparent
// (kinema/image/color.h).
struct Pixels {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
  Rgb background{1.0, 1.0, 1.0};
};

// An 8-bit image: `channels` (3: RGB; 4: RGBA, straight alpha) interleaved, rows top to
// bottom with no padding, sRGB-encoded as rendered. `background` is what the straight
// colours of a partly transparent pixel are relative to (color.h), which linear formats
// (EXR, HDR) need to premultiply.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 3;
  std::vector<std::uint8_t> data;  // width * height * channels
  Rgb background{1.0, 1.0, 1.0};

  Image() = default;
  // Black (and clear, with 4 channels).
  Image(int width_px, int height_px, int channel_count);
  std::size_t row_bytes() const { return std::size_t(width) * channels; }
  std::uint8_t* pixel(int x, int y) {
    return data.data() + (std::size_t(y) * width + x) * channels;
  }
  const std::uint8_t* pixel(int x, int y) const {
    return data.data() + (std::size_t(y) * width + x) * channels;
  }
};

// An image of `channels` (3: RGB, alpha dropped; 4: RGBA) holding `pixels`.
Image to_image(const Pixels& pixels, int channels);
// The same into `out`, whose memory is reused when it has that size already: a sequence of
// frames then allocates no image per frame.
void to_image(const Pixels& pixels, int channels, Image& out);

// A value 0..1 as an 8-bit level, rounded as OpenImageIO converts float to 8 bits (so that
// pictures drawn before kinema drew without it stay the same to the bit).
std::uint8_t to_level(float value);

// A rectangle of pixels: columns x0 to x1 - 1, rows y0 to y1 - 1.
struct PixelBox {
  int x0, y0, x1, y1;
};

// Sets every pixel of `image` (of `box`, clipped to the image) to `rgb`, and an alpha to
// opaque.
void fill(Image& image, const std::array<float, 3>& rgb);
void fill(Image& image, const std::array<float, 3>& rgb, PixelBox box);

// Copies `source` into `image` with its top-left corner at (x, y), clipped to `image`. Both
// have the same number of channels.
void paste(Image& image, int x, int y, const Image& source);

// The font every text kinema draws uses (fonts-dejavu-core).
inline constexpr const char* label_font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// Where draw_text puts the text relative to its point, as OpenImageIO's render_text does.
enum class AlignX { left, right, center };
enum class AlignY { baseline, top, bottom, center };

// Draws `text` (UTF-8) at (x, y) (its baseline, or as the alignments say) in `color`
// (sRGB, 0..1; an opaque alpha where the image has one) at `size` pixels, in the font
// above: the one text-drawing routine for labels, strips and plots (src/image/text_drawing.cpp,
// FreeType). Throws InputError when the font is missing.
void draw_text(Image& image, int x, int y, std::string_view text, int size, const Rgb& color,
               AlignX align_x = AlignX::left, AlignY align_y = AlignY::baseline);

// The width in pixels of `text` drawn at `size`.
int text_width(std::string_view text, int size);

// `text` if it is at most `max_width` pixels wide at `size`; otherwise as many of its
// first and last characters as fit around an ellipsis in the middle ("07_05-wa...walk.amc"),
// so that both a long name's start and its extension stay readable.
std::string fit_text_middle(std::string_view text, int size, int max_width);

// Burns `text` into the lower-left corner of `image`, dark or light so that it reads on
// `background_luminance` (0..1). The text's size follows the image's smaller side (1/28 of
// it: 17 px at 640x480, at least 11 px where that is at most an eighth of it), so that a tall image
// does not get text wider than itself. Fields of the text are separated by two or more spaces
// ("frame 12   0.100 s"); when the whole text does not fit the width, fields are dropped
// from the end, and a first field still too wide is drawn smaller (down to 6 px).
void draw_label(Image& image, std::string_view text, double background_luminance);

// The size and the text draw_label draws into an image of `width` x `height` pixels.
struct LabelLayout {
  int size_px = 0;
  int margin_px = 0;
  std::string text;
};
LabelLayout label_layout(int width, int height, std::string_view text);

// Whether `path`'s extension is .png (any case): the format kinema writes itself.
bool is_png_path(std::string_view path);

// Throws InputError("path: ...") unless the format that the file extension of `path` names
// (.png, .jpg, .tif, .exr, ...) can be written: .png always; any other is asked of
// OpenImageIO, which loads it.
void check_writable_format(const std::string& path);

// Encodes `image` in the format its extension names, in memory, then writes the bytes with
// write_file_atomic (file.h): whole or not at all, never through a planted symlink, every
// write checked. PNGs go through encode_png (png.h) at `png_level`, the rest through
// OpenImageIO (loaded then). Returns the file's size in bytes; throws InputError
// "path: ..." on failure.
std::size_t write_image_atomic(const std::string& path, const Image& image,
                               int png_level = default_png_level);

// The largest image `kinema diff` decodes: as many pixels as the renderer's largest frame
// (16384 x 16384, render/renderer.h), so that every golden kinema can make is compared,
// and a 57-byte header claiming 60000 x 60000 (14 GiB of RGBA) is refused before anything
// is allocated. At most 4 channels (grey, grey and alpha, RGB, RGBA) of 8 or 16 bits: a
// largest image then takes at most 2 GiB (floats, from formats that hold them: 4 GiB).
inline constexpr long long max_compared_pixels = 16384LL * 16384;
inline constexpr int max_compared_channels = 4;

// Thresholds with the meaning of idiff's -fail, -failpercent and -hardfail: a channel value
// "fails" when |A - B| > fail; the comparison fails when more than fail_percent of the
// pixels have a failing channel, or when a channel fails by more than hard_fail. The warn
// three (idiff's -warn, -warnpercent, -hardwarn) decide the same way whether a comparison
// that passed gives a warning.
struct CompareThresholds {
  double fail = 1e-6;
  double fail_percent = 0.0;
  double hard_fail = std::numeric_limits<double>::infinity();
  double warn = 1e-6;
  double warn_percent = 0.0;
  double hard_warn = std::numeric_limits<double>::infinity();
};

struct CompareResult {
  double mean_error = 0.0;  // per channel per pixel, values in 0..1
  double rms_error = 0.0;
  double peak_snr_db = 0.0;
  double max_error = 0.0;
  int max_x = 0, max_y = 0, max_channel = 0;  // where max_error was found
  long long pixels_over = 0;                  // pixels with a channel over `fail`
  long long pixels_over_warn = 0;             // pixels with a channel over `warn`
  long long pixel_count = 0;
  double percent_over() const { return pixel_count ? 100.0 * pixels_over / pixel_count : 0.0; }
  bool passed = true;
  bool warned = false;  // passed, but over the warn thresholds (never set when failed)
  // One image has an alpha channel and the other none (RGB against RGBA): the colour
  // channels were compared, and the alpha left out.
  bool alpha_ignored = false;
};

// The lines `kinema diff` prints: mean, RMS, PSNR, max error, count over the threshold,
// then PASS, WARNING or FAIL.
std::string format_comparison(const CompareResult& result, const CompareThresholds& thresholds);

}  // namespace kinema
