// Images in and out of kinema, through OpenImageIO: rendered pixels to files (written
// atomically), reading images back, and comparing two images the way OIIO's `idiff` does.
#pragma once

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "kinema/color.h"
#include "kinema/png.h"

namespace kinema {

// 8-bit RGBA as the renderer reads it back: rows top to bottom, sRGB-encoded colour,
// straight (not premultiplied) alpha, relative to `background` where partly transparent
// (kinema/color.h).
struct Pixels {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4
  Rgb background{1.0, 1.0, 1.0};
};

// An 8-bit ImageBuf of `channels` (3: RGB, alpha dropped; 4: RGBA) holding `pixels`.
OIIO::ImageBuf to_image_buf(const Pixels& pixels, int channels);
// The same into `out`, whose memory is reused when it has that size and channel count
// already: a sequence of frames then allocates no image per frame.
void to_image_buf(const Pixels& pixels, int channels, OIIO::ImageBuf& out);

// The font every text kinema draws uses (fonts-dejavu-core).
inline constexpr const char* label_font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// Draws `text` at (x, y) (its baseline, or as the alignments say) in `color` (sRGB, 0..1;
// an opaque alpha where the image has one) at `size` pixels, in the font above: the one
// text-drawing routine for labels, strips and plots. Throws InputError when the font is
// missing.
void draw_text(OIIO::ImageBuf& image, int x, int y, std::string_view text, int size,
               const Rgb& color,
               OIIO::ImageBufAlgo::TextAlignX align_x = OIIO::ImageBufAlgo::TextAlignX::Left,
               OIIO::ImageBufAlgo::TextAlignY align_y = OIIO::ImageBufAlgo::TextAlignY::Baseline);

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
void draw_label(OIIO::ImageBuf& image, std::string_view text, double background_luminance);

// The size and the text draw_label draws into an image of `width` x `height` pixels.
struct LabelLayout {
  int size_px = 0;
  int margin_px = 0;
  std::string text;
};
LabelLayout label_layout(int width, int height, std::string_view text);

// Throws InputError("path: ...") unless OpenImageIO can write the format that the file
// extension of `path` names (.png, .jpg, .tif, .exr, ...) into memory.
void check_writable_format(const std::string& path);

// Encodes `image` in the format its extension names, in memory, then writes the bytes with
// write_file_atomic (file.h): whole or not at all, never through a planted symlink, every
// write checked. 8-bit RGB and RGBA PNGs go through encode_png (png.h) at `png_level`, the
// rest through OpenImageIO. Returns the file's size in bytes; throws InputError "path: ..."
// on failure.
std::size_t write_image_atomic(const std::string& path, const OIIO::ImageBuf& image,
                               int png_level = default_png_level);

// Reads a whole image into memory. Throws InputError("path: ...") when it cannot.
OIIO::ImageBuf read_image(const std::string& path);

// The image in `bytes`, the contents of the file `path`, for comparing: 8-bit RGB and RGBA
// PNGs (all that kinema writes) decoded by decode_png (png.h) into 8-bit pixels, the rest
// read by OpenImageIO as read_image does. With `storage`, a PNG's pixels go there (reused
// from call to call: fresh memory costs more in page faults than decoding) and the image
// refers to them, so `storage` must outlive it. Throws InputError("path: ...") when it
// cannot.
OIIO::ImageBuf decode_image(const std::string& path, const std::string& bytes,
                            std::vector<std::uint8_t>* storage = nullptr);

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

// How many channels of two images of this size are compared: all when they have as many;
// the colour channels when one has one channel more, an alpha (RGB and RGBA, grey and grey
// with alpha), as an opaque picture saved with and without alpha is the same picture; 0
// when they cannot be compared (other sizes or channels).
int compared_channels(const OIIO::ImageSpec& a, const OIIO::ImageSpec& b);

// Compares with OIIO::ImageBufAlgo::compare, on `threads` threads (0: OpenImageIO's pool,
// all cores; 1 when the caller runs many comparisons on threads of its own). The images may
// hold any pixel type (values compare as 0..1). Throws InputError when the images differ in
// size, or in channels beyond an alpha (compared_channels; `what` names them in the message).
CompareResult compare_images(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                             const CompareThresholds& thresholds,
                             const std::string& what = "images", int threads = 0);

// A difference image a person can read: B dimmed to a grey ghost for context, the
// absolute difference added on top amplified 4x, and every pixel over `fail_threshold`
// marked in magenta. RGB, 8-bit, the size of the inputs.
OIIO::ImageBuf difference_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                                double fail_threshold);

// A difference image in which a change of one level in 255 shows: B dimmed to a dark grey
// ghost, every differing pixel at least half-bright red rising to yellow with the size of
// the difference (amplified 64x), and every pixel over `fail_threshold` in magenta. RGB,
// 8-bit, the size of the inputs. For reports, where a person looks for where it changed.
OIIO::ImageBuf highlighted_difference_image(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b,
                                            double fail_threshold);

// The lines `kinema diff` prints: mean, RMS, PSNR, max error, count over the threshold,
// then PASS, WARNING or FAIL.
std::string format_comparison(const CompareResult& result, const CompareThresholds& thresholds);

}  // namespace kinema
